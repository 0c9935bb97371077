"""`Client`: the `lass serve` REST API (docs/api.md) for analysis in Python, each read a
DataFrame where it is a table."""
import json
import os
import pathlib
import time

import pandas as pd
import requests

from . import tables, telemetry
from .errors import LassError

ENDED = ("completed", "failed", "cancelled", "interrupted")

# Bytes of one part of an import in parts (its JSON as sent): under the server's 1 MiB body.
PART_BYTES = 900_000


def scenario_value(scenario):
    """What a request's `scenario` member holds: a dict as it is; a `pathlib.Path`, or a string
    naming an existing file or ending in `.json`, read as a JSON file; any other string is a
    built-in scenario's name, which the server resolves (GET /api/scenarios; an unknown name is
    its 422 listing every name)."""
    if isinstance(scenario, dict):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        text = os.fspath(scenario)
        if isinstance(scenario, os.PathLike) or text.endswith(".json") or os.path.isfile(text):
            return json.loads(pathlib.Path(text).read_text())
        return text
    raise TypeError("scenario: a dict, a file path or a built-in name, "
                    f"not {type(scenario).__name__}")


class Client:
    """One `lass serve` at `base_url` (`http://127.0.0.1:8080`). `token`: sent as
    `Authorization: Bearer` on every request (a token server needs it on every POST and DELETE);
    `timeout`: seconds per HTTP request. Every failed request raises `LassError`."""

    def __init__(self, base_url, token=None, timeout=30.0):
        self.base_url = base_url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self._http = requests.Session()
        if token is not None:
            self._http.headers["Authorization"] = f"Bearer {token}"
        self._dictionary = None

    def close(self):
        self._http.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --- HTTP -----------------------------------------------------------------------------

    def _request(self, method, path, body=None, params=None, headers=None):
        headers = dict(headers or {})
        if method in ("POST", "DELETE"):
            # Every change is sent as JSON, with or without a body (415 otherwise).
            headers["Content-Type"] = "application/json"
        data = None if body is None else json.dumps(body)
        r = self._http.request(method, self.base_url + path, data=data, params=params,
                               headers=headers, timeout=self.timeout)
        if r.status_code >= 400:
            raise LassError.from_response(r)
        return r.json() if r.content else None

    def _get(self, path, params=None):
        return self._request("GET", path, params=params)

    def _post(self, path, body=None, headers=None):
        return self._request("POST", path, body=body, headers=headers)

    def _pages(self, path, member, params, limit=None):
        """Every item of a paged list (`{member: [...], next}`), following `next` until null or
        `limit` items."""
        params = {k: v for k, v in params.items() if v is not None}
        items = []
        while True:
            page = self._get(path, params)
            items += page[member]
            if page.get("next") is None or (limit is not None and len(items) >= limit):
                return items if limit is None else items[:limit]
            params["cursor"] = page["next"]

    def _wait(self, path, poll_s, max_wait_s):
        deadline = None if max_wait_s is None else time.monotonic() + max_wait_s
        while True:
            doc = self._get(path)
            if doc["status"] in ENDED:
                return doc
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"{path} still {doc['status']} after {max_wait_s} s")
            time.sleep(poll_s)

    # --- the service ----------------------------------------------------------------------

    def health(self):
        return self._get("/api/health")

    def parameters(self):
        """The telemetry dictionary (GET /api/parameters): one row per key with its `unit`,
        `name`, `group`, `format`, `description` and `lass_symbol`."""
        return pd.DataFrame.from_records(self._parameters(), columns=[
            "key", "unit", "name", "lass_symbol", "group", "format", "description"])

    def _parameters(self):
        if self._dictionary is None:
            self._dictionary = self._get("/api/parameters")["parameters"]
        return self._dictionary

    def scenarios(self):
        """The built-in scenarios' names."""
        return [s["name"] for s in self._get("/api/scenarios")["scenarios"]]

    def scenario(self, name):
        """A built-in scenario's document, every field filled in."""
        return self._get(f"/api/scenarios/{requests.utils.quote(name, safe='')}")

    # --- runs -----------------------------------------------------------------------------

    def run(self, scenario=None, wait=True, poll_s=0.2, realtime_factor=None, label=None,
            idempotency_key=None, max_wait_s=None):
        """Queues a run (POST /api/runs) of `scenario` (a dict, partial ones take the nominal's
        defaults; a built-in name; a JSON file path; None: the nominal). `wait`: polls every
        `poll_s` until it has ended and returns the run document with its `result`; otherwise
        the queued run's document at once."""
        body = {}
        if scenario is not None:
            body["scenario"] = scenario_value(scenario)
        if realtime_factor is not None:
            body["realtime_factor"] = realtime_factor
        if label is not None:
            body["label"] = label
        headers = {"Idempotency-Key": idempotency_key} if idempotency_key else None
        doc = self._post("/api/runs", body, headers=headers)
        return self.wait_run(doc["id"], poll_s, max_wait_s) if wait else doc

    def wait_run(self, run_id, poll_s=0.2, max_wait_s=None):
        """The run document once the run has ended (completed, failed, cancelled, interrupted)."""
        return self._wait(f"/api/runs/{int(run_id)}", poll_s, max_wait_s)

    def get_run(self, run_id):
        return self._get(f"/api/runs/{int(run_id)}")

    def runs(self, status=None, label=None, limit=None):
        """Run summaries newest first, every page (or the first `limit`) as a DataFrame, nested
        members flattened (`progress.t_s`, `links.self`)."""
        page = 500 if limit is None else min(int(limit), 500)
        runs = self._pages("/api/runs", "runs", {"status": status, "label": label, "limit": page},
                           limit)
        return tables.records_frame(runs, first=("id", "status", "label"))

    def cancel(self, run_id):
        """Cancels a queued or running run (202); returns the run document."""
        return self._post(f"/api/runs/{int(run_id)}/cancel")

    def delete(self, run_id):
        """Deletes a finished run with its samples and events (409 while it flies)."""
        self._request("DELETE", f"/api/runs/{int(run_id)}")

    def abort(self, run_id, mode, failure=None, site_name=None):
        """Commands an abort now in a flying run (POST /api/runs/{id}/abort); returns the
        server's answer `{accepted, mode, failure, site_name, t_s}`."""
        body = {"mode": mode}
        if failure is not None:
            body["failure"] = failure
        if site_name is not None:
            body["site_name"] = site_name
        return self._post(f"/api/runs/{int(run_id)}/abort", body)

    def samples(self, run_id, fields=None, from_s=None, to_s=None, page_size=10000):
        """Every stored sample of a run (or those from `from_s` to `to_s`), ascending in time, as
        a DataFrame: one column per telemetry key (`fields`: those and `t_s`), the units in
        `df.attrs["units"]` and the READO symbols in `df.attrs["symbols"]`. Pages of `page_size`
        (at most 10,000) are read until the server's `next` is null."""
        params = {"limit": page_size, "from_s": from_s, "to_s": to_s,
                  "fields": ",".join(fields) if fields else None}
        samples = self._pages(f"/api/runs/{int(run_id)}/samples", "samples", params)
        return tables.samples_frame(samples, self._parameters(), int(run_id))

    def events(self, run_id):
        """The run's events in time order (`t_s`, `kind`, `detail`), flight and service events
        (the live determinator's region calls) together."""
        events = self._get(f"/api/runs/{int(run_id)}/events")["events"]
        return tables.events_frame(events, int(run_id))

    def telemetry(self, run_id, fields=None):
        """The run's live WebSocket frames as dicts, `hello` first, then `sample`/`event`/
        `abort_modes` frames, ending after `end` (a finished run is replayed from the archive).
        `fields`: samples carry only those keys and `t_s`. Raises `telemetry.TelemetryClosed`
        if the server closes before `end`."""
        url = "ws" + self.base_url[len("http"):] + f"/api/runs/{int(run_id)}/telemetry"
        headers = {"Authorization": f"Bearer {self.token}"} if self.token is not None else {}
        return telemetry.frames(url, headers, fields=fields, open_timeout=self.timeout)

    # --- sweeps and studies ---------------------------------------------------------------

    def sweep(self, scenario, from_s, to_s, step_s=5.0, label=None, wait=True, poll_s=0.2,
              max_wait_s=None):
        """An abort sweep (POST /api/sweeps): the scenario's abort flown at every `step_s` from
        `from_s` to `to_s`. `wait`: the rows as a DataFrame (`sweep_frame`) once it has ended;
        otherwise the queued sweep's document."""
        body = {"scenario": scenario_value(scenario), "from_s": from_s, "to_s": to_s,
                "step_s": step_s}
        if label is not None:
            body["label"] = label
        doc = self._post("/api/sweeps", body)
        return self.wait_sweep(doc["id"], poll_s, max_wait_s) if wait else doc

    def get_sweep(self, sweep_id):
        return self._get(f"/api/sweeps/{int(sweep_id)}")

    def wait_sweep(self, sweep_id, poll_s=0.2, max_wait_s=None):
        """The ended sweep's rows, one per abort time, nested members flattened with dots
        (`settings.mode`, `available.orbit`); `attrs["summary"]`, `attrs["sweep"]` (the document
        without rows: status, error, request), `attrs["id"]`."""
        return tables.sweep_frame(self._wait(f"/api/sweeps/{int(sweep_id)}", poll_s, max_wait_s))

    def cancel_sweep(self, sweep_id):
        return self._post(f"/api/sweeps/{int(sweep_id)}/cancel")

    def study(self, scenario, cases=None, seed=None, abort_times=None, label=None, wait=True,
              poll_s=0.2, max_wait_s=None):
        """A Monte Carlo study (POST /api/studies) of a scenario with a `dispersions` block;
        `cases` and `seed` replace the block's; `abort_times` = (from_s, to_s[, step_s]) or
        `{"from_s", "to_s", "step_s"}` forks every launch at those times. `wait`: the rows as a
        DataFrame (`study_frame`) once it has ended; otherwise the queued study's summary."""
        body = {"scenario": scenario_value(scenario)}
        if cases is not None:
            body["cases"] = cases
        if seed is not None:
            body["seed"] = seed
        if abort_times is not None:
            if not isinstance(abort_times, dict):
                abort_times = dict(zip(("from_s", "to_s", "step_s"), abort_times))
            body["abort_times"] = abort_times
        if label is not None:
            body["label"] = label
        doc = self._post("/api/studies", body)
        return self.wait_study(doc["id"], poll_s, max_wait_s) if wait else doc

    def get_study(self, study_id):
        return self._get(f"/api/studies/{int(study_id)}")

    def wait_study(self, study_id, poll_s=0.2, max_wait_s=None):
        """The ended study's rows, one per flight (a launch, or one abort of it), each drawn
        input a column named by its pointer; `attrs["summary"]` (`p_success` and its bounds),
        `attrs["by_abort_time"]`, `attrs["study"]`, `attrs["id"]`, `attrs["status"]`. The rows of
        a study imported in parts (its document has none) are read in pages."""
        doc = self._wait(f"/api/studies/{int(study_id)}", poll_s, max_wait_s)
        document = doc.get("document")
        rows = None
        if isinstance(document, dict) and "rows" not in document:
            rows = list(self.study_rows(study_id))
        return tables.study_frame(doc, rows)

    def study_rows(self, study_id, page_size=2000):
        """Every row of a study, in order, read a page at a time (GET /api/studies/{id}/rows;
        any study): an iterator, so that a study of any size is never held whole."""
        params = {"offset": 0, "limit": page_size}
        while True:
            page = self._get(f"/api/studies/{int(study_id)}/rows", dict(params))
            yield from page["rows"]
            if page["next"] is None:
                return
            params["offset"] = page["offset"] + len(page["rows"])

    def import_study(self, doc_or_path, part_bytes=PART_BYTES, study_id=None):
        """Stores a `lass montecarlo` document made elsewhere (a dict, or the path of its JSON
        file) as a completed study of any size: its header (POST /api/studies/imports), its rows
        in parts of at most `part_bytes` of JSON each (a row larger than that goes alone) (POST /api/studies/{id}/rows), then
        POST /api/studies/{id}/complete. `study_id`: resume that import (left `importing`, e.g.
        by a restart of the server) from the rows it has. Returns the completed study's
        summary."""
        doc = doc_or_path
        if not isinstance(doc, dict):
            with open(os.fspath(doc_or_path)) as f:
                doc = json.load(f)
        rows = doc["rows"]
        if study_id is None:
            header = {k: v for k, v in doc.items() if k != "rows"}
            header["rows_total"] = len(rows)
            study_id = self._post("/api/studies/imports", header)["id"]
        first = self.get_study(study_id)["progress"].get("rows_stored", 0)
        while first < len(rows):
            # The part's size as sent: its members, then each row and its separator.
            size, end = len(json.dumps({"first_row": first, "rows": []})), first
            while end < len(rows):
                n = len(json.dumps(rows[end])) + 2
                if end > first and size + n > part_bytes:
                    break
                size += n
                end += 1
            self._post(f"/api/studies/{int(study_id)}/rows",
                       {"first_row": first, "rows": rows[first:end]})
            first = end
        return self._post(f"/api/studies/{int(study_id)}/complete")

    def cancel_study(self, study_id):
        return self._post(f"/api/studies/{int(study_id)}/cancel")
