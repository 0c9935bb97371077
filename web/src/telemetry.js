// The run's WebSocket (/api/runs/{id}/telemetry: hello, sample, event, abort_modes, end frames), reconnecting
// with exponential back-off. The stream restarts at seq 0 on every connection, so samples already
// held are skipped and a jump in seq is reported as dropped telemetry.

export class Telemetry {
  constructor(url, { onSample, onEvent, onEnd, onStatus, onAbortModes }) {
    this.url = url;
    this.h = { onSample, onEvent, onEnd, onStatus, onAbortModes };
    this.next = 0; // the seq expected next
    this.attempts = 0;
    this.ended = false;
    this.disposed = false;
    this.seenEvents = new Set();
    this.connect();
  }

  connect() {
    if (this.disposed) return;
    this.h.onStatus({ state: "connecting", attempts: this.attempts });
    const ws = (this.ws = new WebSocket(this.url));
    ws.onopen = () => {
      this.attempts = 0;
      this.h.onStatus({ state: "live" });
    };
    ws.onmessage = (m) => this.frame(JSON.parse(m.data));
    ws.onclose = (e) => this.closed(e);
  }

  frame(f) {
    if (f.type === "sample") {
      if (f.seq < this.next) return; // replayed after a reconnect
      if (f.seq > this.next) this.h.onStatus({ state: "dropped", missing: f.seq - this.next });
      this.next = f.seq + 1;
      this.h.onSample(f.data);
    } else if (f.type === "event") {
      const key = `${f.data.t_s}:${f.data.kind}:${f.data.detail}`;
      if (this.seenEvents.has(key)) return;
      this.seenEvents.add(key);
      this.h.onEvent(f.data);
    } else if (f.type === "abort_modes") {
      this.h.onAbortModes?.(f);
    } else if (f.type === "end") {
      this.ended = true;
      this.h.onEnd(f.status);
    } else if (f.type === "hello") {
      this.h.onStatus({ state: "live", status: f.status });
    }
  }

  closed(e) {
    if (this.disposed || this.ended) return;
    const delay = Math.min(15000, 500 * 2 ** this.attempts) * (0.8 + 0.4 * Math.random());
    this.attempts += 1;
    this.h.onStatus({
      state: "lost",
      code: e.code,
      reason: e.code === 1013 ? "the dashboard fell behind the telemetry (1013)" : e.code === 1012 ? "the server is restarting (1012)" : `connection closed (${e.code})`,
      retryMs: delay,
    });
    this.timer = setTimeout(() => this.connect(), delay);
  }

  dispose() {
    this.disposed = true;
    clearTimeout(this.timer);
    if (this.ws && this.ws.readyState <= 1) this.ws.close(1000);
  }
}
