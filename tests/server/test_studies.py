"""POST /api/studies and the study resources against the real server: the document equals
`lass montecarlo`'s, progress, cancel, import, restart."""
import json
import os
import signal
import subprocess
import time

from conftest import ENDED, check, moving, wait_batch

LASS = os.environ["LASS_EXE"]

AZIMUTH = "/scenario/launch/azimuth_deg"


def wait_study(server, sid, until, timeout=120):
    return wait_batch(server, "studies", sid, until, timeout)


def dispersed(cases, seed=1, **extra):
    return {**extra, "dispersions": {"seed": seed, "cases": cases, "parameters": [
        {"path": AZIMUTH, "distribution": "normal", "sigma_fraction": 0.01}]}}


# Long enough to be still running when a test acts on it (many seconds on two cores).
LONG = {"scenario": dispersed(20000)}
LONG_CASES = 20000


def cli(tmp_path, scenario, *args):
    path = tmp_path / "study.json"
    path.write_text(json.dumps(scenario))
    return json.loads(subprocess.run([LASS, "montecarlo", str(path), *args], capture_output=True,
                                     text=True, check=True, timeout=300).stdout)


def test_a_study_runs_in_the_background_and_matches_the_cli(server, tmp_path):
    scenario = dispersed(8, abort={"enabled": True})
    body = {"scenario": scenario, "abort_times": {"from_s": 100, "to_s": 130, "step_s": 15},
            "label": "mc"}
    created = check(server.post("/api/studies", body), "/api/studies", "POST", 202)
    assert created["status"] == "queued" and created["links"]["self"] == f"/api/studies/{created['id']}"
    doc = wait_study(server, created["id"], lambda d: d["status"] in ENDED)
    assert doc["status"] == "completed", doc
    assert doc["label"] == "mc" and doc["progress"]["fraction"] == 1 and doc["imported"] is False
    mc = doc["document"]
    assert [b["abort_time_s"] for b in mc["by_abort_time"]] == [100, 115, 130]
    assert len(mc["rows"]) == 8 * 3 and mc["summary"]["cases"] == 8
    expected = cli(tmp_path, scenario, "--abort-times", "100:130:15", "--jobs", "2")
    # Byte-equal: the service's document is the CLI's (same cases drawn, same flights).
    assert json.dumps(mc, sort_keys=True) == json.dumps(expected, sort_keys=True)
    listed = check(server.get("/api/studies"), "/api/studies", "GET", 200)
    assert [s["id"] for s in listed["studies"]] == [created["id"]] and listed["next"] is None
    # An abort row flies as a run of its case aborted at its time, to the row's outcome.
    row = next(r for r in mc["rows"] if r["abort_time_s"] == 115)
    scenario = check(server.get(f"/api/studies/{created['id']}/cases/{row['case']}/scenario",
                                params={"abort_time_s": "115"}),
                     "/api/studies/{id}/cases/{k}/scenario", "GET", 200)
    assert scenario["abort"]["enabled"] is True and scenario["abort"]["time_s"] == 115
    run = check(server.post("/api/runs", {"scenario": scenario}), "/api/runs", "POST", 201)
    abort = server.wait_run(run["id"])["result"]["abort"]
    assert (abort["outcome"], abort["mode_flown"]) == (row["outcome"], row["mode_flown"])
    check(server.get(f"/api/studies/{created['id']}/cases/0/scenario", params={"abort_time_s": "116"}),
          "/api/studies/{id}/cases/{k}/scenario", "GET", 400)
    # Not a sweep: the two share a table, not their resources.
    check(server.get(f"/api/sweeps/{created['id']}"), "/api/sweeps/{id}", "GET", 404)


def test_cases_and_seed_replace_the_blocks_and_any_case_flies_to_its_row(server, tmp_path):
    body = {"scenario": dispersed(100, seed=7), "cases": 3, "seed": 11}
    sid = check(server.post("/api/studies", body), "/api/studies", "POST", 202)["id"]
    doc = wait_study(server, sid, lambda d: d["status"] in ENDED)
    assert doc["status"] == "completed", doc
    mc = doc["document"]
    assert mc["study"]["cases"] == 3 and mc["study"]["seed"] == 11
    assert len(mc["rows"]) == 3 and "by_abort_time" not in mc
    row = mc["rows"][2]
    scenario = check(server.get(f"/api/studies/{sid}/cases/2/scenario"),
                     "/api/studies/{id}/cases/{k}/scenario", "GET", 200)
    assert "dispersions" not in scenario
    assert scenario["launch"]["azimuth_deg"] == row["inputs"][AZIMUTH]
    run = check(server.post("/api/runs", {"scenario": scenario}), "/api/runs", "POST", 201)
    result = server.wait_run(run["id"])["result"]
    assert result["status"] == row["status"]
    if row["insertion_t_s"] is not None:
        assert result["insertion"]["t_s"] == row["insertion_t_s"]
    for k in ("3", "-1", "x", "01x"):
        check(server.get(f"/api/studies/{sid}/cases/{k}/scenario"),
              "/api/studies/{id}/cases/{k}/scenario", "GET", 404)


def test_bad_studies_name_the_field_and_store_nothing(server):
    bad = dispersed(8)
    bad["dispersions"]["parameters"].append({"path": "/scenario/launch/no_such", "distribution":
                                             "normal", "sigma": 1})
    r = check(server.post("/api/studies", {"scenario": bad}), "/api/studies", "POST", 422)
    assert "/scenario/dispersions/parameters/1/path" in {e["path"] for e in r["errors"]}, r
    r = check(server.post("/api/studies", {"scenario": dispersed(8), "colour": 1, "seed": -1,
                                           "abort_times": {"from_s": 100}}),
              "/api/studies", "POST", 422)
    assert {"/colour", "/seed", "/abort_times/to_s"} <= {e["path"] for e in r["errors"]}, r
    r = check(server.post("/api/studies", {"scenario": dispersed(8, vehicle_file="/etc/passwd")}),
              "/api/studies", "POST", 422)
    assert [e["path"] for e in r["errors"]] == ["/scenario/vehicle_file"]
    # The work limit: cases x abort times flights, named.
    r = check(server.post("/api/studies", {"scenario": dispersed(100000, abort={"enabled": True}),
                                           "abort_times": {"from_s": 100, "to_s": 200,
                                                           "step_s": 50}}),
              "/api/studies", "POST", 422)
    assert r["errors"][0]["path"] == "/cases"
    assert "100000 cases x 3 abort times = 300000 flights: at most 100000" in r["errors"][0]["message"]
    assert check(server.get("/api/studies"), "/api/studies", "GET", 200)["studies"] == []


def test_a_long_study_reports_progress_and_can_be_cancelled(server):
    sid = check(server.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    wait_study(server, sid, moving)
    doc = check(server.post(f"/api/studies/{sid}/cancel"), "/api/studies/{id}/cancel", "POST", 202)
    assert doc["status"] in ("running", "cancelled")
    doc = wait_study(server, sid, lambda d: d["status"] in ENDED, timeout=60)
    assert doc["status"] == "cancelled"
    flown = doc["document"]["summary"]["cases"]
    assert 0 < flown < LONG_CASES
    assert doc["error"] == f"cancelled during the study: {flown} of {LONG_CASES} cases flown"
    assert abs(doc["progress"]["fraction"] - flown / LONG_CASES) < 1e-12
    check(server.post(f"/api/studies/{sid}/cancel"), "/api/studies/{id}/cancel", "POST", 409)
    check(server.post("/api/studies/999/cancel"), "/api/studies/{id}/cancel", "POST", 404)


def test_a_running_studys_rows_page_as_they_are_flown(server):
    sid = check(server.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    wait_study(server, sid, moving)
    page, deadline = None, time.time() + 60
    while time.time() < deadline:
        page = check(server.get(f"/api/studies/{sid}/rows", params={"limit": "50"}),
                     "/api/studies/{id}/rows", "GET", 200)
        if page["rows"]:
            break
        time.sleep(0.2)
    assert server.get(f"/api/studies/{sid}").json()["status"] == "running"
    rows = page["rows"]
    # The first rows, in order and without a gap; the page ends where the stored rows do.
    assert 0 < len(rows) <= 50 and [r["case"] for r in rows] == list(range(len(rows)))
    assert 0 < page["rows_total"] < LONG_CASES
    if page["next"] is not None:
        assert page["next"].endswith(f"?offset={len(rows)}&limit=50")
    check(server.post(f"/api/studies/{sid}/cancel"), "/api/studies/{id}/cancel", "POST", 202)
    doc = wait_study(server, sid, lambda d: d["status"] in ENDED, timeout=60)
    # What the running study's page gave is what the stopped study's document holds.
    assert doc["status"] == "cancelled" and doc["document"]["rows"][:len(rows)] == rows


def test_a_queued_study_is_cancelled_without_running(server):
    first = check(server.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    second = check(server.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    wait_study(server, first, moving)
    doc = check(server.post(f"/api/studies/{second}/cancel"), "/api/studies/{id}/cancel", "POST", 202)
    assert doc["status"] == "cancelled" and doc["error"] == "cancelled before it started"
    check(server.post(f"/api/studies/{first}/cancel"), "/api/studies/{id}/cancel", "POST", 202)
    after = wait_study(server, second, lambda d: d["status"] in ENDED)
    assert after["document"] is None and after["started_at"] is None


def test_import_round_trip(server, tmp_path):
    sid = check(server.post("/api/studies", {"scenario": dispersed(4)}), "/api/studies", "POST",
                202)["id"]
    mc = wait_study(server, sid, lambda d: d["status"] in ENDED)["document"]
    imported = check(server.post("/api/studies/import", mc), "/api/studies/import", "POST", 201)
    assert imported["status"] == "completed" and imported["imported"] is True
    doc = check(server.get(f"/api/studies/{imported['id']}"), "/api/studies/{id}", "GET", 200)
    assert doc["document"] == mc and doc["progress"]["fraction"] == 1
    # Its cases cannot be flown here: the document carries no scenario.
    check(server.get(f"/api/studies/{imported['id']}/cases/0/scenario"),
          "/api/studies/{id}/cases/{k}/scenario", "GET", 409)
    for broken, path in (({"rows": [], "summary": {}}, "/study"),
                         ({**mc, "rows": {}}, "/rows"),
                         ({**mc, "rows": [1]}, "/rows/0"),
                         ({**mc, "summary": {}}, "/summary/p_success")):
        r = check(server.post("/api/studies/import", broken), "/api/studies/import", "POST", 422)
        assert [e["path"] for e in r["errors"]] == [path], r


def test_sigterm_during_a_study_and_a_queued_one_read_interrupted_after_restart(start_server):
    s = start_server("--workers", "2")
    sid = check(s.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    queued = check(s.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    wait_study(s, sid, moving)
    s.proc.send_signal(signal.SIGTERM)
    assert s.proc.wait(timeout=30) == 0
    again = start_server("--workers", "2", db=s.db)
    doc = check(again.get(f"/api/studies/{sid}"), "/api/studies/{id}", "GET", 200)
    assert doc["status"] == "interrupted"
    flown = doc["document"]["summary"]["cases"]
    assert 0 < flown < LONG_CASES
    assert doc["error"] == f"the server stopped during the study: {flown} of {LONG_CASES} cases flown"
    doc = check(again.get(f"/api/studies/{queued}"), "/api/studies/{id}", "GET", 200)
    assert doc["status"] == "interrupted"
    assert doc["error"] == "the server stopped before the study started"


def test_kill_9_during_a_study_keeps_its_cases_flown(start_server, tmp_path):
    # Each case's rows are stored as it is flown: after kill -9 and a restart on the same file
    # the study reads as a SIGTERM leaves it, its first cases with their rows and the reason.
    s = start_server("--workers", "2")
    sid = check(s.post("/api/studies", LONG), "/api/studies", "POST", 202)["id"]
    wait_study(s, sid, lambda d: moving(d) and d["progress"]["fraction"] > 0.002)
    time.sleep(0.6)  # more than a batch interval: some rows are committed
    s.stop(sig=signal.SIGKILL)
    again = start_server("--workers", "2", db=s.db)
    doc = check(again.get(f"/api/studies/{sid}"), "/api/studies/{id}", "GET", 200)
    assert doc["status"] == "interrupted"
    mc = doc["document"]
    flown = mc["summary"]["cases"]
    assert 0 < flown < LONG_CASES and mc["summary"]["complete"] is False
    assert [r["case"] for r in mc["rows"]] == list(range(flown))
    # Its pages are the rows of that rebuilt document.
    page = check(again.get(f"/api/studies/{sid}/rows?limit=2000"), "/api/studies/{id}/rows",
                 "GET", 200)
    assert page["rows"] == mc["rows"][:2000] and page["rows_total"] == len(mc["rows"])
    assert doc["error"] == f"the server stopped during the study: {flown} of {LONG_CASES} cases flown"
    assert doc["progress"]["fraction"] == flown / LONG_CASES
    # Each row is the row the CLI flies for that case.
    whole = cli(tmp_path, LONG["scenario"], "--cases", str(flown))
    assert mc["rows"] == whole["rows"]
