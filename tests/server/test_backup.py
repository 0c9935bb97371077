"""`lass backup` (docs/operations.md) against the real server: a copy taken while paced runs
write to the archive passes PRAGMA integrity_check, holds every run completed before it began
with all its samples and events, costs the server nothing (it keeps serving, no run is lost),
and `lass serve --db COPY` serves it."""
import json
import os
import sqlite3
import subprocess
import time

from conftest import LASS_EXE, check


def backup(src, dst, *extra):
    return subprocess.run([LASS_EXE, "backup", "--db", str(src), "--to", str(dst), *extra],
                          capture_output=True, text=True, timeout=120)


def counts_in(db, run_id):
    """(samples, events) of a run as the file holds them."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        samples = con.execute("SELECT COALESCE(SUM(last_seq - first_seq + 1), 0) "
                              "FROM sample_blocks WHERE run_id=?", (run_id,)).fetchone()[0]
        events = con.execute("SELECT COUNT(*) FROM events WHERE run_id=?", (run_id,)).fetchone()[0]
        return samples, events
    finally:
        con.close()


def test_backup_during_paced_runs_holds_every_completed_run(start_server, tmp_path):
    s = start_server("--workers", "3", "--client-runs", "3")
    done = [s.post("/api/runs", {"label": f"done{i}"}).json()["id"] for i in range(3)]
    docs = {i: s.wait_run(i) for i in done}
    assert all(d["status"] == "completed" for d in docs.values())
    stored = {i: (len(s.get(f"/api/runs/{i}/samples?limit=10000").json()["samples"]),
                  len(s.get(f"/api/runs/{i}/events").json()["events"])) for i in done}
    assert all(n > 100 and e > 2 for n, e in stored.values()), stored
    # Two paced runs (483 s of flight at 10x: ~48 s each) write samples throughout the backup.
    paced = [s.post("/api/runs", {"label": f"paced{i}", "realtime_factor": 10}).json()["id"]
             for i in range(2)]
    deadline = time.time() + 30
    while time.time() < deadline and min(
            s.get(f"/api/runs/{i}").json()["progress"]["t_s"] for i in paced) < 10:
        time.sleep(0.1)
    before = [s.get(f"/api/runs/{i}").json()["progress"]["t_s"] for i in paced]

    copy = tmp_path / "copy.db"
    r = backup(s.db, copy)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["integrity_ok"] is True
    assert summary["runs"] == len(done) + len(paced)
    assert summary["size_bytes"] == os.path.getsize(copy) == \
        summary["pages"] * summary["page_size_bytes"]
    assert summary["elapsed_s"] > 0
    # One self-contained file: no WAL beside it, nothing temporary left.
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("copy")) == ["copy.db"]

    # Taken during the paced runs: they were flying before it and are still flying after it.
    after = [s.get(f"/api/runs/{i}").json() for i in paced]
    assert all(a["status"] == "running" for a in after), after
    deadline = time.time() + 10
    while time.time() < deadline and any(
            s.get(f"/api/runs/{i}").json()["progress"]["t_s"] <= b for i, b in zip(paced, before)):
        time.sleep(0.1)
    assert all(s.get(f"/api/runs/{i}").json()["progress"]["t_s"] > b
               for i, b in zip(paced, before))

    con = sqlite3.connect(f"file:{copy}?mode=ro", uri=True)
    assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    statuses = dict(con.execute("SELECT id, status FROM runs"))
    con.close()
    for i in done:
        assert statuses[i] == "completed"
        assert counts_in(copy, i) == stored[i], i
    for i in paced:  # caught in flight: its rows up to the instant of the copy
        assert statuses[i] == "running"
        assert counts_in(copy, i)[0] > 0

    # The server lost nothing and goes on: a new run completes, the paced ones are cancelled.
    extra = s.post("/api/runs", {"label": "after"}).json()["id"]
    assert s.wait_run(extra)["status"] == "completed"
    for i in paced:
        s.post(f"/api/runs/{i}/cancel")
        assert s.wait_run(i)["status"] == "cancelled"
    listed = {r["id"] for r in s.get("/api/runs?limit=100").json()["runs"]}
    assert listed == set(done) | set(paced) | {extra}
    for i in done:
        assert counts_in(s.db, i) == stored[i]

    # The copy served: every completed run as it was; the ones caught in flight read
    # interrupted (the archive's rule for runs a process left unfinished).
    c = start_server("--workers", "1", db=copy)
    for i in done:
        doc = check(c.get(f"/api/runs/{i}"), "/api/runs/{id}", "GET", 200)
        assert doc["status"] == "completed" and doc["result"] == docs[i]["result"]
        assert len(c.get(f"/api/runs/{i}/samples?limit=10000").json()["samples"]) == stored[i][0]
        assert c.get(f"/api/runs/{i}/events").json()["events"] == \
            s.get(f"/api/runs/{i}/events").json()["events"]
    for i in paced:
        assert c.get(f"/api/runs/{i}").json()["status"] == "interrupted"
    assert c.get(f"/api/runs/{extra}").status_code == 404  # flown after the copy


def test_backup_refuses_the_source_and_an_existing_copy_without_force(start_server, tmp_path):
    s = start_server("--workers", "1")
    rid = s.post("/api/runs", {}).json()["id"]
    s.wait_run(rid)
    r = backup(s.db, s.db)
    assert r.returncode == 2 and "is the source archive itself" in r.stderr, r.stderr
    copy = tmp_path / "copy.db"
    copy.write_text("an older copy")
    r = backup(s.db, copy)
    assert r.returncode == 2 and "--force" in r.stderr and "not overwritten" in r.stderr
    assert copy.read_text() == "an older copy"
    r = backup(s.db, copy, "--force")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["runs"] == 1
    r = backup(tmp_path / "missing.db", tmp_path / "x.db")
    assert r.returncode == 2 and "no such archive file" in r.stderr
    assert not (tmp_path / "x.db").exists()
    # Nothing temporary is left beside the copies.
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("copy")) == ["copy.db"]
