"""The docs against the data and the binary: what a newcomer reads must be what `lass` does.

Run by ctest (`docs`) with LASS_EXE set; by hand: LASS_EXE=build/lass python3 -m pytest tests/docs.
"""
import glob
import json
import math
import os
import re
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LASS = os.environ.get("LASS_EXE", os.path.join(ROOT, "build", "lass"))
PAGES = [os.path.join(ROOT, "README.md")] + sorted(
    glob.glob(os.path.join(ROOT, "docs", "**", "*.md"), recursive=True))
G0 = 32.174049  # ft/s^2, as scripts/make_vehicle_data.py


def read(path):
    with open(path) as f:
        return f.read()


ALL_DOCS = "\n".join(read(p) for p in PAGES)


def lass(*args, stdin=None):
    return subprocess.run([LASS, *args], input=stdin, capture_output=True, text=True)


def lass_json(*args, stdin=None):
    r = lass(*args, stdin=stdin)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def table_rows(text):
    """First cell -> the row's cells, for every markdown table row of a page."""
    rows = {}
    for line in text.splitlines():
        if line.startswith("|") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows.setdefault(cells[0], cells)
    return rows


def names(cell):
    """The backticked names of a table cell; `a.b`, `c` names a.b and a.c."""
    out, prefix = [], ""
    for n in re.findall(r"`([\w.*\[\]]+)`", cell):
        if "." in n:
            prefix = n.rsplit(".", 1)[0] + "."
            out.append(n)
        else:
            out.append(prefix + n)
    return out


def builtin_scenarios():
    r = lass("scenario", "--list")
    if r.returncode == 0 and r.stdout.strip():
        try:
            names = json.loads(r.stdout)
            return [n if isinstance(n, str) else n["name"] for n in names]
        except json.JSONDecodeError:
            return r.stdout.split()
    r = lass("scenario", "no-such-scenario")
    m = re.search(r"built-in: ([^)]*)\)", r.stderr)
    assert m, r.stderr
    return [n.strip() for n in m.group(1).split(",")]


def test_generated_tables_are_what_the_binary_prints():
    r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_figures"),
                        "--check", "--lass", LASS], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


# ---- docs/vehicle-data.md against data/vehicles/lass-161c.json and `lass vehicle`

@pytest.fixture(scope="module")
def data():
    with open(os.path.join(ROOT, "data", "vehicles", "lass-161c.json")) as f:
        return json.load(f)


@pytest.fixture(scope="module")
def summary():
    return lass_json("vehicle")


def lb(v):
    return f"{v:,.0f}"


def test_vehicle_sizing_table_is_the_data_file(data, summary):
    rows = table_rows(read(os.path.join(ROOT, "docs", "vehicle-data.md")))
    st, cf = data["stages"], data["configurations"]
    be, oe = cf["mated"]["engines"], cf["orbiter"]["engines"]
    mated = summary["mated"]

    def cell(label):
        matches = [r for k, r in rows.items() if k.startswith(label)]
        assert matches, f"docs/vehicle-data.md has no row '{label}'"
        return matches[0][1]

    assert cell("booster dry weight") == f"{lb(st['booster']['dry_weight_lb'])} lb"
    assert cell("booster propellant") == f"{lb(st['booster']['propellant_weight_lb'])} lb"
    assert cell("orbiter dry weight") == f"{lb(st['orbiter']['dry_weight_lb'])} lb"
    assert cell("orbiter ascent propellant") == f"{lb(st['orbiter']['propellant_weight_lb'])} lb"
    assert cell("mated lift-off weight") == f"{lb(mated['liftoff_weight_lb'])} lb"
    assert cell("mated weight at booster burn-out") == \
        f"{lb(mated['booster_burnout_weight_lb'])} lb"
    assert cell("orbiter gross weight") == f"{lb(summary['orbiter']['gross_weight_lb'])} lb"
    assert cell("mated lift-off thrust-to-weight") == f"{mated['liftoff_thrust_to_weight']:.2f}"
    for label, e, n in (("booster engines", be, 12), ("orbiter engines", oe, 2)):
        assert cell(label) == (f"{n} × {lb(e['thrust_vac_lbf'])} lbf vacuum, Isp "
                               f"{e['isp_vac_s']:g} s, A_e {e['exit_area_ft2']:g} ft²")
        assert len(e["positions_ft"]) == n
    assert cell("sea-level thrust").startswith(
        f"{lb(summary['booster']['thrust_sea_level_lbf_per_engine'])} lbf per engine")
    assert cell("acceleration limits") == (f"{cf['mated']['acceleration_limit_g']:g} g mated, "
                                           f"{cf['orbiter']['acceleration_limit_g']:g} g orbiter")
    assert cell("gimbal limit") == f"{be['gimbal_limit_deg']:g}°" == f"{oe['gimbal_limit_deg']:g}°"
    assert cell("minimum throttle") == f"{100 * be['min_throttle']:g} %"
    assert cell("angular acceleration limit") == \
        f"{cf['mated']['max_angular_accel_deg_s2']:g}°/s²"


def interp(xs, ys, x):
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
    raise ValueError(x)


def test_vehicle_mass_table_is_the_data_file(data):
    """The page gives the full and empty states; the file's break points lie beyond both."""
    rows = table_rows(read(os.path.join(ROOT, "docs", "vehicle-data.md")))
    st = data["stages"]
    orbiter_full = st["orbiter"]["dry_weight_lb"] + st["orbiter"]["propellant_weight_lb"]
    mated_full = orbiter_full + st["booster"]["dry_weight_lb"] + st["booster"]["propellant_weight_lb"]
    states = {"mated": (mated_full, mated_full - st["booster"]["propellant_weight_lb"]),
              "orbiter": (orbiter_full, st["orbiter"]["dry_weight_lb"])}
    for name, (full_lb, empty_lb) in states.items():
        mp = data["configurations"][name]["mass_properties"]
        at = lambda key, w: interp(mp["mass_slug"], mp[key], w / G0)  # noqa: E731
        xcg = rows[f"{name} X_CG"]
        assert xcg[1] == f"{at('xcg_ft', full_lb):.0f} ft" and xcg[2] == \
            f"{at('xcg_ft', empty_lb):.0f} ft", xcg
        keys = ["ixx_1e6_slug_ft2", "iyy_1e6_slug_ft2", "izz_1e6_slug_ft2", "ixz_1e6_slug_ft2"]
        inertia = [r for k, r in rows.items() if k.startswith(f"{name} I_XX")][0]
        for col, w in ((1, full_lb), (2, empty_lb)):
            doc = [float(v) for v in inertia[col].split(",")]
            assert doc == pytest.approx([at(k, w) for k in keys], abs=0.06), (name, col)
        assert set(mp["ycg_ft"]) == {0.0} and len(set(mp["zcg_ft"])) == 1
        assert len(mp["mass_slug"]) == 7  # "Seven break points per configuration"


def test_vehicle_aero_prose_is_the_data_file(data):
    text = " ".join(read(os.path.join(ROOT, "docs", "vehicle-data.md")).split())
    for name in ("mated", "orbiter"):
        a = data["configurations"][name]["aero"]
        ref = a["reference"]
        assert f"Reference area {ref['area_ft2']:,.0f} ft²" in text
        assert f"chord {ref['chord_ft']:g} ft" in text and f"span {ref['span_ft']:g} ft" in text
    mated = data["configurations"]["mated"]["aero"]
    assert f"{len(mated['mach'])} Mach points" in text
    assert f"moment reference at X = {mated['reference']['moment_ref_ft'][0]:g} ft" in text
    orb = data["configurations"]["orbiter"]["aero"]
    assert f"Mach {orb['mach'][0]:g}–{orb['mach'][-1]:g} ({len(orb['mach'])} points)" in text
    assert f"α {orb['alpha_deg'][0]:g}–{orb['alpha_deg'][-1]:g}°" in text
    assert f"C_mq = {orb['cmq_per_rad']:g}/rad".replace("-", "−") in text


def test_every_lass_vehicle_key_is_documented(summary):
    text = read(os.path.join(ROOT, "docs", "vehicle-data.md"))
    documented = set()
    for cells in table_rows(text).values():
        documented |= set(names(cells[0]))

    def covered(path):
        leaf = path.split(".")[-1]
        return path in documented or f"*.{leaf}" in documented
    leaves = [f"{k}.{kk}" if isinstance(v, dict) else k
              for k, v in summary.items() for kk in (v if isinstance(v, dict) else [None])]
    missing = [p for p in leaves if not covered(p)]
    assert not missing, f"`lass vehicle` keys not in docs/vehicle-data.md: {missing}"
    assert "gross_weight_lb" not in summary["booster"]  # the stack's weight is mated.*


# ---- names the binary knows, and names the docs promise

def test_every_termination_reason_is_documented():
    reasons = set()
    for path in glob.glob(os.path.join(ROOT, "core", "*.cpp")):
        src = read(path)
        reasons |= set(re.findall(r'finish\("(\w+)"\)', src))
        reasons |= set(re.findall(r'termination_reason = "(\w+)"', src))
        # core/simulation_result's name table of the TerminationReason enum
        reasons |= set(re.findall(
            r'case TerminationReason::k(?!InitiaFailed)\w+:\s*return "(\w+)";', src))
    assert "terminal_energy_state" in reasons and "coast_complete" in reasons
    missing = sorted(r for r in reasons if f"`{r}`" not in ALL_DOCS)
    assert not missing, f"termination reasons the docs do not name: {missing}"


def test_every_builtin_scenario_is_documented_and_every_promised_one_exists():
    names = builtin_scenarios()
    assert "nominal" in names
    missing = [n for n in names if n not in ALL_DOCS]
    assert not missing, f"built-in scenarios the docs do not name: {missing}"
    promised = set(re.findall(r"\bnesc-\d\d\b", ALL_DOCS))
    promised |= set(re.findall(r"lass scenario ([a-z][a-z0-9-]*)(?![\w-])", ALL_DOCS))
    absent = sorted(p for p in promised if p not in names)
    assert not absent, f"the docs promise scenarios `lass scenario` does not know: {absent}"


def test_every_sweep_field_is_documented_with_its_unit():
    scenario = lass("scenario", "abort-launch-site").stdout
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"docs-test-{os.getpid()}.json")
    with open(path, "w") as f:
        f.write(scenario)
    try:
        sweep = lass_json("sweep", path, "--from", "100", "--to", "110", "--step", "10")
    finally:
        os.remove(path)
    rows = table_rows(read(os.path.join(ROOT, "docs", "aborts.md")))
    fields = {}
    for cells in rows.values():
        for name in names(cells[0]):
            fields[name] = cells
    for key in sweep["rows"][0]:
        assert f"rows[].{key}" in fields, key
        unit = re.search(r"_(s|nmi|ft|g|psf|deg)$", key)
        if unit:
            assert fields[f"rows[].{key}"][1], f"rows[].{key}: no unit"
    for key in sweep["summary"]:
        assert f"summary.{key}" in fields, key
    assert fields["summary.success_intervals"][1] == "s"


def test_docs_speak_of_the_project_not_of_its_work_items():
    bad = [(os.path.relpath(p, ROOT), m.group(0)) for p in PAGES
           for m in re.finditer(r"\b[Ii]ssues?[ -]\d+|nominal-launch issue|\.\./shared", read(p))]
    assert not bad, bad


def test_every_image_the_docs_show_exists():
    missing = []
    for p in PAGES:
        for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", read(p)):
            if not os.path.exists(os.path.join(os.path.dirname(p), target)):
                missing.append((os.path.relpath(p, ROOT), target))
    assert not missing, missing


def test_every_command_and_option_of_lass_is_in_the_readme():
    readme = read(os.path.join(ROOT, "README.md"))
    top = lass("--help").stdout
    subcommands = re.findall(r"^  ([a-z][\w-]+)\s{2,}", top.split("Subcommands:")[1], re.M)
    assert "serve" in subcommands and "sweep" in subcommands
    missing = []
    for sub in subcommands:
        if f"lass {sub}" not in readme:
            missing.append(f"lass {sub}")
        for opt in re.findall(r"^\s+(?:-\w,)?(--[\w-]+)", lass(sub, "--help").stdout, re.M):
            if opt != "--help" and opt not in readme:
                missing.append(f"lass {sub} {opt}")
    assert not missing, f"README.md's command table lacks: {missing}"


def lift_to_drag(aero, alpha_deg, mach):
    """L/D of a seed_spacecraft table at a tabulated alpha, interpolated in Mach."""
    i = aero["alpha_deg"].index(alpha_deg)
    cx = interp(aero["mach"], aero["cx"][i], mach)
    cz = interp(aero["mach"], aero["cz"][i], mach)
    a = math.radians(alpha_deg)
    cl = -cz * math.cos(a) + cx * math.sin(a)
    cd = -cx * math.cos(a) - cz * math.sin(a)
    return cl / cd


def test_orbiter_lift_to_drag_figures_are_the_data_file(data):
    """docs/vehicle-data.md: subsonic max L/D ≈ 4.7 near 10 deg, hypersonic 2.1 at 25, 0.97 at 50."""
    text = " ".join(read(os.path.join(ROOT, "docs", "vehicle-data.md")).split())
    orb = data["configurations"]["orbiter"]["aero"]
    sub = {a: lift_to_drag(orb, a, 0.3) for a in orb["alpha_deg"] if a > 0}
    best = max(sub, key=sub.get)
    assert f"subsonic maximum L/D ≈ {sub[best]:.1f} near α = {best:g}°" in text, sub
    assert f"hypersonic L/D {lift_to_drag(orb, 25.0, 20.0):.1f} at α = 25°" in text
    assert f"**{lift_to_drag(orb, 50.0, 20.0):.2f} at α = 50°**" in text


def test_every_figure_is_made_by_make_figures():
    """Each image under docs/img is a plot or a screenshot scripts/make_figures regenerates."""
    import importlib.util
    from importlib.machinery import SourceFileLoader
    loader = SourceFileLoader("make_figures", os.path.join(ROOT, "scripts", "make_figures"))
    mf = importlib.util.module_from_spec(importlib.util.spec_from_loader("make_figures", loader))
    loader.exec_module(mf)
    made = {"abort-coverage.png", "abort-modes.png", "nominal-launch.png"} | {
        f"dashboard-{n}.png" for n in mf.SCREENSHOTS}
    src = read(os.path.join(ROOT, "scripts", "make_figures"))
    assert all(n.split(".")[0] in src
               for n in ("abort-coverage.png", "abort-modes.png", "nominal-launch.png"))
    present = {os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "docs", "img", "*"))}
    assert present <= made, f"figures no script makes: {sorted(present - made)}"


def test_every_test_the_docs_cite_exists():
    sources = "\n".join(read(p) for p in glob.glob(os.path.join(ROOT, "tests", "*", "*.cpp")))
    cited = set(re.findall(r"`([A-Z]\w*)\.([A-Z]\w*)`", ALL_DOCS))
    assert cited
    missing = [f"{s}.{n}" for s, n in sorted(cited)
               if not re.search(rf"TEST(_F|_P)?\({s},\s*{n}\)", sources)]
    assert not missing, f"the docs cite tests that do not exist: {missing}"
    files = set(re.findall(r"\b(test_\w+\.py|\w+_test\.cpp)\b", ALL_DOCS))
    tree = {os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "tests", "**", "*"),
                                                   recursive=True)}
    assert not sorted(files - tree), sorted(files - tree)


def test_the_data_file_is_what_its_generator_writes():
    """docs/vehicle-data.md: every number comes from scripts/make_vehicle_data.py."""
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_vehicle_data.py")],
                         capture_output=True, text=True, check=True).stdout
    assert out == read(os.path.join(ROOT, "data", "vehicles", "lass-161c.json"))
