"""Fixtures of the `lass serve` tests: the real build/lass on a free port with a real SQLite file
in a temporary folder, and validation of every response against api/openapi.json."""
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import jsonschema
import pytest
import requests

ROOT = pathlib.Path(__file__).resolve().parents[2]
LASS_EXE = os.environ.get("LASS_EXE", str(ROOT / "build" / "lass"))
OPENAPI = json.loads((ROOT / "api" / "openapi.json").read_text())


class Server:
    """One `lass serve` process; stop() always ends it (SIGTERM, then SIGKILL). `uid`: run it as
    that user (setpriv execs in place, so proc.pid is the server's), for faults root ignores.
    `env`: its environment (default: this one); `preexec_fn`: run in the child before exec
    (resource limits)."""

    def __init__(self, db, *args, uid=None, env=None, preexec_fn=None):
        self.db = str(db)
        self.args = list(args)
        prefix = [] if uid is None else ["setpriv", f"--reuid={uid}", f"--regid={uid}",
                                         "--clear-groups", "--"]
        self.proc = subprocess.Popen(
            [*prefix, LASS_EXE, "serve", "--port", "0", "--db", self.db, *self.args],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
            preexec_fn=preexec_fn)
        line = self.proc.stdout.readline()
        assert line.startswith("listening on http://"), (line, self.proc.stderr.read())
        self.url = line.split()[-1]
        self.authority = self.url[len("http://"):]  # the Host a loopback-bound server accepts
        self.ws_url = "ws" + self.url[len("http"):]
        # The log (one line per request) is read as it comes: a full pipe would block the server.
        self._log = []
        self._log_lock = threading.Lock()
        self._log_reader = threading.Thread(target=self._read_log, daemon=True)
        self._log_reader.start()

    def _read_log(self):
        for line in self.proc.stderr:
            with self._log_lock:
                self._log.append(line.rstrip("\n"))

    def log_lines(self):
        """The server's standard error so far, one string per line."""
        with self._log_lock:
            return list(self._log)

    def get(self, path, **kw):
        return requests.get(self.url + path, timeout=30, **kw)

    # Every change is sent as JSON, with or without a body (415 otherwise, docs/api.md).
    def post(self, path, body=None, **kw):
        headers = {"Content-Type": "application/json", **kw.pop("headers", {})}
        return requests.post(self.url + path, json=body, timeout=30, headers=headers, **kw)

    def delete(self, path, **kw):
        headers = {"Content-Type": "application/json", **kw.pop("headers", {})}
        return requests.delete(self.url + path, timeout=30, headers=headers, **kw)

    def wait_run(self, run_id, statuses=("completed", "failed", "cancelled", "interrupted"),
                 timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            doc = self.get(f"/api/runs/{run_id}").json()
            if doc["status"] in statuses:
                return doc
            time.sleep(0.05)
        raise AssertionError(f"run {run_id} still {doc['status']}")

    def stop(self, sig=signal.SIGTERM, timeout=10):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log_reader.join(timeout=10)
        self.proc.stdout.close()
        self.proc.stderr.close()
        return self.proc.returncode


@pytest.fixture
def start_server(tmp_path):
    started = []

    def start(*args, db=None, uid=None, env=None, preexec_fn=None):
        s = Server(db or tmp_path / "lass.db", *args, uid=uid, env=env, preexec_fn=preexec_fn)
        started.append(s)
        return s

    yield start
    for s in started:
        s.stop()


@pytest.fixture
def server(start_server):
    return start_server("--workers", "2")


def schema_of(name):
    """A component schema, resolvable on its own (components carried along)."""
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "components": OPENAPI["components"], "$ref": f"#/components/schemas/{name}"}


def validate_frame(frame, name):
    jsonschema.Draft202012Validator(schema_of(name)).validate(frame)


def check(response, path, method, status):
    """Asserts the status and validates the body against the OpenAPI response schema."""
    assert response.status_code == status, (response.status_code, response.text[:500])
    op = OPENAPI["paths"][path][method.lower()]
    assert str(status) in op["responses"], f"{method} {path} {status} is not documented"
    spec = op["responses"][str(status)]
    if "content" not in spec:
        assert response.content == b""
        return None
    ctype = response.headers["Content-Type"].split(";")[0]
    assert ctype in spec["content"], (ctype, list(spec["content"]))
    if ctype in ("text/csv", "text/plain"):
        return response.text
    body = response.json()
    schema = dict(spec["content"][ctype]["schema"])
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["components"] = OPENAPI["components"]
    jsonschema.Draft202012Validator(schema).validate(body)
    return body


# Abort sweeps and Monte Carlo studies: one life cycle (the server's BatchRunner).
ENDED = ("completed", "failed", "cancelled", "interrupted")


def rss_mb(server):
    """The server process's resident memory, MiB."""
    with open(f"/proc/{server.proc.pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS")


def wait_batch(server, collection, bid, until, timeout=120):
    """Polls GET /api/{collection}/{id} ("sweeps" or "studies"; each response validated) until
    until(doc); bounded."""
    deadline = time.time() + timeout
    while True:
        doc = check(server.get(f"/api/{collection}/{bid}"), f"/api/{collection}/{{id}}", "GET", 200)
        if until(doc):
            return doc
        assert time.time() < deadline, f"{collection} {bid} still {doc['status']} {doc['progress']}"
        time.sleep(0.05)


def moving(doc):
    """A long batch caught while it runs (the test acts on it then); failing when it ended first."""
    assert doc["status"] in ("queued", "running"), f"the long batch ended first: {doc['status']}"
    return doc["status"] == "running" and 0 < doc["progress"]["fraction"] < 1
