"""The Python client (clients/python/lass_client) against the real server and a real SQLite file:
every call's contract (DataFrames with the dictionary's keys and units, paging, the WebSocket's
frames to `end`, sweeps and studies as rows, problem details raised, the token) and the physics
the frames must carry."""
import asyncio
import json
import pathlib
import signal
import sys
import threading
import time

import pandas as pd
import pytest
import requests
import websockets

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "clients" / "python"))
from lass_client import Client, LassError, TelemetryClosed  # noqa: E402

# Short flights (test_faults.py's): an abort 20 s after liftoff, done within 58 s.
QUICK = {"abort": {"enabled": True, "time_s": 20}, "sequence": {"max_time_s": 58}}
AZIMUTH = "/scenario/launch/azimuth_deg"


@pytest.fixture
def client(server):
    with Client(server.url, timeout=30) as c:
        yield c


def raw_samples(server, rid):
    return server.get(f"/api/runs/{rid}/samples", params={"limit": 10000}).json()["samples"]


def test_a_run_returns_its_result_and_its_samples_are_a_frame_with_the_dictionary_s_units(
        client, server):
    run = client.run({"autopilot": "conventional"}, label="py")
    assert run["status"] == "completed" and run["label"] == "py"
    assert run["result"]["insertion"]["t_s"] > 0
    dictionary = {p["key"]: p for p in server.get("/api/parameters").json()["parameters"]}
    df = client.samples(run["id"])
    stored = raw_samples(server, run["id"])
    # One row per stored sample, every key the server stores a column, in the dictionary's order.
    assert len(df) == len(stored) > 100
    assert list(df.columns) == [k for k in dictionary if k in stored[0]]
    assert set(df.columns) == set(stored[0])
    assert df.attrs["units"] == {k: dictionary[k]["unit"] for k in df.columns}
    assert df.attrs["units"]["altitude_ft"] == "ft" and df.attrs["units"]["t_s"] == "s"
    assert df.attrs["symbols"]["altitude_ft"] == dictionary["altitude_ft"]["lass_symbol"]
    assert df.attrs["run_id"] == run["id"]
    table = client.parameters()
    assert table["key"].tolist() == list(dictionary)
    assert dict(zip(table["key"], table["unit"])) == {k: p["unit"] for k, p in dictionary.items()}
    assert df["t_s"].is_monotonic_increasing and df["t_s"].is_unique
    assert df["altitude_ft"].tolist() == [s["altitude_ft"] for s in stored]  # bit for bit
    # Physics: the launch climbs from the pad to orbit; Mach rises through 1.
    assert df["altitude_ft"].iloc[0] < 1000 < 300000 < df["altitude_ft"].max()
    assert df["mach"].iloc[0] < 1 < df["mach"].max()
    # Pages of 50 follow the cursor to the same frame; a time window and fields select.
    paged = client.samples(run["id"], page_size=50)
    pd.testing.assert_frame_equal(paged, df)
    window = client.samples(run["id"], fields=["altitude_ft", "mach"], from_s=100, to_s=140)
    assert list(window.columns) == ["t_s", "altitude_ft", "mach"]
    assert window["t_s"].between(100, 140).all() and len(window) > 0
    assert window.attrs["units"] == {"t_s": "s", "altitude_ft": "ft",
                                     "mach": dictionary["mach"]["unit"]}


def test_events_are_a_frame_in_time_order_with_the_flight_s_events(client, server):
    run = client.run({})
    ev = client.events(run["id"])
    assert list(ev.columns) == ["t_s", "kind", "detail"]
    assert ev.to_dict("records") == server.get(f"/api/runs/{run['id']}/events").json()["events"]
    assert ev["t_s"].is_monotonic_increasing
    kinds = ev["kind"].tolist()
    assert kinds[0] == "liftoff" and "insertion" in kinds
    assert ev.attrs["units"] == {"t_s": "s"}


def test_a_built_in_name_and_a_file_run_as_the_server_s_scenario(client, server, tmp_path):
    queued = client.run("abort-launch-site", wait=False)
    assert queued["status"] in ("queued", "running") and queued["result"] is None
    done = client.wait_run(queued["id"])
    assert done["status"] == "completed"
    assert done["scenario"] == server.get("/api/scenarios/abort-launch-site").json()
    assert done["result"]["abort"]["outcome"] in ("success", "miss", "loss")
    assert client.get_run(queued["id"]) == done
    path = tmp_path / "quick.json"
    path.write_text(json.dumps(QUICK))
    for scenario in (path, str(path)):
        run = client.run(scenario)
        assert run["status"] == "completed"
        assert run["scenario"]["sequence"]["max_time_s"] == 58
        assert run["scenario"]["abort"]["time_s"] == 20
    assert "abort-auto" in client.scenarios()
    assert client.scenario("nominal") == server.get("/api/scenarios/nominal").json()


def test_runs_list_every_page_and_cancel_and_delete(client, server):
    ids = [client.run(QUICK, label="many", wait=False)["id"] for _ in range(5)]
    for rid in ids:
        client.wait_run(rid)
    listed = client.runs(label="many")
    assert listed["id"].tolist() == ids[::-1]  # newest first
    assert (listed["status"] == "completed").all() and "progress.t_s" in listed.columns
    assert client.runs(label="many", limit=2)["id"].tolist() == ids[::-1][:2]
    slow = client.run({}, realtime_factor=1, wait=False)
    client.cancel(slow["id"])
    assert client.wait_run(slow["id"], max_wait_s=30)["status"] == "cancelled"
    client.delete(ids[0])
    with pytest.raises(LassError) as e:
        client.get_run(ids[0])
    assert e.value.status == 404


def test_telemetry_yields_every_frame_then_ends(client, server):
    run = client.run(QUICK, realtime_factor=50, wait=False)
    frames = list(client.telemetry(run["id"]))
    assert frames[0]["type"] == "hello" and frames[0]["run_id"] == run["id"]
    assert frames[-1] == {"type": "end", "status": "completed"}
    samples = [f for f in frames if f["type"] == "sample"]
    df = client.samples(run["id"])
    assert [f["seq"] for f in samples] == list(range(len(df)))  # every sample once, in order
    assert [f["data"] for f in samples] == raw_samples(server, run["id"])
    events = [f["data"] for f in frames if f["type"] == "event"]
    assert events == client.events(run["id"]).to_dict("records")
    # The finished run replays whole; fields narrow the samples; leaving early closes it.
    replay = list(client.telemetry(run["id"], fields=["altitude_ft"]))
    assert replay[0]["status"] == "completed" and replay[-1]["type"] == "end"
    narrow = [f for f in replay if f["type"] == "sample"]
    assert set(narrow[-1]["data"]) == {"t_s", "altitude_ft"}
    it = client.telemetry(run["id"])
    assert next(it)["type"] == "hello" and next(it)["type"] in ("sample", "event")
    it.close()
    with pytest.raises(LassError) as e:
        list(client.telemetry(999))
    assert e.value.status == 404


def test_a_sweep_is_a_row_per_abort_time_with_its_outcome(client, server):
    df = client.sweep({"abort": {"enabled": True}}, 100, 130, step_s=10, label="cov")
    assert df["abort_time_s"].tolist() == [100, 110, 120, 130]
    assert set(df["outcome"]) <= {"success", "miss", "loss"}
    summary = df.attrs["summary"]
    assert summary["cases"] == 4
    assert summary["success"] + summary["miss"] + summary["loss"] == 4
    assert summary["success"] == (df["outcome"] == "success").sum()
    doc = server.get(f"/api/sweeps/{df.attrs['id']}").json()
    assert df.attrs["sweep"]["status"] == "completed" and df.attrs["sweep"]["label"] == "cov"
    assert df["settings.mode"].tolist() == [r["settings"]["mode"] for r in doc["rows"]]
    assert df["range_to_site_nmi"].tolist() == [r["range_to_site_nmi"] for r in doc["rows"]]
    # A return to the launch site: the terminal range is a distance (>= 0) where one is reached.
    assert (df["range_to_site_nmi"].dropna() >= 0).all()
    queued = client.sweep("abort-auto", 20, 40, step_s=10, wait=False)
    assert queued["status"] in ("queued", "running")
    auto = client.wait_sweep(queued["id"])
    assert auto["abort_time_s"].tolist() == [20, 30, 40]
    assert set(auto["mode_flown"]) <= {"launch_site", "downrange", "orbit"}


def dispersed(cases):
    return {"abort": {"enabled": True}, "dispersions": {"seed": 1, "cases": cases, "parameters": [
        {"path": AZIMUTH, "distribution": "normal", "sigma_fraction": 0.01}]}}


def test_a_study_is_a_row_per_flight_with_p_success_in_attrs(client, server):
    df = client.study(dispersed(100), cases=3, seed=11, abort_times=(100, 130, 30), label="mc")
    assert df.attrs["status"] == "completed"
    doc = server.get(f"/api/studies/{df.attrs['id']}").json()["document"]
    assert len(df) == len(doc["rows"]) == 3 * 2  # three launches, each aborted at 100 and 130 s
    assert df["case"].tolist() == [r["case"] for r in doc["rows"]]
    assert sorted(set(df["abort_time_s"])) == [100, 130]
    # Each drawn input is a column named by its pointer: one value per case, near the nominal.
    nominal = server.get("/api/scenarios/nominal").json()["launch"]["azimuth_deg"]
    per_case = df.groupby("case")[AZIMUTH].nunique()
    assert (per_case == 1).all() and df[AZIMUTH].nunique() == 3
    assert ((df[AZIMUTH] - nominal).abs() < 0.06 * abs(nominal)).all()
    summary = df.attrs["summary"]
    assert summary == doc["summary"] and 0 <= summary["p_success"] <= 1
    assert [b["abort_time_s"] for b in df.attrs["by_abort_time"]] == [100, 130]
    assert df.attrs["study"]["cases"] == 3 and df.attrs["study"]["seed"] == 11


def test_bad_requests_raise_the_problem_details_naming_the_field(client):
    with pytest.raises(LassError) as e:
        client.run({"orbit": {"apogee_alt_nmi": 10}, "bogus": 1})
    err = e.value
    assert err.status == 422 and err.title and err.type.startswith("urn:lass:problem")
    paths = [x["path"] for x in err.errors]
    assert "/scenario/bogus" in paths and "/scenario/orbit/apogee_alt_nmi" in paths
    assert "422" in str(err) and "/scenario/bogus: 1: unknown field" in str(err)
    with pytest.raises(LassError) as e:
        client.run("no-such-scenario")
    assert e.value.status == 422 and e.value.errors[0]["path"] == "/scenario"
    assert "abort-launch-site" in str(e.value)  # the message names the built-in names
    with pytest.raises(LassError) as e:
        client.sweep({"abort": {"enabled": True}}, 50, 10)
    assert [x["path"] for x in e.value.errors] == ["/to_s"]
    with pytest.raises(LassError) as e:
        client.samples(999)
    assert e.value.status == 404 and "no run 999" in str(e.value)
    rid = client.run(QUICK)["id"]
    with pytest.raises(LassError) as e:
        client.samples(rid, page_size=20000)
    assert e.value.status == 400 and [x["path"] for x in e.value.errors] == ["?limit"]
    with pytest.raises(FileNotFoundError):
        client.run("missing.json")


def test_a_token_server_refuses_a_client_without_its_token(start_server):
    s = start_server("--workers", "2", "--token", "s3cret")
    with Client(s.url) as anonymous:
        with pytest.raises(LassError) as e:
            anonymous.run(QUICK)
        assert e.value.status == 401 and "401" in str(e.value)
        assert anonymous.runs().empty  # reads stay open, nothing was stored
    with Client(s.url, token="wrong") as wrong:
        with pytest.raises(LassError) as e:
            wrong.run(QUICK)
        assert e.value.status == 401
    with Client(s.url, token="s3cret") as lass:
        run = lass.run(QUICK)
        assert run["status"] == "completed"
        assert list(lass.telemetry(run["id"]))[-1]["type"] == "end"
        lass.delete(run["id"])
        assert lass.runs().empty


def test_a_full_queue_raises_503_with_retry_after(start_server):
    s = start_server("--workers", "1", "--queue", "1")
    with Client(s.url) as lass:
        flying = lass.run({}, realtime_factor=1, wait=False)
        waiting = lass.run({}, wait=False)
        with pytest.raises(LassError) as e:
            lass.run({}, wait=False)
        assert e.value.status == 503 and e.value.retry_after is not None and e.value.retry_after > 0
        assert len(lass.runs()) == 2  # nothing stored for the refused one
        lass.cancel(waiting["id"])
        lass.cancel(flying["id"])
        assert lass.wait_run(flying["id"], max_wait_s=30)["status"] == "cancelled"


def test_leaving_the_telemetry_loop_early_closes_its_connection_and_thread(client):
    run = client.run({}, realtime_factor=5, wait=False)
    before = {t for t in threading.enumerate() if t.name == "lass-telemetry"}
    assert not before
    for frame in client.telemetry(run["id"]):
        if frame["type"] == "sample" and frame["seq"] == 3:
            break
    # The generator is closed by the break's garbage collection; the thread ends with it.
    deadline = time.time() + 10
    while any(t.name == "lass-telemetry" for t in threading.enumerate()):
        assert time.time() < deadline, "the telemetry thread outlived its loop"
        time.sleep(0.05)
    assert requests.get(f"{client.base_url}/api/health", timeout=10).json()["status"] == "ok"
    client.cancel(run["id"])


def test_a_server_stopping_mid_stream_ends_the_iterator_with_end_or_1012(start_server):
    """SIGTERM during a live run: its WebSocket gets the `end` frame (interrupted) or close code
    1012 (docs/api.md), which the iterator raises as TelemetryClosed; nothing else."""
    s = start_server("--workers", "2")
    with Client(s.url) as lass:
        rid = lass.run({}, realtime_factor=5, wait=False)["id"]
        frames = []
        try:
            for frame in lass.telemetry(rid):
                frames.append(frame)
                if frame["type"] == "sample" and frame["seq"] == 5:
                    s.proc.send_signal(signal.SIGTERM)
            ended = frames[-1]
            assert ended["type"] == "end" and ended["status"] == "interrupted", ended
        except TelemetryClosed as e:
            assert e.code == 1012, e
        assert frames[0]["type"] == "hello" and len(frames) > 6
    assert s.proc.wait(timeout=15) == 0


def test_a_close_before_end_raises_telemetry_closed_with_its_code():
    """A lagging client's close (1013, docs/api.md "Slow clients"), from a stand-in server: the
    real one reads a client this fast too quickly to close it."""
    ready, stop = threading.Event(), threading.Event()
    box = {}

    async def handler(ws, path):
        box["path"] = path
        await ws.send(json.dumps({"type": "hello", "run_id": 1, "status": "running", "keys": []}))
        await ws.close(code=1013, reason="too far behind")

    async def serve():
        async with websockets.serve(handler, "127.0.0.1", 0) as srv:
            box["port"] = srv.sockets[0].getsockname()[1]
            ready.set()
            while not stop.is_set():
                await asyncio.sleep(0.05)

    thread = threading.Thread(target=asyncio.run, args=(serve(),), daemon=True)
    thread.start()
    assert ready.wait(10)
    try:
        frames = []
        with pytest.raises(TelemetryClosed) as e:
            for frame in Client(f"http://127.0.0.1:{box['port']}").telemetry(1):
                frames.append(frame)
        assert e.value.code == 1013 and "too far behind" in str(e.value)
        assert [f["type"] for f in frames] == ["hello"] and box["path"] == "/api/runs/1/telemetry"
    finally:
        stop.set()
        thread.join(10)
