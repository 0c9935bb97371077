"""Regressions for what the fuzz targets' work found (docs/fuzzing.md): a response that quotes
bytes which are not UTF-8 threw from json::dump inside Routes::handle's catch block, and the
uncaught exception ended the whole server; one unauthenticated request was enough."""
import json
import os

from conftest import check

# 'a' then 40 two-byte characters: the 60-byte cut of short_value fell inside a character.
LONG_UTF8 = "a" + "\u00e9" * 40


def test_non_utf8_path_segment_is_a_404_and_the_server_lives(server):
    r = server.get("/api/scenarios/%ff%fe")
    body = check(r, "/api/scenarios/{name}", "GET", 404)
    assert "\ufffd" in body["detail"]  # the bad bytes are quoted as U+FFFD
    check(server.get("/api/health"), "/api/health", "GET", 200)


def test_non_utf8_query_value_is_a_400(server):
    body = check(server.get("/api/runs?status=%c3"), "/api/runs", "GET", 400)
    assert body["errors"][0]["path"] == "?status"
    check(server.get("/api/health"), "/api/health", "GET", 200)


def test_long_non_ascii_value_is_named_in_a_422(server):
    data = json.dumps({"scenario": {"minor_step_s": LONG_UTF8}}, ensure_ascii=False).encode()
    r = server.post("/api/runs", data=data, headers={"Content-Type": "application/json"})
    body = check(r, "/api/runs", "POST", 422)
    err = body["errors"][0]  # the value's error first (then the rule the fallback breaks)
    assert err["path"] == "/scenario/minor_step_s"
    assert err["message"].startswith('"a\u00e9\u00e9') and "\ufffd" not in err["message"]
    assert err["message"].endswith("...: must be a finite number")
    check(server.get("/api/health"), "/api/health", "GET", 200)


def test_vehicle_file_is_refused_over_http_and_no_file_is_read(server, tmp_path):
    """A client-named vehicle_file let a request probe the server's files: the 422 quoted the
    parse error ("last read: 'r'" for /etc/passwd), and a FIFO would have blocked an I/O thread."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    runs_before = server.get("/api/runs").content
    for path in ("/etc/passwd", str(fifo), "data/vehicles/lass-161c.json"):
        for route, body in (("/api/runs", {"scenario": {"vehicle_file": path}}),
                            ("/api/sweeps", {"scenario": {"vehicle_file": path},
                                             "from_s": 100, "to_s": 110, "step_s": 10})):
            r = server.post(route, body)
            got = check(r, route, "POST", 422)
            assert got["errors"][0]["path"] == "/scenario/vehicle_file", got
            assert "last read" not in r.text and path not in r.text
    assert server.get("/api/runs").content == runs_before
    check(server.get("/api/health"), "/api/health", "GET", 200)
