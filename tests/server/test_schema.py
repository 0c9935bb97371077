"""The JSON Schemas the real server serves (GET /api/openapi.json, generated from the field tables
of api/document_fields.h) against the documents it serves and accepts, with an independent
validator (python3-jsonschema, Draft 2020-12): every built-in scenario and real results validate,
and invalid scenarios fail the schema and get 422 from the server alike."""
import json
import os
import subprocess
import time

import jsonschema
import pytest

LASS = os.environ.get("LASS_EXE")


@pytest.fixture
def served(server):
    return server.get("/api/openapi.json").json()


def validator(served, name):
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema",
              "components": served["components"], "$ref": f"#/components/schemas/{name}"}
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def wait(server, path, timeout=180):
    deadline = time.time() + timeout
    while True:
        doc = server.get(path).json()
        if doc["status"] not in ("queued", "running") or time.time() > deadline:
            return doc
        time.sleep(0.1)


def lass(*args, stdin=None):
    return json.loads(subprocess.run([LASS, *args], input=stdin, capture_output=True, text=True,
                                     check=True, timeout=300).stdout)


def test_the_served_schemas_describe_every_field(served):
    schemas = served["components"]["schemas"]
    launch = schemas["LaunchScenario"]["properties"]
    pad = launch["launch"]["properties"]["pad_lat_deg"]
    assert pad["type"] == "number" and pad["minimum"] == -90 and pad["maximum"] == 90
    assert pad["default"] == 28.5
    assert launch["autopilot"]["enum"] == ["ideal", "conventional"]
    assert schemas["LaunchScenario"]["additionalProperties"] is False
    assert "pitch_deg" in launch["guidance"]["properties"]["pitch_profile"]["properties"]
    peaks = schemas["LaunchResult"]["properties"]["peaks"]["properties"]
    assert "max_heating_rate_btu_ft2_s" in peaks
    assert "heating_rate_btu_ft2_s" in schemas["LaunchSample"]["properties"]


def test_every_builtin_scenario_validates(server, served):
    scenario = validator(served, "Scenario")
    by_kind = {"launch": validator(served, "LaunchScenario"),
               "free_flight": validator(served, "FreeFlightScenario")}
    names = [s["name"] for s in server.get("/api/scenarios").json()["scenarios"]]
    assert {"nominal", "abort-launch-site", "abort-downrange", "nesc-03"} <= set(names)
    for name in names:
        doc = server.get(f"/api/scenarios/{name}").json()
        scenario.validate(doc)
        by_kind[doc["kind"]].validate(doc)


def test_real_runs_validate_against_run_and_their_results(server, served):
    run, result = validator(served, "Run"), validator(served, "LaunchResult")
    ids = {}
    for name in ("nominal", "abort-launch-site", "abort-downrange"):
        scenario = server.get(f"/api/scenarios/{name}").json()
        r = server.post("/api/runs", {"scenario": scenario, "label": name})
        assert r.status_code == 201, r.text
        ids[name] = r.json()["id"]
    for name, run_id in ids.items():
        doc = wait(server, f"/api/runs/{run_id}")
        assert doc["status"] == "completed", doc
        run.validate(doc)
        result.validate(doc["result"])
        assert "samples" not in doc["result"]
    assert server.get(f"/api/runs/{ids['nominal']}").json()["result"]["insertion"] is not None
    assert server.get(f"/api/runs/{ids['abort-downrange']}").json()["result"]["abort"] is not None


def test_cli_results_with_samples_validate(served):
    launch = validator(served, "LaunchResult")
    doc = lass("run", "-", stdin=json.dumps({"sequence": {"post_insertion_coast_s": 0}}))
    launch.validate(doc)
    assert doc["samples"] and "heating_rate_btu_ft2_s" in doc["samples"][0]
    free = validator(served, "FreeFlightResult")
    for name in ("nesc-01", "nesc-03"):
        scenario = subprocess.run([LASS, "scenario", name], capture_output=True, text=True,
                                  check=True).stdout
        doc = lass("run", "-", stdin=scenario)
        free.validate(doc)
        assert doc["samples"]


def test_a_real_sweep_validates(server, served, tmp_path):
    scenario = server.get("/api/scenarios/abort-launch-site").json()
    r = server.post("/api/sweeps", {"scenario": scenario, "from_s": 100, "to_s": 110,
                                    "step_s": 10})
    assert r.status_code == 201, r.text
    doc = wait(server, f"/api/sweeps/{r.json()['id']}")
    assert doc["status"] == "completed", doc
    validator(served, "Sweep").validate(doc)
    assert len(doc["rows"]) == 2
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario))
    cli = lass("sweep", str(path), "--from", "100", "--to", "110", "--step", "10", "--jobs", "1")
    validator(served, "SweepResult").validate(cli)


# Invalid scenarios, each with the path of the field at fault: wrong types, values out of range,
# unknown keys, bad enums. The schema of the request and the server must agree on each.
INVALID = [
    ({"launch": {"pad_lat_deg": "28.5"}}, "/launch/pad_lat_deg"),
    ({"launch": {"pad_lat_deg": 95}}, "/launch/pad_lat_deg"),
    ({"launch": {"azimuth_deg": 360}}, "/launch/azimuth_deg"),
    ({"launch": {"beta_deg": -90}}, "/launch/beta_deg"),
    ({"launch": 5}, "/launch"),
    ({"minor_step_s": 0}, "/minor_step_s"),
    ({"sample_interval_s": None}, "/sample_interval_s"),
    ({"orbit": {"perigee": 50}}, "/orbit/perigee"),
    ({"bogus": 1}, "/bogus"),
    ({"autopilot": "magic"}, "/autopilot"),
    ({"integrator": "euler"}, "/integrator"),
    ({"kind": "rocket"}, "/kind"),
    ({"kind": "free_flight"}, "/kind"),
    ({"earth": {"j2": 1}}, "/earth/j2"),
    ({"abort": {"roll_deg": 90}}, "/abort/roll_deg"),
    ({"abort": {"time_s": 0}}, "/abort/time_s"),
    ({"abort": {"intermediate_altitude_ft": 50000}}, "/abort/intermediate_altitude_ft"),
    ({"abort": {"landing_site": {"lat_deg": -91}}}, "/abort/landing_site/lat_deg"),
    ({"abort": {"mode": "sideways"}}, "/abort/mode"),
    ({"sequence": {"max_time_s": 86401}}, "/sequence/max_time_s"),
    ({"guidance": {"pitch_profile": {"time_s": [0], "pitch_deg": [0]}}},
     "/guidance/pitch_profile/time_s"),
    ({"guidance": {"pitch_profile": {"time_s": [0, 10]}}}, "/guidance/pitch_profile/pitch_deg"),
    ({"guidance": {"pitch_profile": {"time_s": [0, 10], "pitch_rad": [0, -0.1]}}},
     "/guidance/pitch_profile/pitch_rad"),
    ({"guidance": {"pitch_profile": {"time_s": [-1, 10], "pitch_deg": [0, -5]}}},
     "/guidance/pitch_profile/time_s/0"),
    ({"vehicle_file": "other.json"}, "/vehicle_file"),
]

VALID = [
    {},
    {"launch": {"azimuth_deg": None}},
    {"launch": {"pad_lat_deg": 28, "pad_height_ft": 30000}},
    {"guidance": {"pitch_profile": {"time_s": [0, 100], "pitch_deg": [0, -45]}}},
    {"abort": {"roll_deg": 180, "mode": "downrange"}},
]


@pytest.mark.parametrize("doc,path", INVALID, ids=[p for _, p in INVALID])
def test_invalid_scenarios_fail_the_schema_and_get_422(server, served, doc, path):
    request = validator(served, "RunRequest")
    assert not request.is_valid({"scenario": doc}), doc
    r = server.post("/api/runs", {"scenario": doc})
    assert r.status_code == 422, r.text
    paths = [e["path"] for e in r.json()["errors"]]
    assert any(p.startswith("/scenario" + path) for p in paths), paths


@pytest.mark.parametrize("doc", VALID, ids=[json.dumps(d) for d in VALID])
def test_valid_scenarios_pass_the_schema_and_are_accepted(server, served, doc):
    validator(served, "RunRequest").validate({"scenario": doc})
    r = server.post("/api/runs", {"scenario": doc})
    assert r.status_code == 201, r.text
    server.post(f"/api/runs/{r.json()['id']}/cancel")
