"""Bounded reads of a big finished run (issue 14, docs/api.md "Limits: runs, reads and sweeps"):
a bucket query and WebSocket replays page through the archive, so the server's memory does not
grow with the run's samples, and the rest of the API answers meanwhile."""
import asyncio
import json
import math
import threading
import time

import pytest
import requests
import websockets

from conftest import Server, check, rss_mb
from test_bounded_runs import MANY_SAMPLES


@pytest.fixture(scope="module")
def big_run(tmp_path_factory):
    """One server with one finished run of ~48,000 samples: (server, run id, sample count)."""
    s = Server(tmp_path_factory.mktemp("big") / "lass.db", "--workers", "1")
    try:
        rid = check(s.post("/api/runs", MANY_SAMPLES), "/api/runs", "POST", 201)["id"]
        assert s.wait_run(rid, timeout=240)["status"] == "completed"
        n = s.get(f"/api/runs/{rid}/samples",
                  params={"count": 1, "fields": "t_s"}).json()["buckets"][0]["count"]
        assert n > 40000, n
        yield s, rid, n
    finally:
        s.stop()


class RssWatch:
    """Samples the server's RSS every 20 ms in a thread; past `kill_above_mb` of growth it kills
    the server (the test fails) rather than let an unbounded read take the machine's memory."""

    def __init__(self, server, kill_above_mb):
        self.server, self.limit = server, kill_above_mb
        self.before = rss_mb(server)
        self.peak = self.before
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._watch, daemon=True)
        self.thread.start()

    def _watch(self):
        while not self.stop.is_set():
            try:
                self.peak = max(self.peak, rss_mb(self.server))
            except (OSError, AssertionError):
                return
            if self.peak - self.before > self.limit:
                self.server.proc.kill()
                return
            time.sleep(0.02)

    def growth(self):
        self.stop.set()
        self.thread.join()
        return self.peak - self.before


def all_samples(s, rid, fields):
    out, cursor = [], None
    while True:
        params = {"fields": fields, "limit": 10000, **({"cursor": cursor} if cursor else {})}
        page = s.get(f"/api/runs/{rid}/samples", params=params).json()
        out += page["samples"]
        cursor = page["next"]
        if cursor is None:
            return out


def test_a_big_bucket_query_is_bounded_and_health_answers_meanwhile(big_run):
    s, rid, n = big_run
    fields = "altitude_ft,mach,q_psf"
    watch = RssWatch(s, kill_above_mb=400)
    result = {}

    def query():
        result["r"] = requests.get(f"{s.url}/api/runs/{rid}/samples",
                                   params={"count": 10000, "fields": fields}, timeout=120)

    t = threading.Thread(target=query)
    t.start()
    worst = 0.0
    while t.is_alive():
        t0 = time.time()
        assert requests.get(f"{s.url}/api/health", timeout=5).status_code == 200
        worst = max(worst, time.time() - t0)
        time.sleep(0.05)
    t.join()
    growth = watch.growth()
    r = result["r"]
    buckets = check(r, "/api/runs/{id}/samples", "GET", 200)["buckets"]
    assert worst < 1.0, f"/api/health took {worst:.2f} s during the bucket query"
    # Reading the selection whole held every sample (~60 MB for this run); the buckets of three
    # keys are a few MB.
    print(f"buckets: RSS growth {growth:.1f} MB, health {worst:.3f} s")
    assert growth < 30, f"RSS grew {growth:.0f} MB during a bucket query of {n} samples"

    # The buckets are those of the samples: the same arithmetic over the pages, bit for bit.
    assert len(buckets) == 10000 and sum(b["count"] for b in buckets) == n
    samples = all_samples(s, rid, fields)
    assert len(samples) == n
    t0, t1 = samples[0]["t_s"], samples[-1]["t_s"]
    width = (t1 - t0) / 10000
    acc = [dict() for _ in range(10000)]
    counts = [0] * 10000
    for smp in samples:
        b = min(max(math.floor((smp["t_s"] - t0) / width), 0), 9999)
        counts[b] += 1
        for k in fields.split(",") + ["t_s"]:
            v = smp.get(k)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                lo, hi, total = acc[b].get(k, (v, v, 0.0))
                acc[b][k] = (min(lo, v), max(hi, v), total + v)
    for i, b in enumerate(buckets):
        assert b["count"] == counts[i] and b["t_from_s"] == t0 + i * width, i
        assert b["min"] == {k: v[0] for k, v in acc[i].items()}, i
        assert b["max"] == {k: v[1] for k, v in acc[i].items()}, i
        assert b["mean"] == {k: v[2] / counts[i] for k, v in acc[i].items()}, i


def test_more_buckets_than_the_limit_is_a_422_naming_it(big_run):
    s, rid, _ = big_run
    for count in (10001, 2**31 - 1):
        r = check(s.get(f"/api/runs/{rid}/samples", params={"count": count}),
                  "/api/runs/{id}/samples", "GET", 422)
        (err,) = r["errors"]
        assert err["path"] == "?count" and f"{count}: at most 10000 buckets" in err["message"], err
    check(s.get(f"/api/runs/{rid}/samples", params={"count": 0}), "/api/runs/{id}/samples",
          "GET", 400)  # not a count at all


async def replay(url):
    """Every frame of a replay, the client subscribing to one key (smaller frames)."""
    seqs, events, end = [], 0, None
    async with websockets.connect(url, max_size=None) as ws:
        await ws.send(json.dumps({"type": "subscribe", "fields": ["altitude_ft"]}))
        async for m in ws:
            f = json.loads(m)
            if f["type"] == "sample":
                seqs.append(f["seq"])
            elif f["type"] == "event":
                events += 1
            elif f["type"] == "end":
                end = f["status"]
    return seqs, events, end, ws.close_code


def test_concurrent_replays_of_a_big_run_keep_memory_bounded_and_deliver_every_sample(big_run):
    s, rid, n = big_run
    stored_events = len(s.get(f"/api/runs/{rid}/events").json()["events"])
    watch = RssWatch(s, kill_above_mb=600)

    async def main():
        return await asyncio.gather(*[replay(f"{s.ws_url}/api/runs/{rid}/telemetry")
                                      for _ in range(3)])

    results = asyncio.run(main())
    growth = watch.growth()
    # Each session held the whole run's frames (~8 kB of text and its JSON each): hundreds of MB
    # per session. Paged, a session holds one page of 256 frames.
    print(f"replays: RSS growth {growth:.1f} MB")
    assert growth < 100, f"RSS grew {growth:.0f} MB for 3 replays of {n} samples"
    for seqs, events, end, code in results:
        assert seqs == list(range(n))  # every sample once, in order
        assert events == stored_events and end == "completed" and code == 1000


def test_head_of_a_big_csv_counts_its_length_without_holding_it(big_run):
    s, rid, n = big_run
    watch = RssWatch(s, kill_above_mb=400)
    head = requests.head(f"{s.url}/api/runs/{rid}/samples", headers={"Accept": "text/csv"},
                         timeout=60)
    growth = watch.growth()
    assert head.status_code == 200 and head.headers["Content-Type"].startswith("text/csv")
    # The length of the streamed GET, byte for byte, counted page by page (~45 MB of CSV).
    length = int(head.headers["Content-Length"])
    body = requests.get(f"{s.url}/api/runs/{rid}/samples", headers={"Accept": "text/csv"},
                        timeout=120).content
    assert length == len(body) and body.count(b"\n") == n + 1
    print(f"HEAD: RSS growth {growth:.1f} MB")
    assert growth < 30, f"RSS grew {growth:.0f} MB for a HEAD of the CSV of {n} samples"
