"""GET /metrics (docs/operations.md, "Metrics") against the real server and a real SQLite file:
the Prometheus text exposition format 0.0.4 checked by a parser of its grammar written here, and
counters that move exactly with the work done."""
import asyncio
import math
import re
import shutil
import socket
import subprocess
import time

import pytest
import requests
import websockets

from conftest import OPENAPI, ROOT, check
from test_faults import unprivileged_dir  # noqa: F401 (a fixture)
from test_telemetry import collect

CONTENT_TYPE = "text/plain; version=0.0.4; charset=utf-8"
# The nominal flight, unpaced: completed in a fraction of a second.
QUICK = {"label": "quick"}

NAME = r"[a-zA-Z_:][a-zA-Z0-9_:]*"
LABEL = r'([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\\n]|\\[\\"n])*)"'
VALUE = r"[+-]?(?:\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?|Inf)|NaN"
SAMPLE = re.compile(rf"({NAME})(?:\{{({LABEL}(?:,{LABEL})*)?\}})? ({VALUE})(?: -?\d+)?")
HELP = re.compile(rf"# HELP ({NAME}) (.*)")
TYPE = re.compile(rf"# TYPE ({NAME}) (counter|gauge|histogram|summary|untyped)")
ESCAPES = {"\\\\": "\\", '\\"': '"', "\\n": "\n"}


def parse(text):
    """The exposition as {family: {"type", "help", "samples": [(name, labels, value)]}}; asserts
    the grammar: every line a HELP, a TYPE or a sample; names and labels well formed; each family
    typed once before its samples, which follow it together; no series twice; histograms'
    buckets cumulative in ascending `le`, ending at +Inf equal to _count, with a _sum."""
    assert text.endswith("\n"), "the exposition ends with a newline"
    families, current, seen = {}, None, set()
    for n, line in enumerate(text[:-1].split("\n"), 1):
        if m := HELP.fullmatch(line):
            fam = families.setdefault(m[1], {"type": None, "help": None, "samples": []})
            assert fam["help"] is None and not fam["samples"], f"line {n}: HELP again: {line}"
            fam["help"], current = m[2], m[1]
            continue
        if m := TYPE.fullmatch(line):
            fam = families.setdefault(m[1], {"type": None, "help": None, "samples": []})
            assert fam["type"] is None and not fam["samples"], f"line {n}: TYPE again: {line}"
            fam["type"], current = m[2], m[1]
            continue
        assert not line.startswith("#"), f"line {n}: a comment that is not HELP or TYPE: {line}"
        m = SAMPLE.fullmatch(line)
        assert m, f"line {n}: not a sample: {line!r}"
        name, value = m[1], float(m[m.lastindex])
        labels = {}
        if m[2]:
            for k, v in re.findall(LABEL, m[2]):
                assert k not in labels, f"line {n}: label {k} twice"
                labels[k] = re.sub(r'\\[\\"n]', lambda e: ESCAPES[e[0]], v)
        fam_name = name
        if current and families[current]["type"] == "histogram" and name in (
                current + "_bucket", current + "_sum", current + "_count"):
            fam_name = current
        assert fam_name == current and families[current]["type"], \
            f"line {n}: sample {name} outside its family's TYPE block (in {current})"
        key = (name, tuple(sorted(labels.items())))
        assert key not in seen, f"line {n}: series again: {line}"
        seen.add(key)
        families[current]["samples"].append((name, labels, value))
    for fname, fam in families.items():
        assert fam["type"], f"{fname} has no TYPE"
        if fam["type"] == "histogram":
            check_histogram(fname, fam["samples"])
    return families


def check_histogram(name, samples):
    series = {}
    for sname, labels, value in samples:
        rest = tuple(sorted((k, v) for k, v in labels.items() if k != "le"))
        s = series.setdefault(rest, {"buckets": [], "sum": None, "count": None})
        if sname == name + "_bucket":
            assert "le" in labels, f"{name}: a bucket without le"
            s["buckets"].append((float(labels["le"]), value))
        elif sname == name + "_sum":
            s["sum"] = value
        else:
            s["count"] = value
    for rest, s in series.items():
        les = [le for le, _ in s["buckets"]]
        counts = [c for _, c in s["buckets"]]
        assert les == sorted(les) and len(set(les)) == len(les), (name, rest, les)
        assert les and les[-1] == math.inf, f"{name}{rest}: no +Inf bucket"
        assert counts == sorted(counts), f"{name}{rest}: buckets not cumulative: {counts}"
        assert s["count"] == counts[-1], f"{name}{rest}: +Inf {counts[-1]} != _count {s['count']}"
        assert s["sum"] is not None, f"{name}{rest}: no _sum"


def value(families, name, **labels):
    """The value of the one sample `name` whose labels include `labels` (0 if none)."""
    fam = families[re.sub(r"_(bucket|sum|count)$", "", name)] if name not in families else \
        families[name]
    found = [v for n, ls, v in fam["samples"]
             if n == name and all(ls.get(k) == w for k, w in labels.items())]
    assert len(found) <= 1, (name, labels, found)
    return found[0] if found else 0


def scrape(s, session=None):
    r = (session or requests).get(s.url + "/metrics", timeout=30)
    check(r, "/metrics", "GET", 200)
    assert r.headers["Content-Type"] == CONTENT_TYPE
    return parse(r.text)


def test_the_parser_refuses_what_the_grammar_does_not_allow():
    good = ("# HELP a_total A.\n# TYPE a_total counter\na_total{x=\"1\\\"\\n\\\\\"} 2\n"
            "# TYPE h histogram\nh_bucket{le=\"1\"} 1\nh_bucket{le=\"+Inf\"} 2\nh_sum 3\nh_count 2\n")
    fams = parse(good)
    assert fams["a_total"]["samples"] == [("a_total", {"x": '1"\n\\'}, 2.0)]
    for bad in ("a 1\n",                                           # no TYPE
                "# TYPE a gauge\n1a 1\n",                          # name
                "# TYPE a gauge\na{x=1} 1\n",                      # unquoted label value
                "# TYPE a gauge\na{x=\"\\t\"} 1\n",                # unknown escape
                "# TYPE a gauge\na 1_000\n",                       # value
                "# TYPE a gauge\na 1\na 2\n",                      # series twice
                "# TYPE a gauge\n# TYPE a gauge\n",                # TYPE twice
                "# comment\n",
                "# TYPE h histogram\nh_bucket{le=\"1\"} 2\nh_bucket{le=\"+Inf\"} 1\nh_sum 1\n"
                "h_count 1\n",                                     # not cumulative
                "# TYPE h histogram\nh_bucket{le=\"+Inf\"} 2\nh_sum 1\nh_count 3\n"):  # +Inf
        with pytest.raises(AssertionError):
            parse(bad)


def test_the_exposition_follows_the_grammar_after_work(server):
    rid = server.post("/api/runs", QUICK).json()["id"]
    server.wait_run(rid)
    server.get("/api/runs/999999")
    server.get("/")

    def routes_of(fams):
        return {ls["route"] for f in ("lass_http_requests_total",
                                      "lass_http_request_duration_seconds")
                for _, ls, _ in fams[f]["samples"]}

    # A request is counted once its answer is written, which can be just after the client has
    # read it (on another connection): scrape until the last one shows, for at most 10 s.
    deadline = time.time() + 10
    fams = scrape(server)
    while not {"/api/runs", "/api/runs/{id}", "static"} <= routes_of(fams) and \
            time.time() < deadline:
        time.sleep(0.05)
        fams = scrape(server)
    want = {"lass_http_requests_total": "counter", "lass_http_request_duration_seconds":
            "histogram", "lass_runs_total": "counter", "lass_runs_running": "gauge",
            "lass_runs_queued": "gauge", "lass_runs_queue_limit": "gauge",
            "lass_run_duration_seconds": "histogram", "lass_sweeps_total": "counter",
            "lass_telemetry_clients": "gauge", "lass_telemetry_frames_dropped_total": "counter",
            "lass_storage_write_seconds": "histogram", "lass_storage_queue_depth": "gauge",
            "lass_storage_errors_total": "counter", "lass_build_info": "gauge",
            "process_resident_memory_bytes": "gauge", "process_open_fds": "gauge",
            "process_start_time_seconds": "gauge"}
    assert {f: fams[f]["type"] for f in want if f in fams} == want
    assert all(fams[f]["help"] for f in fams)
    # Routes by pattern only: every route label is a documented path, "static" or "unmatched".
    routes = routes_of(fams)
    assert {"/api/runs", "/api/runs/{id}", "static"} <= routes
    assert routes <= set(OPENAPI["paths"]) | {"static", "unmatched"}, routes
    assert not any(re.search(r"/\d", r) for r in routes)


def wait_on(session, server, rid, timeout=60):
    deadline = time.time() + timeout
    while True:
        doc = session.get(f"{server.url}/api/runs/{rid}", timeout=30).json()
        if doc["status"] in ("completed", "failed", "cancelled", "interrupted"):
            return doc
        assert time.time() < deadline, f"run {rid} still {doc['status']}"
        time.sleep(0.05)


def test_counters_move_exactly_with_the_work(server):
    session = requests.Session()  # one connection: each request is counted before the next
    before = scrape(server, session)
    ids = [server.post("/api/runs", QUICK).json()["id"] for _ in range(3)]
    # Polled on the session's connection too: a request is counted when its response has been
    # written, and a connection reads its next request only after that, so the last poll is
    # counted before `mid` is scraped (a poll on another connection may be counted after it).
    docs = [wait_on(session, server, rid) for rid in ids]
    assert [d["status"] for d in docs] == ["completed"] * 3
    mid = scrape(server, session)
    assert value(mid, "lass_runs_total", status="completed") - \
        value(before, "lass_runs_total", status="completed") == 3
    assert value(mid, "lass_run_duration_seconds_count") - \
        value(before, "lass_run_duration_seconds_count") == 3
    assert value(mid, "lass_runs_total", status="failed") == 0
    assert value(mid, "lass_storage_write_seconds_count") > \
        value(before, "lass_storage_write_seconds_count")
    assert value(mid, "lass_storage_errors_total") == 0
    assert value(mid, "lass_runs_running") == 0 and value(mid, "lass_runs_queued") == 0

    n = 7
    for _ in range(n):
        assert session.get(f"{server.url}/api/runs/{ids[0]}", timeout=30).status_code == 200
    missing = session.get(f"{server.url}/api/runs/999999", timeout=30)
    assert missing.status_code == 404
    assert session.get(f"{server.url}/api/no-such-route", timeout=30).status_code == 404
    assert session.request("FROB", f"{server.url}/api/health", timeout=30).status_code == 405
    after = scrape(server, session)
    key = {"method": "GET", "route": "/api/runs/{id}"}

    def moved(name, **labels):
        return value(after, name, **labels) - value(mid, name, **labels)

    assert moved("lass_http_requests_total", code="200", **key) == n
    assert moved("lass_http_requests_total", code="404", **key) == 1
    assert moved("lass_http_requests_total", method="GET", route="unmatched", code="404") == 1
    assert moved("lass_http_requests_total", method="other", route="/api/health", code="405") == 1
    assert moved("lass_http_requests_total", method="GET", route="/metrics", code="200") == 1
    assert moved("lass_http_request_duration_seconds_count", **key) == n + 1
    labels = [ls for _, ls, _ in after["lass_http_requests_total"]["samples"]]
    assert not any(str(ids[0]) in ls["route"] or "999999" in ls["route"] or
                   ls["method"] == "FROB" for ls in labels), labels


def test_a_cancelled_run_is_counted_under_its_status(server):
    before = scrape(server)
    rid = server.post("/api/runs", {"realtime_factor": 1}).json()["id"]
    server.wait_run(rid, statuses=("running",), timeout=30)
    assert value(scrape(server), "lass_runs_running") == 1
    check(server.post(f"/api/runs/{rid}/cancel"), "/api/runs/{id}/cancel", "POST", 202)
    assert server.wait_run(rid)["status"] == "cancelled"
    after = scrape(server)
    assert value(after, "lass_runs_total", status="cancelled") - \
        value(before, "lass_runs_total", status="cancelled") == 1
    assert value(after, "lass_runs_total", status="completed") == \
        value(before, "lass_runs_total", status="completed")
    assert value(after, "lass_run_duration_seconds_count") - \
        value(before, "lass_run_duration_seconds_count") == 1
    assert value(after, "lass_runs_running") == 0


def test_a_telemetry_client_is_counted_while_open(server):
    rid = server.post("/api/runs", {"realtime_factor": 1}).json()["id"]
    server.wait_run(rid, statuses=("running",), timeout=30)
    before = scrape(server)
    assert value(before, "lass_telemetry_clients") == 0

    async def follow():
        async with websockets.connect(f"{server.ws_url}/api/runs/{rid}/telemetry") as ws:
            assert '"hello"' in await ws.recv()
            return value(scrape(server), "lass_telemetry_clients")

    assert asyncio.run(follow()) == 1
    deadline = time.time() + 10
    while value(scrape(server), "lass_telemetry_clients") != 0 and time.time() < deadline:
        time.sleep(0.05)
    after = scrape(server)
    assert value(after, "lass_telemetry_clients") == 0
    route = "/api/runs/{id}/telemetry"
    assert value(after, "lass_http_requests_total", method="GET", route=route, code="101") - \
        value(before, "lass_http_requests_total", method="GET", route=route, code="101") == 1
    assert value(after, "lass_telemetry_frames_dropped_total") == 0
    server.post(f"/api/runs/{rid}/cancel")


def test_sweeps_are_counted_by_kind_and_status(server):
    before = scrape(server)
    body = {"scenario": {"abort": {"enabled": True}}, "from_s": 100, "to_s": 110, "step_s": 10}
    sid = check(server.post("/api/sweeps", body), "/api/sweeps", "POST", 201)["id"]
    deadline = time.time() + 120
    while server.get(f"/api/sweeps/{sid}").json()["status"] not in ("completed", "failed"):
        assert time.time() < deadline
        time.sleep(0.1)
    after = scrape(server)
    assert value(after, "lass_sweeps_total", kind="sweep", status="completed") - \
        value(before, "lass_sweeps_total", kind="sweep", status="completed") == 1
    assert value(after, "lass_sweeps_total", kind="study", status="completed") == 0


def test_process_build_and_limit_gauges(start_server):
    s = start_server("--workers", "2", "--queue", "5")
    fams = scrape(s)
    assert value(fams, "process_open_fds") > 0
    assert value(fams, "process_resident_memory_bytes") > 1e6
    assert time.time() - 3600 < value(fams, "process_start_time_seconds") <= time.time() + 1
    version = s.get("/api/health").json()["version"]
    assert [(ls, v) for _, ls, v in fams["lass_build_info"]["samples"]] == \
        [({"version": version}, 1.0)]
    assert value(fams, "lass_runs_queue_limit") == 5
    assert value(fams, "lass_runs_workers") == 2


def test_metrics_follow_the_token_policy_of_reads(start_server):
    """With a token, changes need it (401) and reads do not: /metrics is a read."""
    s = start_server("--token", "s3cret")
    session = requests.Session()  # one connection: the POST is counted before the scrape
    r = session.post(s.url + "/api/runs", json=QUICK, timeout=30,
                     headers={"Content-Type": "application/json"})
    assert r.status_code == 401
    assert s.get("/api/health").status_code == 200
    fams = scrape(s, session)  # no Authorization header
    assert value(fams, "lass_http_requests_total", method="POST", route="/api/runs",
                 code="401") == 1
    r = requests.get(s.url + "/metrics", headers={"Authorization": "Bearer wrong"}, timeout=30)
    assert r.status_code == 200
    # The loopback server's Host check holds for it as for every request.
    r = requests.get(s.url + "/metrics", headers={"Host": "evil.example"}, timeout=30)
    assert r.status_code == 403


def test_every_metric_is_documented_with_its_type(server):
    """docs/operations.md's Metrics table names every family served, with its type."""
    docs = (ROOT / "docs" / "operations.md").read_text()
    section = docs.split("## Metrics", 1)[1].split("\n## ", 1)[0]
    rows = dict(re.findall(r"^\| `(\w+)` \| (\w+) \|", section, re.M))
    fams = scrape(server)
    assert {f: fams[f]["type"] for f in fams} == rows


def test_storage_errors_are_counted(start_server, unprivileged_dir):
    """A read-only archive (made across a restart, as test_faults.py does): every write that
    fails is counted in lass_storage_errors_total, the alert rule's counter."""
    d, uid = unprivileged_dir
    db = d / "ro.db"
    s = start_server("--workers", "2", db=db, uid=uid)
    assert s.wait_run(s.post("/api/runs", QUICK).json()["id"])["status"] == "completed"
    assert s.stop() == 0
    try:
        for p in d.glob("ro.db*"):
            p.chmod(0o444)
        s = start_server("--workers", "2", db=db, uid=uid)
        session = requests.Session()  # one connection: each POST is counted before the scrape
        assert value(scrape(s, session), "lass_storage_errors_total") == 0
        for _ in range(3):
            r = session.post(s.url + "/api/runs", json=QUICK, timeout=30,
                             headers={"Content-Type": "application/json"})
            assert r.status_code == 503
        after = scrape(s, session)
    finally:
        for p in d.glob("ro.db*"):
            p.chmod(0o644)
    assert value(after, "lass_storage_errors_total") == 3
    assert value(after, "lass_http_requests_total", method="POST", route="/api/runs",
                 code="503") == 3
    assert value(after, "lass_runs_total", status="failed") == 0  # no run was made


def test_a_slow_telemetry_client_is_counted_with_the_frames_it_missed(start_server):
    """As test_telemetry.py's slow client: closed with 1013 once more than --ws-max-lag frames
    wait for it; those frames are counted as dropped."""
    s = start_server("--ws-max-lag", "8")
    rid = s.post("/api/runs", {"realtime_factor": 100}).json()["id"]
    s.wait_run(rid, statuses=("running",))
    host, port = s.authority.split(":")
    slow_sock = socket.socket()
    slow_sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)  # little room in the kernel
    slow_sock.connect((host, int(port)))
    _, code = asyncio.run(collect(f"{s.ws_url}/api/runs/{rid}/telemetry", read_delay=0.05,
                                  sock=slow_sock))
    assert code == 1013
    fams = scrape(s)
    assert value(fams, "lass_telemetry_clients_dropped_total") == 1
    assert value(fams, "lass_telemetry_frames_dropped_total") > 8
    s.post(f"/api/runs/{rid}/cancel")


PROMTOOL = shutil.which("promtool")  # Debian's prometheus package (scripts/setup)
needs_promtool = pytest.mark.skipif(PROMTOOL is None, reason="no promtool (apt install prometheus)")


def docs_yaml():
    """The YAML blocks of docs/operations.md's Metrics section: the scrape config, the rules."""
    docs = (ROOT / "docs" / "operations.md").read_text()
    section = docs.split("## Metrics", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```yaml\n(.*?)```", section, re.S)
    assert len(blocks) == 2, blocks
    return blocks


def promtool(*args, stdin=None):
    r = subprocess.run([PROMTOOL, *args], input=stdin, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


@needs_promtool
def test_promtool_accepts_the_exposition(server):
    rid = server.post("/api/runs", QUICK).json()["id"]
    server.wait_run(rid)
    promtool("check", "metrics", stdin=server.get("/metrics").text)


@needs_promtool
def test_the_documented_scrape_config_and_alert_rules_are_valid_and_fire(tmp_path):
    """promtool checks the docs' prometheus.yml and rules, then runs the rules on made-up series:
    the queue alert fires after 5 minutes at >= 90 % of the limit, not before nor below it; the
    storage alert fires while errors grow and ends when they stop."""
    config, rules = docs_yaml()
    (tmp_path / "prometheus.yml").write_text(config)
    promtool("check", "config", str(tmp_path / "prometheus.yml"))
    (tmp_path / "rules.yml").write_text(rules)
    promtool("check", "rules", str(tmp_path / "rules.yml"))
    # Annotations quote $value (extrapolated by increase()): the unit test compares labels only.
    bare = re.sub(r"\n( +)annotations:\n(?:\1 +.*\n)*", "\n", rules)
    assert "annotations" not in bare and "alert: LassStorageErrors" in bare
    (tmp_path / "bare.yml").write_text(bare)
    (tmp_path / "test.yml").write_text("""
rule_files: [bare.yml]
evaluation_interval: 1m
tests:
  - interval: 1m
    input_series:
      - series: 'lass_runs_queued{instance="full"}'
        values: '0 60x15'
      - series: 'lass_runs_queue_limit{instance="full"}'
        values: '64x16'
      - series: 'lass_runs_queued{instance="busy"}'
        values: '40x16'
      - series: 'lass_runs_queue_limit{instance="busy"}'
        values: '64x16'
      - series: 'lass_storage_errors_total{instance="full"}'
        values: '0 0 0 2 2 2 2 2 2 2 2 2 2 2 2 2'
    alert_rule_test:
      - {eval_time: 4m, alertname: LassRunQueueSaturated, exp_alerts: []}
      - eval_time: 7m
        alertname: LassRunQueueSaturated
        exp_alerts: [{exp_labels: {severity: warning, instance: full}}]
      - eval_time: 2m
        alertname: LassStorageErrors
        exp_alerts: []
      - eval_time: 5m
        alertname: LassStorageErrors
        exp_alerts: [{exp_labels: {severity: critical, instance: full}}]
      - {eval_time: 15m, alertname: LassStorageErrors, exp_alerts: []}
""")
    assert "SUCCESS" in promtool("test", "rules", str(tmp_path / "test.yml"))
