"""What the speed work of issue 8 (docs/performance.md) must not change: a live WebSocket sample
frame is byte-identical to the frame a client replaying the stored (compact) run gets, and the
archive holds every sample the frames carried; the run document served from the cache follows
every change of its row."""
import asyncio
import json
import sqlite3
import time

import requests
import websockets


async def raw_frames(url):
    out = []
    async with websockets.connect(url, max_size=None) as ws:
        try:
            async for m in ws:
                out.append(m)
        except websockets.ConnectionClosed:
            pass
    return out


def samples_of(frames):
    return [f for f in frames if f.startswith('{"data":') and f.endswith(',"type":"sample"}')]


def test_live_frames_equal_the_replay_and_the_archive(start_server, tmp_path):
    db = tmp_path / "lass.db"
    server = start_server(db=db)
    rid = server.post("/api/runs", {"realtime_factor": 120,
                                    "scenario": {"sample_interval_s": 5}}).json()["id"]
    live = asyncio.run(raw_frames(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    assert server.wait_run(rid)["status"] == "completed"
    replay = asyncio.run(raw_frames(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    live_samples, replay_samples = samples_of(live), samples_of(replay)
    assert len(live_samples) > 90  # 482.6 s every 5 s
    # The replay decodes the stored blocks and writes the frame anew: same bytes.
    assert live_samples == replay_samples
    # The archive holds them all (compact blocks, storage/sample_codec.h), and the samples
    # endpoint serves the frames' data, value for value.
    with sqlite3.connect(db) as conn:
        stored, = conn.execute("SELECT SUM(last_seq - first_seq + 1) FROM sample_blocks "
                               "WHERE run_id=?", (rid,)).fetchone()
    assert stored == len(live_samples)
    served = server.get(f"/api/runs/{rid}/samples?limit=10000").json()["samples"]
    assert [json.loads(f)["data"] for f in live_samples] == served


def test_cached_run_document_follows_its_row(start_server):
    server = start_server()
    rid = server.post("/api/runs", {"realtime_factor": 200}).json()["id"]
    seen = []
    deadline = time.time() + 30
    while time.time() < deadline:
        doc = server.get(f"/api/runs/{rid}").json()
        seen.append((doc["status"], doc["progress"]["t_s"]))
        if doc["status"] == "completed":
            break
        time.sleep(0.1)
    progress = [t for status, t in seen if status == "running"]
    assert len(set(progress)) >= 3  # the document moved with the run, never served stale
    assert seen[-1][0] == "completed"
    first = server.get(f"/api/runs/{rid}")
    again = server.get(f"/api/runs/{rid}")
    assert first.content == again.content and first.json()["result"]["status"] == "completed"
    head = requests.head(server.url + f"/api/runs/{rid}", timeout=30)
    assert head.status_code == 200 and head.content == b""
    assert int(head.headers["Content-Length"]) == len(first.content)
    # Deleted, the run is gone, not served from the cache.
    assert server.delete(f"/api/runs/{rid}").status_code == 204
    assert server.get(f"/api/runs/{rid}").status_code == 404
