"""The docs' generated tables: each is computed from what `lass` prints now, and written between
the markers

    <!-- make_figures NAME -->
    ...
    <!-- /make_figures NAME -->

of its page, so a page cannot drift from the binary: scripts/make_figures rewrites the blocks
(and the figures), and tests/docs checks them (scripts/make_figures --check). Standard library
only; each table says in its page which command reproduces it.
"""
import json
import math
import os
import re
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FT_PER_NMI = 6076.115486
MINUS = "\u2212"

# The abort sweeps of docs/aborts.md: every 5 s of the powered flight.
SWEEP_FROM_S, SWEEP_TO_S, SWEEP_STEP_S = 5, 420, 5
ABORTS = [("abort-launch-site", "return to launch site (KSC SLF)"),
          ("abort-downrange", "downrange (Argentia)")]
# The azimuth scan of docs/nominal-launch.md; 40.7 deg is the due azimuth (delta-i = 0).
AZIMUTHS_DEG = [36.5, 37.0, 37.5, 37.75, 37.8, 38.0, 38.5, 40.7]
DUE_AZIMUTH_DEG = 40.7


# The determinator's coverage studies of docs/aborts.md: (key, label, scenario changes, failure,
# from, to). Booster shutdown over the booster phase (10 s to the booster's cut-off), an orbiter
# engine out from ignition + 5 s to the insertion; the same sites and rules on two other launches.
COVERAGE_STEP_S = 5
COVERAGE = [
    ("booster", "booster shutdown, nominal launch (55\u00b0)", {}, "booster_shutdown", 10, 210),
    ("engine-out", "orbiter engine out, nominal launch (55\u00b0)", {}, "orbiter_engine_out",
     225, 420),
    ("i40", "booster shutdown, 40\u00b0 (due azimuth)",
     {"orbit": {"inclination_deg": 40.0}, "launch": {"azimuth_deg": None}}, "booster_shutdown",
     10, 210),
    ("east", "booster shutdown, due east (28.5\u00b0)",
     {"orbit": {"inclination_deg": 28.5}, "launch": {"azimuth_deg": 90.0, "beta_deg": 0.0}},
     "booster_shutdown", 10, 210),
]


class Lass:
    """Runs the lass executable, caching each distinct command's output for one invocation."""

    def __init__(self, exe):
        self.exe = exe
        self.cache = {}
        self.tmp = tempfile.mkdtemp(prefix="lass-docs-")

    def _json(self, args, stdin=None):
        key = (tuple(args), stdin)
        if key not in self.cache:
            out = subprocess.run([self.exe] + args, input=stdin, capture_output=True, text=True,
                                 check=True).stdout
            self.cache[key] = json.loads(out)
        return self.cache[key]

    def scenario(self, name):
        return self._json(["scenario", name])

    def run(self, scenario):
        """A scenario: a built-in name or a (partial) scenario document."""
        doc = self.scenario(scenario) if isinstance(scenario, str) else scenario
        return self._json(["run", "-"], json.dumps(doc))

    def scenario_file(self, name):
        path = os.path.join(self.tmp, name + ".json")
        with open(path, "w") as f:
            json.dump(self.scenario(name), f)
        return path

    def sweep(self, name):
        return self._json(["sweep", self.scenario_file(name), "--from", str(SWEEP_FROM_S), "--to",
                           str(SWEEP_TO_S), "--step", str(SWEEP_STEP_S)])

    def sweep_path(self, name):
        """The sweep written to a file (for scripts/plot_sweep.py)."""
        path = os.path.join(self.tmp, "sweep-" + name + ".json")
        with open(path, "w") as f:
            json.dump(self.sweep(name), f)
        return path

    def vehicle(self):
        return self._json(["vehicle"])

    def coverage(self, key):
        """The mode-auto sweep of one COVERAGE study."""
        _, _, changes, failure, t0, t1 = next(c for c in COVERAGE if c[0] == key)
        doc = json.loads(json.dumps(self.scenario("abort-auto")))
        for section, fields in changes.items():
            doc[section].update(fields)
        doc["abort"]["failure"] = failure
        doc["abort"]["time_s"] = float(t0)  # valid for the failure (engine out: after ignition)
        path = os.path.join(self.tmp, "coverage-" + key + ".json")
        with open(path, "w") as f:
            json.dump(doc, f)
        return self._json(["sweep", path, "--from", str(t0), "--to", str(t1), "--step",
                           str(COVERAGE_STEP_S)])

    def coverage_path(self, key):
        path = os.path.join(self.tmp, "coverage-sweep-" + key + ".json")
        with open(path, "w") as f:
            json.dump(self.coverage(key), f)
        return path


# ---- number formats (the docs' own: thousands separators, a true minus sign)

def num(v, digits=0):
    s = f"{v:,.{digits}f}"
    return s.replace("-", MINUS)


def signed(v, digits=0):
    r = round(v, digits)
    if r == 0:
        return f"{0:.{digits}f}"
    return (f"{r:+,.{digits}f}").replace("-", MINUS)


def times(ts, step=SWEEP_STEP_S):
    """Abort times as runs of consecutive cases: '90–125, 145, 155 s'."""
    parts, start, prev = [], None, None
    for t in ts:
        if start is None:
            start = prev = t
        elif abs(t - prev - step) < 1e-9:
            prev = t
        else:
            parts.append((start, prev))
            start = prev = t
    if start is not None:
        parts.append((start, prev))
    text = ", ".join(f"{a:g}" if a == b else f"{a:g}\u2013{b:g}" for a, b in parts)
    return text + " s" if text else "none"


def span(values, digits=0, unit=""):
    lo, hi = min(values), max(values)
    body = num(lo, digits) if round(lo, digits) == round(hi, digits) else \
        f"{num(lo, digits)}\u2013{num(hi, digits)}"
    return body + (" " + unit if unit else "")


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


# ---- docs/aborts.md

# outcome_reason (core/abort_outcome.cpp judge_abort, api/sweep.cpp) -> the docs' short name
REASONS = [("dynamic pressure", "q limit"), ("heating rate", "heating limit"),
           ("normal load ", "normal-load limit"), ("q-alpha", "q-α limit"),
           ("maximum landing weight", "over the landing weight"),
           ("ground impact", "ground impact"), ("loss of control", "loss of control"),
           ("time limit", "time limit"), ("diverged", "diverged state"),
           ("normal load factor", "over-load"), ("no abort", "no abort (run ended first)"),
           ("terminal altitude", "altitude outside the window"),
           ("nmi from the site", "beyond max_range_nmi"), ("within the window", "\u2014")]


def reason_of(row):
    for pattern, name in REASONS:
        if pattern in row["outcome_reason"]:
            return name
    return row["outcome_reason"]


def tally(rows):
    counts = {}
    for r in rows:
        counts[reason_of(r)] = counts.get(reason_of(r), 0) + 1
    return ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))


def stretches(rows):
    """Maximal runs of consecutive abort times with one outcome."""
    out = []
    for r in rows:
        if out and out[-1][0] == r["outcome"]:
            out[-1][1].append(r)
        else:
            out.append((r["outcome"], [r]))
    return out


def terminal(rows):
    reached = [r for r in rows if r["range_to_site_nmi"] is not None]
    if not reached:
        return "\u2014", "\u2014"
    return (span([r["range_to_site_nmi"] for r in reached], 1),
            span([r["terminal_altitude_ft"] for r in reached]))


def abort_coverage(lass):
    rows = []
    for name, label in ABORTS:
        s = lass.sweep(name)
        by = {k: [r for r in s["rows"] if r["outcome"] == k] for k in ("success", "miss", "loss")}
        cell = {}
        for k, rs in by.items():
            if not rs:
                cell[k] = "0"
                continue
            rng, alt = terminal(rs)
            detail = times([r["abort_time_s"] for r in rs]) if k != "loss" else tally(rs)
            if k != "loss":
                detail += f"; {rng} nmi, {alt} ft"
            cell[k] = f"{len(rs)} ({detail})"
        intervals = ", ".join(f"[{a:g}, {b:g}]" for a, b in s["summary"]["success_intervals"])
        rows.append([label, str(s["summary"]["cases"]), cell["success"], cell["miss"],
                     cell["loss"], intervals or "none"])
    return table(["scenario", "cases", "success", "miss", "loss", "`success_intervals` (s)"], rows)


MODE_NAMES = {"launch_site": "return", "downrange": "downrange", "orbit": "abort to orbit"}


def abort_mode_coverage(lass):
    """Per study: intact fraction, what covers which abort times, the boundaries and the gaps."""
    rows = []
    for key, label, _, _, t0, t1 in COVERAGE:
        s = lass.coverage(key)
        m = s["summary"]
        by_mode = {}
        for r in s["rows"]:
            if r["outcome"] == "success":
                by_mode.setdefault(MODE_NAMES[r["mode_flown"]], []).append(r["abort_time_s"])
        covered = "; ".join(f"{k} {times(v, COVERAGE_STEP_S)}" for k, v in by_mode.items())
        bounds = ", ".join(f"{b['name']} {b['t_s']:g} s" for b in m["boundaries"]) or "\u2014"
        def when(g):
            a, b = g["from_s"], g["to_s"]
            return f"{a:g} s" if a == b else f"{a:g}\u2013{b:g} s"
        gaps = "; ".join(f"{when(g)} `{g['reason']}` (margin {signed(g['margin'], 3)})"
                         for g in m["gaps"]) or "none"
        rows.append([label, f"{t0:g}\u2013{t1:g} s", f"{m['success']} of {m['cases']} "
                     f"({100 * m['intact_fraction']:.0f} %)", covered or "\u2014", bounds, gaps])
    return table(["study", "abort times", "intact", "flown and succeeding", "boundaries",
                  "gaps (reason, best margin)"], rows)


def abort_stretches(lass, name):
    rows = []
    for outcome, rs in stretches(lass.sweep(name)["rows"]):
        rng, alt = terminal(rs)
        rows.append([times([r["abort_time_s"] for r in rs]), outcome, str(len(rs)),
                     "\u2014" if outcome == "success" else tally(rs),
                     rng, alt, span([r["max_accel_g"] for r in rs], 1)])
    return table(["abort times", "outcome", "cases", "reasons", "`range_to_site_nmi`",
                  "`terminal_altitude_ft`", "`max_accel_g`"], rows)


def fuel_at(result, t_s):
    """Propellant aboard at the cut-off t: the dump's start event says it (the samples after the
    cut-off are already dumping); without a dump the first sample at or after t."""
    for e in result["events"]:
        if e["kind"] == "propellant_dump_start":
            return float(e["detail"].split(" lb")[0])
    after = [s for s in result["samples"] if s["t_s"] >= t_s - 1e-9]
    return after[0]["fuel_remaining_lb"] if after else float("nan")


def terminal_cell(r):
    t = r["abort"]["terminal"]
    if t is None:
        return "not reached (`" + r["termination_reason"] + f"` at {r['end_t_s']:.1f} s)"
    return (f"{t['t_s']:.1f} s: {num(t['altitude_ft'])} ft, {t['range_to_site_nmi']:.1f} nmi from "
            f"the site, {num(t['relative_velocity_fps'])} ft/s, α {t['alpha_deg']:.1f}°, "
            f"γ_R {t['relative_flight_path_deg']:.1f}°, {num(t['weight_lb'])} lb")


def limit_cell(r):
    b = r["abort"]["limit_broken"]
    if b is None:
        return "none"
    return f"`{b['limit']}`: {b['value']:,.1f} against {b['limit_value']:,.1f} at {b['t_s']:.1f} s"


def abort_defaults(lass):
    res = [lass.run(name) for name, _ in ABORTS]
    cut_reason = {"fuel": "propellant depleted", "tgo": "T_GO below 1 s"}

    def row(label, f):
        return [label] + [f(r) for r in res]

    rows = [
        row("abort commanded", lambda r: f"{r['abort']['commanded_t_s']:g} s"),
        row("orbiter cut-off", lambda r: "none (the run ended under thrust)"
            if r["abort"]["cutoff_t_s"] is None else f"{r['abort']['cutoff_t_s']:.1f} s, "
            f"{cut_reason.get(r['abort']['cutoff_reason'], r['abort']['cutoff_reason'])}"),
        row("orbiter propellant at the cut-off", lambda r: "\u2014"
            if r["abort"]["cutoff_t_s"] is None
            else f"{num(fuel_at(r, r['abort']['cutoff_t_s']))} lb"),
        row("terminal state (energy test in a glide)", terminal_cell),
        row("first limit broken (`limit_broken`)", limit_cell),
        row("peaks after the abort: q, heating, normal load, q-α (powered)",
            lambda r: f"{num(r['abort']['max_q_psf'])} psf, "
            f"{r['abort']['max_heating_rate_btu_ft2_s']:.1f} BTU/ft²/s, "
            f"{r['abort']['max_normal_load_g']:.2f} g, "
            f"{num(r['abort']['max_q_alpha_psf_deg'])} psf·deg"),
        row("outcome, `termination_reason`",
            lambda r: f"`{r['abort']['outcome']}`, `{r['termination_reason']}`"),
    ]
    return table([""] + [label.split(" (")[0] for _, label in ABORTS], rows)


# ---- docs/nominal-launch.md

NOMINAL_RUNS = [("ideal, lass", {}), ("conventional, lass", {"autopilot": "conventional"}),
                ("ideal, rk4", {"integrator": "rk4"})]


def event_t(result, kind):
    return next(e["t_s"] for e in result["events"] if e["kind"] == kind)


def nominal_timeline(lass):
    propellant_lb = lass.vehicle()["orbiter"]["propellant_weight_lb"]
    res = [lass.run(doc) for _, doc in NOMINAL_RUNS]
    spec = [
        ("thrust limit (2.5 g)", lambda r: f"{event_t(r, 'thrust_limit_start'):.1f} s",
         "before 212 s"),
        ("booster cut-off / separation", lambda r: f"{event_t(r, 'booster_cutoff'):.1f} / "
         f"{event_t(r, 'separation'):.1f} s", "separation 205\u2013225 s"),
        ("orbiter ignition", lambda r: f"{event_t(r, 'orbiter_ignition'):.1f} s", ""),
        ("insertion", lambda r: f"{r['insertion']['t_s']:.1f} s", "400\u2013560 s"),
        ("radius \u2212 R_D", lambda r: signed(r["insertion"]["radius_ft"] - r["target"]["r_d_ft"])
         + " ft", "\u00b11,000 ft"),
        ("flight-path angle", lambda r: signed(r["insertion"]["flight_path_deg"], 4) + "\u00b0",
         "\u00b10.05\u00b0"),
        ("inclination", lambda r: f"{r['insertion']['inclination_deg']:.4f}\u00b0",
         "55 \u00b1 0.05\u00b0"),
        ("perigee \u2212 target", lambda r: signed(r["insertion"]["perigee_alt_ft"]
                                                  - r["target"]["perigee_alt_ft"]) + " ft",
         "\u00b11,000 ft"),
        ("apogee \u2212 target", lambda r: signed((r["insertion"]["apogee_alt_ft"]
                                                  - r["target"]["apogee_alt_ft"]) / FT_PER_NMI, 1)
         + " nmi", "\u00b12 nmi"),
        ("orbiter propellant left", lambda r: f"{num(r['insertion']['propellant_remaining_lb'])} lb "
         f"({100 * r['insertion']['propellant_remaining_lb'] / propellant_lb:.1f} %)",
         "\u2265 1 %"),
        ("max q", lambda r: f"{r['peaks']['max_q_psf']:.0f} psf at {r['peaks']['max_q_t_s']:g} s",
         "450\u2013850 psf"),
        ("peak acceleration mated / orbiter", lambda r: f"{r['peaks']['max_accel_mated_g']:.3f} / "
         f"{r['peaks']['max_accel_orbiter_g']:.3f} g", "\u2264 2.55 / 3.05 g"),
        ("attitude error under E-guidance, settled",
         lambda r: f"{r['peaks']['max_attitude_error_after_eguidance_deg']:.2f}\u00b0", "< 5\u00b0"),
        ("attitude error, transients",
         lambda r: f"{r['peaks']['max_attitude_error_transient_deg']:.1f}\u00b0", ""),
    ]
    rows = [[label] + [f(r) for r in res] + [req] for label, f, req in spec]
    return table([""] + [n for n, _ in NOMINAL_RUNS] + ["required"], rows)


def nominal_azimuth(lass):
    cols, yaw, prop = [], [], []
    for az in AZIMUTHS_DEG:
        r = lass.run({"launch": {"azimuth_deg": az}})
        cutoff = event_t(r, "pitch_profile_cutoff")
        yaw.append(num(max(abs(s["yaw_cmd_deg"]) for s in r["samples"] if s["t_s"] > cutoff), 1)
                   + "\u00b0")
        prop.append(num(r["insertion"]["propellant_remaining_lb"]) + " lb"
                    if r["insertion"] else "no insertion")
        cols.append(f"{az:g}\u00b0" + (" (due)" if az == DUE_AZIMUTH_DEG else "")
                    + (" (nominal)" if az == lass.scenario("nominal")["launch"]["azimuth_deg"]
                       else ""))
    return table(["azimuth"] + cols, [["largest \\|`yaw_cmd_deg`\\| after GTPPCO"] + yaw,
                                      ["orbiter propellant left"] + prop])


STEP_STUDY = [("lass", [0.2, 0.1, 0.05, 0.025]), ("rk4", [0.2, 0.1, 0.05, 0.025])]


def nominal_steps(lass):
    rows = []
    for integrator, steps in STEP_STUDY:
        runs = [lass.run({"integrator": integrator, "minor_step_s": h}) for h in steps]
        ref = runs[-1]["insertion"]
        for h, r in zip(steps, runs):
            ins = r["insertion"]
            last = r is runs[-1]
            dr = math.dist(ins["r_eci_ft"], ref["r_eci_ft"])
            dv = math.dist(ins["v_eci_fps"], ref["v_eci_fps"])
            rows.append([f"{integrator} {h:g} s", f"{ins['t_s']:.3f} s",
                         "\u2014" if last else f"{num(dr)} ft",
                         "\u2014" if last else f"{dv:.2f} ft/s",
                         f"{num(ins['perigee_alt_ft'], 1)} ft", f"{num(ins['apogee_alt_ft'], 1)} ft",
                         f"{num(ins['propellant_remaining_lb'])} lb"])
    return table(["integrator, step", "insertion t", "\\|\u0394r\\|", "\\|\u0394v\\|", "perigee",
                  "apogee", "propellant left"], rows)


# ---- docs/verification.md: the check cases without reference data (the others need the NESC
# data folder: scripts/plot_verification.py)

NESC_UNREFERENCED = [("nesc-03", "roll_deg"), ("nesc-04", "roll_deg"), ("nesc-05", "roll_deg"),
                     ("nesc-10", "pitch_deg")]


def nesc_unreferenced(lass):
    rows = []
    for name, angle in NESC_UNREFERENCED:
        ends = []
        for integrator, step in (("rk4", 0.01), ("lass", 0.2)):
            doc = dict(lass.scenario(name), integrator=integrator, step_s=step,
                       sample_interval_s=max(step, 0.1))
            ends.append(lass.run(doc)["samples"][-1])
        fine, seed = ends
        rows.append([name, f"{fine['t_s']:.1f} s", f"{fine['altitude_msl_ft']:.3f} ft",
                     f"`{angle}` {fine[angle]:.4f}".replace("-", MINUS),
                     " ".join(f"{fine[k]:.4f}" for k in ("p_deg_s", "q_deg_s", "r_deg_s"))
                     .replace("-", MINUS),
                     f"{seed['altitude_msl_ft']:.3f} ft",
                     f"{seed[angle]:.4f}".replace("-", MINUS)])
    return table(["case", "end", "rk4 0.01 s: altitude", "angle (deg)", "p q r (deg/s)",
                  "seed 0.2 s: altitude", "angle (deg)"], rows)


# ---- the blocks and the pages that hold them

BLOCKS = {
    "README.md": {"abort-coverage": abort_coverage},
    "docs/aborts.md": {
        "abort-defaults": abort_defaults,
        "abort-coverage": abort_coverage,
        "abort-stretches-launch-site": lambda l: abort_stretches(l, "abort-launch-site"),
        "abort-stretches-downrange": lambda l: abort_stretches(l, "abort-downrange"),
        "abort-mode-coverage": abort_mode_coverage,
    },
    "docs/verification.md": {"nesc-unreferenced": nesc_unreferenced},
    "docs/nominal-launch.md": {
        "nominal-timeline": nominal_timeline,
        "nominal-azimuth": nominal_azimuth,
        "nominal-steps": nominal_steps,
    },
}

MARK = re.compile(r"(<!-- make_figures (?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /make_figures "
                  r"(?P=name) -->)", re.S)


def render(page_text, blocks, lass):
    """The page with every block re-generated; also the names of blocks the page lacks."""
    seen = set()

    def sub(m):
        name = m.group("name")
        if name not in blocks:
            return m.group(0)
        seen.add(name)
        return m.group(1) + blocks[name](lass) + "\n" + m.group(4)

    return MARK.sub(sub, page_text), sorted(set(blocks) - seen)


def update(lass, check):
    """Rewrites (or, with check, compares) every page's blocks; returns the problems found."""
    problems = []
    for page, blocks in BLOCKS.items():
        path = os.path.join(ROOT, page)
        with open(path) as f:
            old = f.read()
        new, missing = render(old, blocks, lass)
        problems += [f"{page}: no block '{n}'" for n in missing]
        if new != old:
            if check:
                for m_old, m_new in zip(MARK.finditer(old), MARK.finditer(new)):
                    if m_old.group("body") != m_new.group("body"):
                        problems.append(f"{page}: block '{m_old.group('name')}' differs from "
                                        f"what lass prints now:\n{m_new.group('body')}")
            else:
                with open(path, "w") as f:
                    f.write(new)
    return problems
