"""POST /api/sweeps and GET /api/sweeps/{id} against the real server: the rows equal `lass sweep`."""
import json
import os
import signal
import subprocess
import time

from conftest import ENDED, check, moving, wait_batch

LASS = os.environ["LASS_EXE"]


def wait_sweep(server, sid, until, timeout=120):
    return wait_batch(server, "sweeps", sid, until, timeout)


def test_sweep_runs_in_the_background_and_matches_the_cli(server, tmp_path):
    scenario = {"abort": {"enabled": True}}
    body = {"scenario": scenario, "from_s": 100, "to_s": 130, "step_s": 10, "label": "cov"}
    created = check(server.post("/api/sweeps", body), "/api/sweeps", "POST", 201)
    sid = created["id"]
    deadline = time.time() + 120
    while True:
        doc = check(server.get(f"/api/sweeps/{sid}"), "/api/sweeps/{id}", "GET", 200)
        if doc["status"] in ("completed", "failed") or time.time() > deadline:
            break
        time.sleep(0.2)
    assert doc["status"] == "completed", doc
    assert doc["label"] == "cov"
    assert doc["summary"]["cases"] == 4
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario))
    cli = json.loads(subprocess.run([LASS, "sweep", str(path), "--from", "100", "--to", "130",
                                     "--step", "10", "--jobs", "1"],
                                    capture_output=True, text=True, check=True, timeout=120).stdout)
    assert doc["rows"] == cli["rows"]
    assert doc["summary"] == cli["summary"]


def test_an_auto_sweep_matches_the_cli_and_the_single_runs(server, tmp_path):
    """The determinator's coverage study over HTTP: the rows of `lass sweep`, each equal to the
    single run of its abort time (mode flown, site, settings, outcome), with the summary's
    intact fraction, boundaries and gaps."""
    scenario = server.get("/api/scenarios/abort-auto").json()
    created = check(server.post("/api/sweeps", {"scenario": "abort-auto", "from_s": 20,
                                                "to_s": 40, "step_s": 10}),
                    "/api/sweeps", "POST", 201)
    doc = wait_sweep(server, created["id"], lambda d: d["status"] in ("completed", "failed"))
    assert doc["status"] == "completed", doc
    path = tmp_path / "auto.json"
    path.write_text(json.dumps(scenario))
    cli = json.loads(subprocess.run([LASS, "sweep", str(path), "--from", "20", "--to", "40",
                                     "--step", "10", "--jobs", "1"],
                                    capture_output=True, text=True, check=True, timeout=120).stdout)
    assert doc["rows"] == cli["rows"]
    assert doc["summary"] == cli["summary"]
    summary = doc["summary"]
    assert summary["intact_fraction"] == summary["success"] / summary["cases"]
    assert [g["from_s"] for g in summary["gaps"]] == [20.0]  # 20 s is lost, 30 and 40 s intact
    assert summary["gaps"][0]["reason"] == doc["rows"][0]["cause"] != ""
    assert {"name": "first_downrange", "t_s": 30.0} in summary["boundaries"]
    for row in doc["rows"]:
        one = dict(scenario, abort=dict(scenario["abort"], time_s=row["abort_time_s"]))
        path.write_text(json.dumps(one))
        run = json.loads(subprocess.run([LASS, "run", str(path)], capture_output=True, text=True,
                                        check=True, timeout=120).stdout)["abort"]
        assert (run["mode_flown"], run["site_name"], run["settings"], run["outcome"],
                run["margin"]) == (row["mode_flown"], row["site_name"], row["settings"],
                                   row["outcome"], row["margin"])
        assert len(run["candidates"]) <= 32


def test_an_engine_out_sweep_before_ignition_is_refused(server):
    body = {"scenario": {"abort": {"enabled": True, "mode": "auto", "time_s": 300,
                                   "failure": "orbiter_engine_out"}},
            "from_s": 200, "to_s": 250, "step_s": 5}
    r = check(server.post("/api/sweeps", body), "/api/sweeps", "POST", 422)
    assert [e["path"] for e in r["errors"]] == ["/from_s"]
    assert "after the orbiter's ignition" in r["errors"][0]["message"]


def test_bad_sweeps_name_the_field_and_store_nothing(server):
    r = server.post("/api/sweeps", {"from_s": -1, "to_s": 10, "colour": 1,
                                    "scenario": {"abort": {"landing_site": {"lat_deg": 95}}}})
    body = check(r, "/api/sweeps", "POST", 422)
    paths = {e["path"] for e in body["errors"]}
    assert {"/colour", "/scenario/abort/landing_site/lat_deg"} <= paths
    r = server.post("/api/sweeps", {"from_s": 50, "to_s": 10})
    body = check(r, "/api/sweeps", "POST", 422)
    assert {e["path"] for e in body["errors"]} == {"/to_s"}
    check(server.get("/api/sweeps/1"), "/api/sweeps/{id}", "GET", 404)


def test_a_sweep_created_after_reads_is_readable_and_runs_still_start(server):
    # Pooled reader connections once kept a stale snapshot after a one-row lookup: a sweep created
    # after a run had been read answered 404, and the next POST /api/runs crashed the server.
    run = check(server.post("/api/runs", {"scenario": {}}), "/api/runs", "POST", 201)
    server.wait_run(run["id"])
    for _ in range(3):
        check(server.get(f"/api/runs/{run['id']}"), "/api/runs/{id}", "GET", 200)
    created = check(server.post("/api/sweeps", {"scenario": {"abort": {"enabled": True}},
                                                "from_s": 100, "to_s": 110, "step_s": 10}),
                    "/api/sweeps", "POST", 201)
    check(server.get(f"/api/sweeps/{created['id']}"), "/api/sweeps/{id}", "GET", 200)
    again = check(server.post("/api/runs", {"scenario": {}}), "/api/runs", "POST", 201)
    assert again["id"] == run["id"] + 1
    check(server.get("/api/health"), "/api/health", "GET", 200)


# A sweep long enough to be still running when a test acts on it: 5-420 s every 0.05 s is 8301
# cases, many seconds on two cores (each case is a full abort flight).
LONG = {"scenario": {"abort": {"enabled": True}}, "from_s": 5, "to_s": 420, "step_s": 0.05}
LONG_CASES = 8301
OUTCOMES = {"success", "miss", "loss"}


def check_partial(doc, status, reason):
    """A cancelled or interrupted sweep: the first rows of the range, counted, and why."""
    assert doc["status"] == status, doc["status"]
    rows, summary = doc["rows"], doc["summary"]
    assert 0 < len(rows) < LONG_CASES
    assert summary["cases"] == len(rows) and summary["cases_total"] == LONG_CASES
    assert summary["complete"] is False
    assert summary["success"] + summary["miss"] + summary["loss"] == len(rows)
    assert all(r["outcome"] in OUTCOMES for r in rows)
    times = [r["abort_time_s"] for r in rows]
    assert times == sorted(times)
    assert all(abs(t - (5 + 0.05 * i)) < 1e-9 for i, t in enumerate(times)), "not the range's first"
    assert doc["error"] == f"{reason}: {len(rows)} of {LONG_CASES} cases flown", doc["error"]
    assert abs(doc["progress"]["fraction"] - len(rows) / LONG_CASES) < 1e-12
    assert doc["finished_at"] is not None


def test_a_long_sweep_reports_progress_and_can_be_cancelled(server):
    sid = check(server.post("/api/sweeps", {**LONG, "label": "long"}), "/api/sweeps", "POST", 201)["id"]
    # The progress moves while it runs (it was 0 until the end before the progress hook).
    wait_sweep(server, sid, moving)
    r = server.post(f"/api/sweeps/{sid}/cancel")
    doc = check(r, "/api/sweeps/{id}/cancel", "POST", 202)
    assert doc["id"] == sid and doc["status"] in ("running", "cancelled")
    doc = wait_sweep(server, sid, lambda d: d["status"] in ENDED, timeout=60)
    check_partial(doc, "cancelled", "cancelled during the sweep")
    # Ended: a second cancel is a conflict and changes nothing.
    check(server.post(f"/api/sweeps/{sid}/cancel"), "/api/sweeps/{id}/cancel", "POST", 409)
    assert check(server.get(f"/api/sweeps/{sid}"), "/api/sweeps/{id}", "GET", 200) == doc
    assert check(server.get("/api/health"), "/api/health", "GET", 200)["status"] == "ok"
    # The runner goes on with the next sweep.
    nxt = check(server.post("/api/sweeps", {"scenario": {"abort": {"enabled": True}},
                                            "from_s": 100, "to_s": 110, "step_s": 10}),
                "/api/sweeps", "POST", 201)["id"]
    assert wait_sweep(server, nxt, lambda d: d["status"] in ENDED)["status"] == "completed"


def test_cancel_of_an_ended_or_unknown_sweep_and_other_methods(server):
    body = {"scenario": {"abort": {"enabled": True}}, "from_s": 100, "to_s": 110, "step_s": 10}
    sid = check(server.post("/api/sweeps", body), "/api/sweeps", "POST", 201)["id"]
    done = wait_sweep(server, sid, lambda d: d["status"] in ENDED)
    assert done["status"] == "completed" and done["summary"]["cases"] == 2
    assert "complete" not in done["summary"] and "cases_total" not in done["summary"]
    problem = check(server.post(f"/api/sweeps/{sid}/cancel"), "/api/sweeps/{id}/cancel", "POST", 409)
    assert "completed" in problem["detail"]
    assert check(server.get(f"/api/sweeps/{sid}"), "/api/sweeps/{id}", "GET", 200) == done
    check(server.post("/api/sweeps/999/cancel"), "/api/sweeps/{id}/cancel", "POST", 404)
    r = server.get(f"/api/sweeps/{sid}/cancel")
    check(r, "/api/sweeps/{id}/cancel", "POST", 405)
    assert r.headers["Allow"] == "POST"
    check(server.get(f"/api/sweeps/{sid}/nothing"), "/api/sweeps/{id}", "GET", 404)


def test_a_queued_sweep_is_cancelled_without_running(server):
    first = check(server.post("/api/sweeps", LONG), "/api/sweeps", "POST", 201)["id"]
    second = check(server.post("/api/sweeps", LONG), "/api/sweeps", "POST", 201)["id"]
    wait_sweep(server, first, moving)  # the runner is busy with the first: the second waits
    assert check(server.get(f"/api/sweeps/{second}"), "/api/sweeps/{id}", "GET", 200)["status"] == "queued"
    doc = check(server.post(f"/api/sweeps/{second}/cancel"), "/api/sweeps/{id}/cancel", "POST", 202)
    assert doc["status"] == "cancelled" and doc["error"] == "cancelled before it started"
    assert doc["rows"] is None and doc["summary"] is None and doc["started_at"] is None
    check(server.post(f"/api/sweeps/{first}/cancel"), "/api/sweeps/{id}/cancel", "POST", 202)
    check_partial(wait_sweep(server, first, lambda d: d["status"] in ENDED, timeout=60),
                  "cancelled", "cancelled during the sweep")
    # The runner is idle now and the cancelled sweep never started.
    after = check(server.get(f"/api/sweeps/{second}"), "/api/sweeps/{id}", "GET", 200)
    assert after == doc


def test_sigterm_during_a_sweep_stops_it_and_it_reads_interrupted_after_restart(start_server):
    s = start_server("--workers", "2")
    sid = check(s.post("/api/sweeps", LONG), "/api/sweeps", "POST", 201)["id"]
    wait_sweep(s, sid, moving)
    s.proc.send_signal(signal.SIGTERM)
    # Liveness, not timing: the process ends without waiting for the thousands of cases left.
    assert s.proc.wait(timeout=30) == 0
    again = start_server("--workers", "2")
    check_partial(check(again.get(f"/api/sweeps/{sid}"), "/api/sweeps/{id}", "GET", 200),
                  "interrupted", "the server stopped during the sweep")


def test_kill_9_during_a_sweep_keeps_its_rows_flown_and_it_reads_interrupted(start_server):
    # The rows are stored in batches as they are flown: after kill -9 and a restart on the same
    # file the sweep reads as a SIGTERM leaves it, interrupted with its first rows and the reason.
    s = start_server("--workers", "2")
    sid = check(s.post("/api/sweeps", LONG), "/api/sweeps", "POST", 201)["id"]
    wait_sweep(s, sid, lambda d: moving(d) and d["progress"]["fraction"] > 0.02)
    time.sleep(0.6)  # more than a batch interval: some rows are committed
    s.stop(sig=signal.SIGKILL)
    again = start_server("--workers", "2", db=s.db)
    doc = check(again.get(f"/api/sweeps/{sid}"), "/api/sweeps/{id}", "GET", 200)
    check_partial(doc, "interrupted", "the server stopped during the sweep")
    # Each row is the row of the complete sweep at that abort time (the CLI's, spot-checked).
    body = {"scenario": {"abort": {"enabled": True}}, "from_s": doc["rows"][-1]["abort_time_s"],
            "to_s": doc["rows"][-1]["abort_time_s"], "step_s": 1}
    one = check(again.post("/api/sweeps", body), "/api/sweeps", "POST", 201)["id"]
    flown = wait_sweep(again, one, lambda d: d["status"] in ENDED)
    assert flown["rows"] == doc["rows"][-1:]
