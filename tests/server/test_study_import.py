"""A `lass montecarlo` document larger than a request body imported in parts against the real
server (POST /api/studies/imports, /rows, /complete), its rows paged back exactly
(GET /api/studies/{id}/rows, for every kind of study), the order of the parts enforced, an
incomplete import refused, an import left `importing` by a restart resumed, and the server's
memory bounded by a part, not by the document."""
import json
import os
import pathlib
import signal
import subprocess
import sys

import pytest

from conftest import ENDED, check, rss_mb, wait_batch

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "clients" / "python"))
from lass_client import Client, LassError  # noqa: E402
from lass_client.client import PART_BYTES  # noqa: E402

LASS = os.environ["LASS_EXE"]
BODY_LIMIT = 1 << 20
ROWS = "/api/studies/{id}/rows"


@pytest.fixture(scope="module")
def big(tmp_path_factory):
    """A real study of nominal-dispersed, 24 cases x 20 abort times: 480 rows, ~1.4 MB."""
    folder = tmp_path_factory.mktemp("big")
    scenario = folder / "nd.json"
    scenario.write_text(subprocess.run([LASS, "scenario", "nominal-dispersed"], check=True,
                                       capture_output=True, text=True).stdout)
    doc = json.loads(subprocess.run(
        [LASS, "montecarlo", str(scenario), "--cases", "24", "--abort-times", "20:400:20"],
        check=True, capture_output=True, text=True, timeout=300).stdout)
    assert len(doc["rows"]) == 480 and len(json.dumps(doc)) > BODY_LIMIT
    return doc


def header(doc):
    return {**{k: v for k, v in doc.items() if k != "rows"}, "rows_total": len(doc["rows"])}


def pages(server, sid, limit):
    """Every row through GET /api/studies/{id}/rows, each page validated, following `next`."""
    rows, path, offsets = [], f"/api/studies/{sid}/rows?limit={limit}", []
    while path:
        page = check(server.get(path), ROWS, "GET", 200)
        assert page["limit"] == limit and len(page["rows"]) <= limit
        offsets.append(page["offset"])
        rows += page["rows"]
        path = page["next"]
    assert offsets == list(range(0, len(rows), limit)) or rows == []
    return rows, page["rows_total"]


def test_a_document_past_the_body_limit_imports_in_parts_and_pages_back_exactly(server, big):
    # Whole it is refused by the body limit, as before.
    check(server.post("/api/studies/import", big), "/api/studies/import", "POST", 413)
    sent = []
    with Client(server.url) as client:
        real_post = client._post
        client._post = lambda path, body=None, headers=None: (
            sent.append((path, len(json.dumps(body)) if body else 0)),
            real_post(path, body, headers))[1]
        done = client.import_study(big)
        client._post = real_post
        assert done["status"] == "completed" and done["imported"] is True
        sid = done["id"]
        # The header, then parts each within PART_BYTES (so under the body limit), then complete.
        parts = [n for path, n in sent if path.endswith("/rows")]
        assert sent[0][0] == "/api/studies/imports" and sent[-1][0].endswith("/complete")
        assert len(parts) >= 2 and max(parts) <= PART_BYTES < BODY_LIMIT
        # The Python client reads it back whole, in pages.
        assert list(client.study_rows(sid, page_size=77)) == big["rows"]
        frame = client.wait_study(sid)
        assert len(frame) == 480 and frame["case"].tolist() == [r["case"] for r in big["rows"]]
        assert frame.attrs["summary"] == big["summary"]
    doc = check(server.get(f"/api/studies/{sid}"), "/api/studies/{id}", "GET", 200)
    # Its document is the header: no inline rows; links.rows pages them.
    assert doc["document"] == header(big) and "rows" not in doc["document"]
    assert doc["links"]["rows"] == f"/api/studies/{sid}/rows"
    assert doc["progress"] == {"fraction": 1.0, "rows_stored": 480}
    assert doc["request"] == {"imported": True, "in_parts": True, "study": big["study"]}
    assert doc["label"] == big["study"]["scenario_name"] and doc["finished_at"]
    rows, total = pages(server, sid, 100)
    assert rows == big["rows"] and total == 480  # every number as lass montecarlo printed it
    rows, total = pages(server, sid, 2000)
    assert rows == big["rows"]
    page = check(server.get(f"/api/studies/{sid}/rows?offset=475&limit=10"), ROWS, "GET", 200)
    assert page["rows"] == big["rows"][475:] and page["next"] is None and page["offset"] == 475
    page = check(server.get(f"/api/studies/{sid}/rows?offset=9999"), ROWS, "GET", 200)
    assert page["rows"] == [] and page["rows_total"] == 480 and page["next"] is None
    page = check(server.get(f"/api/studies/{sid}/rows"), ROWS, "GET", 200)
    assert page["limit"] == 500 and page["offset"] == 0 and len(page["rows"]) == 480
    # Its cases cannot be flown here (no scenario), as for a whole import.
    check(server.get(f"/api/studies/{sid}/cases/0/scenario"),
          "/api/studies/{id}/cases/{k}/scenario", "GET", 409)
    listed = check(server.get("/api/studies"), "/api/studies", "GET", 200)["studies"]
    assert [s["status"] for s in listed if s["id"] == sid] == ["completed"]


def test_parts_out_of_order_past_the_total_or_malformed_are_refused_and_nothing_is_stored(
        server, big):
    sid = check(server.post("/api/studies/imports", header(big)), "/api/studies/imports", "POST",
                201)["id"]
    doc = check(server.get(f"/api/studies/{sid}"), "/api/studies/{id}", "GET", 200)
    assert doc["status"] == "importing" and doc["started_at"] and doc["finished_at"] is None
    assert doc["progress"] == {"fraction": 0.0, "rows_stored": 0}

    def part(first, rows, status):
        return check(server.post(f"/api/studies/{sid}/rows", {"first_row": first, "rows": rows}),
                     ROWS, "POST", status)

    r = part(5, big["rows"][5:10], 409)
    assert r["errors"] == [{"path": "/first_row", "message": "5: must be 0, the rows stored so far"}]
    assert part(0, big["rows"][:10], 200)["progress"] == {"fraction": 10 / 480, "rows_stored": 10}
    r = part(0, big["rows"][:10], 409)  # the same part again: detected, not stored twice
    assert "the next part starts at 10" in r["detail"]
    r = check(server.post(f"/api/studies/{sid}/complete"), "/api/studies/{id}/complete", "POST",
              422)
    assert r["errors"] == [{"path": "/rows_total", "message":
                            "480 rows declared, 10 stored: send rows from first_row 10 "
                            "before completing"}]
    for body, path in (({"first_row": 10, "rows": [{"no_case": 1}]}, "/rows/0"),
                       ({"first_row": 10, "rows": []}, "/rows"),
                       ({"first_row": -1, "rows": big["rows"][10:11]}, "/first_row"),
                       ({"first_row": 10, "rows": big["rows"][10:11], "extra": 1}, "/extra")):
        r = check(server.post(f"/api/studies/{sid}/rows", body), ROWS, "POST", 422)
        assert [e["path"] for e in r["errors"]] == [path], r
    rows, total = pages(server, sid, 4)  # what it has so far
    assert rows == big["rows"][:10] and total == 10
    # Rows past rows_total are refused whole.
    short = check(server.post("/api/studies/imports", {**header(big), "rows_total": 12}),
                  "/api/studies/imports", "POST", 201)["id"]
    r = check(server.post(f"/api/studies/{short}/rows", {"first_row": 0, "rows": big["rows"][:13]}),
              ROWS, "POST", 422)
    assert r["errors"] == [{"path": "/rows", "message": "13 rows from 0 end at 13: past rows_total 12"}]
    assert pages(server, short, 10) == ([], 0)
    # A bad header names the member; parts to a study not importing are a conflict.
    for body, path in (({**header(big), "rows": []}, "/rows"),
                       ({k: v for k, v in header(big).items() if k != "rows_total"}, "/rows_total"),
                       ({**header(big), "rows_total": 1.5}, "/rows_total"),
                       ({**header(big), "by_abort_time": {}}, "/by_abort_time"),
                       ({**header(big), "summary": {}}, "/summary/p_success")):
        r = check(server.post("/api/studies/imports", body), "/api/studies/imports", "POST", 422)
        assert [e["path"] for e in r["errors"]] == [path], r
    small = check(server.post("/api/studies/import", {**big, "rows": big["rows"][:3]}),
                  "/api/studies/import", "POST", 201)["id"]
    r = check(server.post(f"/api/studies/{small}/rows", {"first_row": 3, "rows": big["rows"][:1]}),
              ROWS, "POST", 409)
    assert r["detail"] == f"study {small} is completed, not importing (it was not imported in parts)"
    check(server.post(f"/api/studies/{small}/complete"), "/api/studies/{id}/complete", "POST", 409)
    check(server.post("/api/studies/999/rows", {"first_row": 0, "rows": big["rows"][:1]}), ROWS,
          "POST", 404)
    # Cancelled: at once, its rows kept; then nothing more is taken.
    r = check(server.post(f"/api/studies/{sid}/cancel"), "/api/studies/{id}/cancel", "POST", 202)
    assert r["status"] == "cancelled" and r["error"] == "cancelled during the import: 10 rows stored"
    part(10, big["rows"][10:20], 409)
    assert pages(server, sid, 100)[0] == big["rows"][:10]


def test_bad_page_parameters_name_the_parameter(server, big):
    sid = check(server.post("/api/studies/import", {**big, "rows": big["rows"][:3]}),
                "/api/studies/import", "POST", 201)["id"]
    for query, name in (("offset=-1", "?offset"), ("offset=x", "?offset"), ("limit=0", "?limit"),
                        ("limit=2001", "?limit"), ("page=2", "?page")):
        r = check(server.get(f"/api/studies/{sid}/rows?{query}"), ROWS, "GET", 400)
        assert [e["path"] for e in r["errors"]] == [name], r
    check(server.get("/api/studies/999/rows"), ROWS, "GET", 404)


def test_every_study_pages_its_rows(server):
    # Flown here (stored as one document) and imported whole: the pages are the inline rows.
    scenario = {"abort": {"enabled": True}, "dispersions": {"seed": 3, "cases": 3, "parameters": [
        {"path": "/scenario/launch/azimuth_deg", "distribution": "normal",
         "sigma_fraction": 0.01}]}}
    sid = check(server.post("/api/studies", {"scenario": scenario,
                                             "abort_times": {"from_s": 100, "to_s": 130,
                                                             "step_s": 15}}),
                "/api/studies", "POST", 202)["id"]
    doc = wait_batch(server, "studies", sid, lambda d: d["status"] in ENDED)
    assert doc["status"] == "completed" and len(doc["document"]["rows"]) == 9
    assert pages(server, sid, 2) == (doc["document"]["rows"], 9)
    whole = check(server.post("/api/studies/import", doc["document"]), "/api/studies/import",
                  "POST", 201)["id"]
    assert pages(server, whole, 4) == (doc["document"]["rows"], 9)
    # Still inline in the resource of a study stored whole.
    again = check(server.get(f"/api/studies/{whole}"), "/api/studies/{id}", "GET", 200)
    assert again["document"] == doc["document"]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_an_import_left_by_a_restart_stays_importing_and_resumes(start_server, big, sig):
    s = start_server("--workers", "2", "--token", "t0k")
    check(s.post("/api/studies/imports", header(big)), "/api/studies/imports", "POST", 401)
    auth = {"Authorization": "Bearer t0k"}
    sid = check(s.post("/api/studies/imports", header(big), headers=auth),
                "/api/studies/imports", "POST", 201)["id"]
    check(s.post(f"/api/studies/{sid}/rows", {"first_row": 0, "rows": big["rows"][:50]}), ROWS,
          "POST", 401)
    check(s.post(f"/api/studies/{sid}/rows", {"first_row": 0, "rows": big["rows"][:50]},
                 headers=auth), ROWS, "POST", 200)  # stored before the answer: kill -9 keeps it
    s.stop(sig=sig)
    again = start_server("--workers", "2", "--token", "t0k", db=s.db)
    doc = check(again.get(f"/api/studies/{sid}"), "/api/studies/{id}", "GET", 200)
    assert doc["status"] == "importing" and doc["error"] is None and doc["finished_at"] is None
    assert doc["progress"]["rows_stored"] == 50
    r = check(again.post(f"/api/studies/{sid}/rows", {"first_row": 0, "rows": big["rows"][:50]},
                         headers=auth), ROWS, "POST", 409)
    assert r["errors"][0]["message"] == "0: must be 50, the rows stored so far"
    with Client(again.url, token="t0k") as client:
        done = client.import_study(big, study_id=sid)  # from row 50 on
        assert done["status"] == "completed"
        assert list(client.study_rows(sid)) == big["rows"]
    with Client(again.url, token="t0k") as client, pytest.raises(LassError):
        client.import_study(big, study_id=sid)  # completed: nothing left to resume


def test_a_large_import_and_its_pages_keep_the_server_memory_bounded(server, big):
    # ~40 MB of rows (the real rows again under new case numbers): imported in ~45 parts and read
    # back in pages, the server's memory grows by far less than the document (held whole as JSON
    # objects it would take several times its size; measured here: ~10 MB, ~6 MB after the pages).
    copies = 28
    rows = [{**r, "case": k * 24 + r["case"]} for k in range(copies) for r in big["rows"]]
    doc = {**big, "rows": rows}
    size_mb = len(json.dumps(rows)) / 2**20
    assert size_mb > 35
    with Client(server.url) as client:
        warm = client.import_study({**big, "rows": big["rows"][:400]})  # the allocator's pools
        assert sum(1 for _ in client.study_rows(warm["id"], page_size=2000)) == 400
        before = rss_mb(server)
        sid = client.import_study(doc)["id"]
        after_import = rss_mb(server)
        n = 0
        for got, want in zip(client.study_rows(sid, page_size=2000), rows):
            assert got == want
            n += 1
        assert n == len(rows)
    after_pages = rss_mb(server)
    assert after_import - before < 30 and after_pages - before < 40, \
        (before, after_import, after_pages, size_mb)
