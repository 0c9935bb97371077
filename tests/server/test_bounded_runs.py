"""Bounded work per run (issue 14, docs/api.md "Limits: runs, reads and sweeps"): a run's memory
does not grow with its samples, one client cannot hold every worker, and a big read of a large
run does not hold up the rest of the API."""
import http.client
import json
import threading
import time

import requests

from conftest import check, rss_mb


# A run with a sample every 10 ms of its ~480 s flight: ~48,000 samples (~8 kB each in the
# telemetry frames, ~1 kB as a lass::Sample). Accepted by the validation of today.
# ~48,000 samples (0.01 s to the end of the 482 s flight), within the work budget (docs/api.md).
MANY_SAMPLES = {"scenario": {"sample_interval_s": 0.01, "minor_step_s": 0.01,
                             "sequence": {"max_time_s": 900}}}


def test_a_run_with_many_samples_keeps_the_server_memory_bounded(start_server):
    s = start_server("--workers", "1")
    before = rss_mb(s)
    rid = check(s.post("/api/runs", MANY_SAMPLES), "/api/runs", "POST", 201)["id"]
    peak = before
    deadline = time.time() + 240
    while True:
        peak = max(peak, rss_mb(s))
        doc = s.get(f"/api/runs/{rid}").json()
        if doc["status"] not in ("queued", "running"):
            break
        assert time.time() < deadline, "the run did not end"
        time.sleep(0.05)
    assert doc["status"] == "completed", doc
    # Every sample is in the archive (the last page's last seq), none is held by the server.
    page = s.get(f"/api/runs/{rid}/samples", params={"from_s": doc["result"]["end_t_s"] - 0.001,
                                                      "fields": "t_s"}).json()
    assert page["samples"] and page["samples"][-1]["t_s"] == doc["result"]["end_t_s"]
    count = s.get(f"/api/runs/{rid}/samples", params={"count": 1, "fields": "t_s"}).json()
    samples = count["buckets"][0]["count"]
    assert samples > 40000, samples
    # Holding them would be hundreds of MB (~8 kB a sample in the hub alone); the bound is the
    # hub's window of frames and the archive's caches. Generous margin.
    assert peak - before < 150, f"RSS grew {peak - before:.0f} MB for {samples} samples"


def post_from(server, address, body):
    """POST /api/runs from another loopback address (the client socket bound to it)."""
    host, port = server.url.split("//")[1].split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=30, source_address=(address, 0))
    conn.request("POST", "/api/runs", json.dumps(body), {"Content-Type": "application/json"})
    r = conn.getresponse()
    doc = json.loads(r.read())
    conn.close()
    assert r.status == 201, (r.status, doc)
    return doc["id"]


def test_one_client_cannot_hold_every_worker(start_server):
    s = start_server("--workers", "2")
    # Client A: three paced runs (real time: each holds a worker for minutes).
    paced = [post_from(s, "127.0.0.1", {"realtime_factor": 1, "label": f"a{i}"}) for i in range(3)]
    time.sleep(0.5)
    states = [s.get(f"/api/runs/{i}").json()["status"] for i in paced]
    assert states.count("running") == 1, states  # 2 workers: one client runs at most one
    # Client B (another address): its run starts on the worker left free and finishes.
    b = post_from(s, "127.0.0.2", {"label": "b"})
    assert s.wait_run(b, timeout=60)["status"] == "completed"
    states = [s.get(f"/api/runs/{i}").json()["status"] for i in paced]
    assert states.count("running") == 1 and states.count("queued") == 2, states
    for i in paced:
        s.post(f"/api/runs/{i}/cancel")
    for i in paced:
        assert s.wait_run(i, timeout=30)["status"] == "cancelled"


def test_a_big_csv_read_is_streamed_and_health_answers_meanwhile(start_server):
    s = start_server("--workers", "1")
    rid = check(s.post("/api/runs", MANY_SAMPLES), "/api/runs", "POST", 201)["id"]
    assert s.wait_run(rid, timeout=240)["status"] == "completed"
    samples = s.get(f"/api/runs/{rid}/samples",
                    params={"count": 1, "fields": "t_s"}).json()["buckets"][0]["count"]
    before = rss_mb(s)
    r = requests.get(f"{s.url}/api/runs/{rid}/samples", headers={"Accept": "text/csv"},
                     stream=True, timeout=60)
    assert r.status_code == 200 and r.headers["Content-Type"].startswith("text/csv")
    # In chunks as the client reads them, never the whole body (~45 MB) at once.
    assert r.headers.get("Transfer-Encoding") == "chunked", dict(r.headers)
    lines, peak, worst = 0, before, 0.0
    for i, block in enumerate(r.iter_content(chunk_size=256 * 1024)):
        lines += block.count(b"\n")
        if i % 16 == 0:  # the read is in progress: the rest of the API answers
            t0 = time.time()
            assert requests.get(f"{s.url}/api/health", timeout=5).status_code == 200
            worst = max(worst, time.time() - t0)
            peak = max(peak, rss_mb(s))
    assert lines == samples + 1  # the header and every sample
    assert worst < 1.0, f"/api/health took {worst:.2f} s during the read"
    assert peak - before < 40, f"RSS grew {peak - before:.0f} MB during the read"
