"""The interactive abort of a served run (docs/api.md, "Interactive abort" and "Live abort modes"):
POST /api/runs/{id}/abort commands an abort at the run's present flight time through its
worker, and a paced run streams the live Abort Region Determinator's abort_modes frames, whose
content is the core's own decision at that time (`lass run` of the same abort flown from
liftoff), with the region events stored and streamed but kept out of the flight's result."""
import asyncio
import json
import subprocess
import time

import requests
import websockets

from conftest import LASS_EXE, check, validate_frame

ABORT = "/api/runs/{id}/abort"
MODES = ["launch_site", "downrange", "orbit"]
REGION_EVENTS = {"negative_return", "first_downrange", "press_to_orbit", "last_downrange"}
RANK = {"success": 3, "miss": 2, "loss": 1}


def cli_decision(t_s):
    """The core's decision at t_s for the nominal: its abort block, mode auto, flown from
    liftoff with `lass run` (a run forked before its abort time ends as that run does)."""
    nominal = json.loads(subprocess.run([LASS_EXE, "scenario", "nominal"], capture_output=True,
                                        text=True, check=True).stdout)
    nominal["abort"].update({"enabled": True, "time_s": t_s, "mode": "auto"})
    out = json.loads(subprocess.run([LASS_EXE, "run", "-"], input=json.dumps(nominal),
                                    capture_output=True, text=True, check=True).stdout)
    return out["abort"]


def best_per_mode(candidates):
    """choose_candidate within one mode: the best outcome, then the most margin (each
    criterion's, smallest first; within 1e-9 a tie and the next decides), the first on ties."""
    def more_margin(c, b):
        for mc, mb in zip(c["margins"], b["margins"]):
            if mc > mb + 1e-9:
                return True
            if mc < mb - 1e-9:
                return False
        return False

    best = {}
    for c in candidates:
        b = best.get(c["mode"])
        if b is None or RANK[c["outcome"]] > RANK[b["outcome"]] or (
                RANK[c["outcome"]] == RANK[b["outcome"]] and more_margin(c, b)):
            best[c["mode"]] = c
    return best


async def frames_of(url, on_frame=None):
    """Every frame of a telemetry stream; `await on_frame(frame)` on each, True stops it."""
    frames = []
    async with websockets.connect(url, max_size=None) as ws:
        try:
            async for m in ws:
                frames.append(json.loads(m))
                if on_frame and await on_frame(frames[-1]):
                    break
        except websockets.ConnectionClosed:
            pass
    return frames


def test_a_paced_run_streams_the_core_s_abort_modes_and_takes_an_abort_commanded_now(server):
    rid = server.post("/api/runs", {"realtime_factor": 50, "label": "ard"}).json()["id"]
    url = f"{server.ws_url}/api/runs/{rid}/telemetry"
    replies, late, flying_at = [], [], []

    async def first_abort_modes(frame):
        return frame["type"] == "abort_modes"

    async def command_abort(frame):
        # The first frame from 60 s on: downrange is available there (Loring, the core says).
        if frame["type"] != "abort_modes" or frame["t_s"] < 60 or replies:
            return False
        post = lambda: server.post(f"/api/runs/{rid}/abort", {"mode": "auto"})
        progress = lambda: server.get(f"/api/runs/{rid}").json()["progress"]["t_s"]
        flying_at.append(await asyncio.to_thread(progress))  # the flight time of the POST
        replies.append(await asyncio.to_thread(post))
        replies.append(await asyncio.to_thread(post))
        # A client joining now is handed the frames the channel kept: the earlier abort modes.
        late.extend(await frames_of(url, first_abort_modes))
        return False

    frames = asyncio.run(frames_of(url, command_abort))
    doc = server.wait_run(rid, timeout=120)
    assert doc["status"] == "completed", doc

    ard = [f for f in frames if f["type"] == "abort_modes"]
    assert len(ard) >= 3
    for f in ard:
        validate_frame(f, "AbortModesFrame")
        assert [m["mode"] for m in f["modes"]] == MODES
        assert all(m["available"] == (m["outcome"] == "success") for m in f["modes"])
        assert f["failure"] == "booster_shutdown"  # all of them before the orbiter burns
    times = [f["t_s"] for f in ard]
    assert times == sorted(times) and all(t % 4 == 0 for t in times)  # on the 4 s grid
    assert late and late[-1]["type"] == "abort_modes" and late[-1]["t_s"] <= times[-1]

    # The frame at the abort is the core's decision there, bit for bit.
    at = ard[-1]
    assert at["t_s"] >= 60
    core = cli_decision(at["t_s"])
    best = best_per_mode(core["candidates"])
    for m in at["modes"]:
        c = best.get(m["mode"])
        if c is None:
            assert m["outcome"] is None and not m["available"]
            continue
        assert (m["site_name"], m["outcome"], m["margin"]) == (c["site_name"], c["outcome"],
                                                               c["margin"]), m["mode"]
    downrange = at["modes"][1]
    assert downrange["available"] and downrange["margin"] > 0  # early in the booster phase
    assert at["pick"] == {"mode": core["mode_flown"], "site_name": core["site_name"]}

    # The command: accepted at the present flight time, once.
    accepted = check(replies[0], ABORT, "POST", 202)
    assert accepted["accepted"] is True and accepted["run_id"] == rid
    assert accepted["mode"] == "auto" and accepted["failure"] == "booster_shutdown"
    # The answer comes a few cycles after its t_s at 50x (evaluated on a fork meanwhile).
    assert 0 <= accepted["t_s"] - at["t_s"] < 20
    assert 0 <= accepted["t_s"] - flying_at[0] <= 5
    again = check(replies[1], ABORT, "POST", 409)
    assert again["detail"] == "an abort is already commanded"
    assert all(f["t_s"] <= accepted["t_s"] for f in ard)  # none once the abort is commanded

    # The result records the abort as a preselected one would, at the commanded time.
    a = doc["result"]["abort"]
    assert a["commanded_t_s"] == accepted["t_s"] and a["mode"] == "auto"
    assert a["candidates"] and a["mode_flown"] in MODES
    assert a["mode_flown"] == "downrange" and a["outcome"] == "success"
    events = server.get(f"/api/runs/{rid}/events").json()["events"]
    commanded = [e for e in events if e["kind"] == "abort_commanded"]
    assert [e["t_s"] for e in commanded] == [accepted["t_s"]]

    # Region events: stored and streamed, never in the flight's result.
    streamed = [f["data"] for f in frames if f["type"] == "event"]
    assert streamed == events
    region = [e for e in events if e["kind"] in REGION_EVENTS]
    assert any(e["kind"] == "first_downrange" for e in region), region
    assert all(e["detail"] for e in region)
    assert [e for e in events if e["kind"] not in REGION_EVENTS] == doc["result"]["events"]
    assert not REGION_EVENTS & {e["kind"] for e in doc["result"]["events"]}

    # A finished run takes no command.
    r = check(server.post(f"/api/runs/{rid}/abort", {"mode": "auto"}), ABORT, "POST", 409)
    assert "completed" in r["detail"]


def test_abort_requests_are_checked_and_refused_with_reasons(server):
    rid = server.post("/api/runs", {"realtime_factor": 1}).json()["id"]
    queued = server.post("/api/runs", {"realtime_factor": 1}).json()["id"]  # one client: 1 runs
    server.wait_run(rid, statuses=("running",))
    post = lambda body, run=rid: server.post(f"/api/runs/{run}/abort", body)

    def invalid(body, path, *words):
        err = check(post(body), ABORT, "POST", 422)["errors"]
        assert [e["path"] for e in err] == [path], err
        assert all(w in err[0]["message"] for w in words), err

    invalid({"mode": "sideways"}, "/mode", '"sideways"', "one of auto, launch_site")
    invalid({}, "/mode")
    invalid({"mode": "auto", "failure": "both"}, "/failure", '"both"')
    invalid({"mode": "downrange", "site_name": "Atlantis"}, "/site_name", '"Atlantis"',
            "candidate sites", "L.F. Wade International Airport, Bermuda")
    invalid({"mode": "orbit", "site_name": "L.F. Wade International Airport, Bermuda"},
            "/site_name", "only with mode launch_site or downrange")
    invalid({"mode": "auto", "colour": "red"}, "/colour", "unknown field")
    check(post({"mode": "auto"}, run=999999), ABORT, "POST", 404)
    r = check(post({"mode": "auto"}, run=queued), ABORT, "POST", 409)
    assert "queued" in r["detail"]
    # The core's own refusal, passed on: the orbiter is not burning in the booster phase.
    r = check(post({"mode": "auto", "failure": "orbiter_engine_out"}), ABORT, "POST", 409)
    assert r["detail"] == "an orbiter engine can fail only while the orbiter's engines burn"
    # A site picked by name from the run's candidate sites.
    site = "L.F. Wade International Airport, Bermuda"
    ok = check(post({"mode": "downrange", "site_name": site}), ABORT, "POST", 202)
    assert ok["site_name"] == site and ok["mode"] == "downrange" and 0 < ok["t_s"] < 60
    deadline = time.time() + 30
    while not any(e["kind"] == "abort_commanded"
                  for e in server.get(f"/api/runs/{rid}/events").json()["events"]):
        assert time.time() < deadline
        time.sleep(0.1)
    (e,) = [e for e in server.get(f"/api/runs/{rid}/events").json()["events"]
            if e["kind"] == "abort_commanded"]
    assert e["t_s"] == ok["t_s"] and site in e["detail"]
    for run in (rid, queued):
        server.post(f"/api/runs/{run}/cancel")


def test_the_determinator_leaves_a_paced_flight_as_it_was(server):
    scenario = {"sequence": {"post_insertion_coast_s": 0}}
    rid = server.post("/api/runs", {"scenario": scenario, "realtime_factor": 100}).json()["id"]
    frames = asyncio.run(frames_of(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    doc = server.wait_run(rid)
    ard = [f for f in frames if f["type"] == "abort_modes"]
    assert len(ard) >= 2 and ard[-1]["failure"] == "orbiter_engine_out"  # to the orbiter burn
    cli = json.loads(subprocess.run([LASS_EXE, "run", "-"], input=json.dumps(scenario),
                                    capture_output=True, text=True, check=True).stdout)
    cli.pop("samples")
    assert doc["result"] == cli  # the evaluations flew copies: the run itself is untouched


def test_an_unpaced_run_flies_no_determinator(server):
    rid = server.post("/api/runs", {}).json()["id"]
    frames = asyncio.run(frames_of(f"{server.ws_url}/api/runs/{rid}/telemetry"))
    doc = server.wait_run(rid)
    assert frames[-1]["type"] == "end" and doc["status"] == "completed"
    assert not [f for f in frames if f["type"] == "abort_modes"]
    events = server.get(f"/api/runs/{rid}/events").json()["events"]
    assert events == doc["result"]["events"]  # no region event either
    assert not REGION_EVENTS & {e["kind"] for e in events}
