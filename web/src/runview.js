// The run view (/runs/{id}): header with the abort's outcome, status, phase and progress; ground
// track; pilot display and live abort panel; event timeline and outcome; the candidates of an auto
// abort; time-history charts. Live over the run's WebSocket while
// it flies, and the same for an archived run (the server replays it). Also the overlay view.
import { AbortPanel, abortSummary, candidatesTable, flown, pretty } from "./abort.js";
import { api, download } from "./api.js";
import { ChartSet } from "./charts.js";
import { el, fmt, fmtTime, FT_PER_NMI } from "./format.js";
import { GroundTrack } from "./map.js";
import { PilotPanel } from "./pilot.js";
import { Telemetry } from "./telemetry.js";

const TERMINAL = new Set(["completed", "failed", "cancelled", "interrupted"]);
// Pad and landing site. The site is the flown one of the result (an auto abort picks it:
// settings.landing_site), else the scenario's; none for an abort to orbit.
function marksOf(scenario, result) {
  const marks = [];
  const l = scenario?.launch;
  if (l) marks.push({ lon: l.pad_lon_deg, lat: l.pad_lat_deg, kind: "pad", label: "Pad" });
  const a = scenario?.abort;
  const f = flown(result?.abort, a);
  const site = result?.abort?.settings?.landing_site ?? (a?.mode !== "auto" ? a?.landing_site : null);
  if (a?.enabled && site && f.mode !== "orbit" && Number.isFinite(site.lon_deg))
    marks.push({ lon: site.lon_deg, lat: site.lat_deg, kind: "site", label: f.site || site.name || "Landing site" });
  return marks;
}

export function downloadButtons(id) {
  return [
    el("button", { type: "button", class: "btn", onclick: async () => download(await api.samplesCsv(id), `lass-run-${id}-samples.csv`) }, "CSV"),
    el("button", {
      type: "button",
      class: "btn",
      onclick: async () => {
        const doc = await api.run(id);
        download(new Blob([JSON.stringify(doc, null, 2)], { type: "application/json" }), `lass-run-${id}.json`);
      },
    }, "JSON"),
  ];
}

export async function runView(root, id) {
  const [dict, doc0] = await Promise.all([api.parameters(), api.run(id)]);
  let doc = doc0;
  const numericKeys = dict.filter((p) => p.key !== "t_s" && p.format !== "%s").map((p) => p.key);
  const maxTime = doc.scenario?.sequence?.max_time_s || 1;
  const t = [];
  const cols = Object.fromEntries(numericKeys.map((k) => [k, []]));
  const track = [];
  let last = null;
  let events = [];

  // Layout.
  const status = el("span", { class: `badge small status-${doc.status}`, "data-testid": "run-status", text: doc.status });
  const phase = el("span", { class: "phase", "data-testid": "phase", text: "—" });
  const clock = el("span", { class: "clock", "data-testid": "clock", text: "T+ —" });
  const bar = el("progress", { max: 1, value: doc.progress?.fraction ?? 0, "aria-label": "Progress of the run" });
  const link = el("span", { class: "link-state", "data-testid": "link-state", role: "status", "aria-live": "polite" });
  const notices = el("div", { class: "notices", role: "alert", "aria-live": "assertive" });
  const cancelBtn = el("button", { type: "button", class: "btn danger", onclick: async () => { cancelBtn.disabled = true; try { await api.cancel(id); } catch (e) { notices.textContent = e.message; } } }, "Cancel run");
  const abortLine = el("div", { class: "abort-summary", "data-testid": "abort-summary", hidden: true });
  const header = el("section", { class: "run-header" },
    el("h1", {}, `Run ${id}`, el("small", { text: ` ${doc.label || ""} · ${doc.scenario?.name ?? ""} · ${doc.scenario?.kind ?? ""}` })),
    abortLine,
    el("div", { class: "run-meta" }, status, phase, clock, bar, link, cancelBtn, ...downloadButtons(id)),
    notices);
  const mapBox = el("section", { class: "panel map-panel", "aria-label": "Ground track" });
  const worldBtn = el("button", { type: "button", class: "btn small", "aria-pressed": "false" }, "World");
  mapBox.append(el("h2", {}, "Ground track ", worldBtn));
  const map = new GroundTrack(mapBox);
  worldBtn.addEventListener("click", () => {
    const w = worldBtn.getAttribute("aria-pressed") !== "true";
    worldBtn.setAttribute("aria-pressed", String(w));
    map.setWorld(w);
  });
  const pilotBox = el("div", { class: "pilot-box" });
  const pilot = new PilotPanel(pilotBox);
  // The live abort panel, under the map beside the pilot display: only while the run flies and
  // has not aborted.
  const live = !TERMINAL.has(doc.status);
  const mapCol = el("div", { class: "map-col" }, mapBox);
  const abortPanel = live ? new AbortPanel(mapCol, id) : null;
  const candidatesBox = el("section", { class: "panel candidates-panel", "aria-label": "Abort modes weighed", hidden: true });
  const timeline = el("ol", { class: "events", "data-testid": "events" });
  const outcome = el("div", { class: "outcome", "data-testid": "outcome" });
  const eventsBox = el("section", { class: "panel events-panel", "aria-label": "Events and outcome" },
    el("h2", { text: "Events" }), timeline, el("h2", { text: "Outcome" }), outcome);
  const chartsBox = el("section", { class: "charts-panel", "aria-label": "Time histories" },
    el("h2", {}, "Time histories ", el("small", { text: "drag to zoom, double-click to reset" })));
  root.append(header, el("div", { class: "run-top" }, mapCol, pilotBox, eventsBox), candidatesBox, chartsBox);
  const charts = new ChartSet(chartsBox, dict);

  let marks = marksOf(doc.scenario, doc.result);
  let pending = false;
  function render() {
    pending = false;
    charts.setData([{ t, cols }], events);
    const m = [...marks];
    const abort = events.find((e) => e.kind.startsWith("abort"));
    if (abort && abortPanel) abortPanel.aborted(abort.t_s);
    if (abort && t.length) {
      const i = Math.max(0, t.findIndex((x) => x >= abort.t_s));
      if (track[i]) m.push({ lon: track[i][0], lat: track[i][1], kind: "abort", label: "Abort" });
    }
    if (last) m.push({ lon: last.lon_deg, lat: last.lat_deg, kind: "now", label: `T+${fmt(last.t_s, 0)} s` });
    map.update([track], m);
    pilot.update(last);
    if (last) {
      phase.textContent = pretty(last.phase);
      clock.textContent = `T+ ${fmt(last.t_s, 1)} s (${fmtTime(last.t_s)})`;
      if (!TERMINAL.has(doc.status)) bar.value = Math.min(1, last.t_s / maxTime);
    }
    renderEvents();
  }
  const schedule = () => {
    if (!pending) {
      pending = true;
      requestAnimationFrame(render);
    }
  };

  function renderEvents() {
    timeline.replaceChildren(...events.map((e) =>
      el("li", { "data-kind": e.kind }, el("span", { class: "ev-t", text: `${fmt(e.t_s, 1)} s` }), el("span", { class: "ev-kind", text: pretty(e.kind) }), el("span", { class: "ev-detail", text: e.detail || "" }))));
  }

  function renderOutcome() {
    status.textContent = doc.status;
    status.className = `badge small status-${doc.status}`;
    cancelBtn.hidden = TERMINAL.has(doc.status);
    abortSummary(abortLine, doc.result?.abort, doc.scenario?.abort);
    candidatesTable(candidatesBox, doc.result?.abort);
    marks = marksOf(doc.scenario, doc.result);
    if (abortPanel && TERMINAL.has(doc.status)) abortPanel.root.hidden = true;
    if (!TERMINAL.has(doc.status)) {
      outcome.textContent = "In flight…";
      return;
    }
    bar.value = 1;
    const r = doc.result;
    const rows = [];
    if (doc.error) rows.push(["Error", doc.error]);
    if (r) {
      rows.push(["Result", `${r.status}: ${pretty(r.termination_reason)} at ${fmt(r.end_t_s, 1)} s`]);
      if (r.insertion) {
        const i = r.insertion;
        rows.push(["Insertion", `${fmt(i.t_s, 1)} s, ${fmt(i.altitude_ft / FT_PER_NMI, 2)} nmi, ${fmt(i.inertial_velocity_fps, 0)} ft/s`]);
        rows.push(["Orbit", `${fmt(i.perigee_alt_ft / FT_PER_NMI, 1)} × ${fmt(i.apogee_alt_ft / FT_PER_NMI, 1)} nmi, i = ${fmt(i.inclination_deg, 2)} deg`]);
      }
      if (r.abort) {
        rows.push(["Abort outcome", `${r.abort.outcome}${r.abort.outcome_reason ? ` — ${r.abort.outcome_reason}` : ""}`]);
        const term = r.abort.terminal;
        if (term) rows.push(["Terminal state", `${fmt(term.altitude_ft, 0)} ft, ${fmt(term.relative_velocity_fps, 0)} ft/s, ${fmt(term.range_to_site_nmi, 1)} nmi to site`]);
      }
      if (r.peaks) rows.push(["Peaks", `q ${fmt(r.peaks.max_q_psf, 0)} lb/ft² at ${fmt(r.peaks.max_q_t_s, 1)} s, ${fmt(r.peaks.max_accel_g, 2)} g`]);
    }
    outcome.replaceChildren(el("dl", {}, rows.flatMap(([k, v]) => [el("dt", { text: k }), el("dd", { text: v })])));
    outcome.dataset.status = doc.status;
  }
  renderOutcome();

  const tel = new Telemetry(api.telemetryUrl(id), {
    onSample(s) {
      t.push(s.t_s);
      for (const k of numericKeys) cols[k].push(s[k] ?? null);
      track.push([s.lon_deg, s.lat_deg]);
      last = s;
      schedule();
    },
    onEvent(e) {
      events.push(e);
      schedule();
    },
    onAbortModes(f) {
      abortPanel?.update(f);
    },
    async onEnd() {
      link.textContent = "ended";
      link.className = "link-state ended";
      [doc, events] = await Promise.all([api.run(id), api.events(id)]);
      renderOutcome();
      schedule();
    },
    onStatus(s) {
      if (s.state === "live") {
        link.textContent = "● live";
        link.className = "link-state live";
      } else if (s.state === "connecting") {
        link.textContent = s.attempts ? "reconnecting…" : "connecting…";
        link.className = "link-state connecting";
      } else if (s.state === "lost") {
        link.textContent = "connection lost";
        link.className = "link-state lost";
        notices.textContent = `Telemetry connection lost: ${s.reason}. Reconnecting in ${(s.retryMs / 1000).toFixed(1)} s.`;
      } else if (s.state === "dropped") {
        notices.textContent = `Telemetry dropped: ${s.missing} sample(s) missing from the stream.`;
      }
    },
  });

  return () => {
    tel.dispose();
    charts.destroy();
  };
}

// Two or more runs on the same charts and map (/overlay?ids=1,2).
export async function overlayView(root, ids) {
  const dict = await api.parameters();
  const keys = dict.filter((p) => p.format !== "%s").map((p) => p.key);
  const docs = await Promise.all(ids.map((id) => api.run(id)));
  const samples = await Promise.all(ids.map((id) => api.samples(id, keys)));
  const tables = samples.map((rows) => ({
    t: rows.map((r) => r.t_s),
    cols: Object.fromEntries(keys.map((k) => [k, rows.map((r) => r[k] ?? null)])),
  }));
  const names = docs.map((d) => `#${d.id}${d.label ? ` ${d.label}` : ""}`);
  root.append(el("section", { class: "run-header" },
    el("h1", {}, "Overlay ", el("small", { text: names.join(" vs ") })),
    el("p", { class: "muted", text: "Solid: first run; dashed: second; dotted: third." })));
  const mapBox = el("section", { class: "panel map-panel", "aria-label": "Ground tracks" }, el("h2", { text: "Ground tracks" }));
  const legend = el("ul", { class: "overlay-legend" }, docs.map((d, i) => el("li", { class: `track-key track-${i}` }, el("a", { href: `/runs/${d.id}`, "data-link": true, text: names[i] }), ` — ${d.status}`)));
  mapBox.append(legend);
  const map = new GroundTrack(mapBox);
  const marks = marksOf(docs[0].scenario, docs[0].result);
  docs.slice(1).forEach((d) => marksOf(d.scenario, d.result).filter((m) => m.kind === "site").forEach((m) => marks.push(m)));
  map.update(samples.map((rows) => rows.map((r) => [r.lon_deg, r.lat_deg])), marks);
  const chartsBox = el("section", { class: "charts-panel", "aria-label": "Time histories" }, el("h2", { text: "Time histories" }));
  root.append(el("div", { class: "run-top overlay-top" }, mapBox), chartsBox);
  const charts = new ChartSet(chartsBox, dict, names.map((name) => ({ name })));
  charts.setData(tables);
  return () => charts.destroy();
}
