"""WebSocket telemetry: every sample exactly once from the run's first, live after stored, then
end; subscribe narrows; a slow client is closed with 1013 and another client is unaffected."""
import asyncio
import json
import socket
import time

import pytest
import websockets

from conftest import validate_frame

FRAME_SCHEMA = {"hello": "HelloFrame", "sample": "SampleFrame", "event": "EventFrame",
                "abort_modes": "AbortModesFrame", "end": "EndFrame"}
# The live determinator's events (server/abort_region.h): the service's, not the flight's.
REGION_EVENTS = {"negative_return", "first_downrange", "press_to_orbit", "last_downrange"}


async def collect(url, subscribe=None, read_delay=0.0, sock=None):
    frames, code = [], None
    kw = {"sock": sock, "host": None} if sock else {}
    async with websockets.connect(url, max_size=None, **kw) as ws:
        if subscribe:
            await ws.send(json.dumps({"type": "subscribe", "fields": subscribe}))
        try:
            async for m in ws:
                frames.append(json.loads(m))
                if read_delay:
                    await asyncio.sleep(read_delay)
        except websockets.ConnectionClosed:
            pass
        code = ws.close_code
    return frames, code


def check_stream(frames, total_samples):
    for f in frames:
        validate_frame(f, FRAME_SCHEMA[f["type"]])
    assert frames[0]["type"] == "hello" and frames[-1]["type"] == "end"
    seqs = [f["seq"] for f in frames if f["type"] == "sample"]
    assert seqs == list(range(total_samples))  # every sample once, in order, no gap
    times = [f["data"]["t_s"] for f in frames if f["type"] == "sample"]
    assert times == sorted(times)


def test_joining_halfway_receives_every_sample_once(server):
    rid = server.post("/api/runs", {"realtime_factor": 60}).json()["id"]
    deadline = time.time() + 30
    while server.get(f"/api/runs/{rid}").json()["progress"]["t_s"] < 200:
        assert time.time() < deadline
        time.sleep(0.05)
    frames, code = asyncio.run(collect(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    assert frames[0]["status"] == "running"
    doc = server.get(f"/api/runs/{rid}").json()
    stored = server.get(f"/api/runs/{rid}/samples?limit=10000").json()["samples"]
    check_stream(frames, len(stored))
    assert [f["data"] for f in frames if f["type"] == "sample"] == stored
    events = [f["data"] for f in frames if f["type"] == "event"]
    assert events == server.get(f"/api/runs/{rid}/events").json()["events"]
    flight = [e for e in events if e["kind"] not in REGION_EVENTS]
    assert flight == doc["result"]["events"] and events[0]["kind"] == "liftoff"
    assert frames[-1]["status"] == doc["status"] == "completed" and code == 1000


def test_a_stored_run_replays_whole(server):
    rid = server.post("/api/runs", {}).json()["id"]
    server.wait_run(rid)
    frames, code = asyncio.run(collect(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    n = len(server.get(f"/api/runs/{rid}/samples?limit=10000").json()["samples"])
    check_stream(frames, n)
    assert frames[0]["status"] == "completed" and code == 1000


def test_subscribe_narrows_samples(server):
    rid = server.post("/api/runs", {"realtime_factor": 100}).json()["id"]
    server.wait_run(rid, statuses=("running",))
    frames, _ = asyncio.run(collect(f"{server.ws_url}/api/runs/{rid}/telemetry",
                                    subscribe=["altitude_ft"]))
    samples = [f for f in frames if f["type"] == "sample"]
    # The subscription applies from the first frame after it is read; the run's tail is narrow.
    assert set(samples[-1]["data"]) == {"t_s", "altitude_ft"}
    assert sum(1 for f in samples if set(f["data"]) == {"t_s", "altitude_ft"}) > len(samples) / 2


def test_unknown_run_is_refused(server):
    with pytest.raises(websockets.InvalidStatusCode) as e:
        asyncio.run(collect(f"{server.ws_url}/api/runs/999/telemetry"))
    assert e.value.status_code == 404


def test_slow_client_is_closed_with_1013_and_others_unaffected(start_server):
    s = start_server("--ws-max-lag", "8")
    rid = s.post("/api/runs", {"realtime_factor": 100}).json()["id"]
    s.wait_run(rid, statuses=("running",))
    host, port = s.url[len("http://"):].split(":")
    slow_sock = socket.socket()
    slow_sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)  # little room in the kernel
    slow_sock.connect((host, int(port)))
    url = f"{s.ws_url}/api/runs/{rid}/telemetry"

    async def both():
        return await asyncio.gather(collect(url, read_delay=0.05, sock=slow_sock), collect(url))

    (slow, slow_code), (fast, fast_code) = asyncio.run(both())
    n = len(s.get(f"/api/runs/{rid}/samples?limit=10000").json()["samples"])
    check_stream(fast, n)
    assert fast_code == 1000
    assert slow_code == 1013 and slow[-1]["type"] != "end"
    got = [f["seq"] for f in slow if f["type"] == "sample"]
    assert got == list(range(len(got))) and len(got) < n  # in order up to the cut
    assert s.get(f"/api/runs/{rid}").json()["status"] == "completed"
