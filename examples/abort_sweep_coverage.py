#!/usr/bin/env python3
"""Flies an abort sweep on a LASS server through the Python client and plots its coverage: the
outcome by abort time as a band (green success, amber miss, red loss, the mode flown written
over it) and the terminal range to the site by abort time.

    build/lass serve --port 8080 &
    PYTHONPATH=clients/python /usr/bin/python3 examples/abort_sweep_coverage.py coverage.png \\
        --url http://127.0.0.1:8080 --scenario abort-auto --from 10 --to 210 --step 5

The server's address: --url, else the environment's LASS_URL, else http://127.0.0.1:8080; a
token: --token or LASS_TOKEN. Prints the sweep's summary as JSON.
"""
import argparse
import json
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Run from a checkout without installing the client.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "clients" / "python"))
from lass_client import Client  # noqa: E402

COLORS = {"success": "#2e8b57", "miss": "#e0a020", "loss": "#c0392b"}
SHORT = {"launch_site": "RTLS", "downrange": "DR", "orbit": "ATO"}


def plot(rows, step_s, title, out):
    fig, (band, rng) = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True,
                                    gridspec_kw={"height_ratios": [1, 3]})
    for r in rows.itertuples():
        band.barh(0, step_s, left=r.abort_time_s - step_s / 2, height=0.8,
                  color=COLORS[r.outcome])
        band.text(r.abort_time_s, 0, SHORT.get(r.mode_flown, ""), ha="center", va="center",
                  fontsize=6, rotation=90, color="white")
    band.set_yticks([])
    band.set_title(title, fontsize=9)
    for outcome, group in rows.groupby("outcome"):
        rng.plot(group["abort_time_s"], group["range_to_site_nmi"], "o", ms=4,
                 color=COLORS[outcome], label=outcome)
    rng.set_ylabel("terminal range to site (nmi)")
    rng.set_xlabel("abort time from liftoff (s)")
    rng.grid(alpha=0.3)
    rng.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("png", help="the chart's path")
    p.add_argument("--url", default=os.environ.get("LASS_URL", "http://127.0.0.1:8080"))
    p.add_argument("--token", default=os.environ.get("LASS_TOKEN"))
    p.add_argument("--scenario", default="abort-auto",
                   help="a built-in scenario's name or a JSON file (default abort-auto)")
    p.add_argument("--from", dest="from_s", type=float, default=10.0)
    p.add_argument("--to", dest="to_s", type=float, default=210.0)
    p.add_argument("--step", dest="step_s", type=float, default=5.0)
    a = p.parse_args(argv)
    with Client(a.url, token=a.token, timeout=60) as lass:
        rows = lass.sweep(a.scenario, a.from_s, a.to_s, step_s=a.step_s, label="coverage")
    sweep = rows.attrs["sweep"]
    if sweep["status"] != "completed":
        sys.exit(f"sweep {sweep['id']} {sweep['status']}: {sweep.get('error')}")
    summary = rows.attrs["summary"]
    title = (f"{a.scenario}: aborts {a.from_s:g} to {a.to_s:g} s every {a.step_s:g} s, "
             f"{summary['success']} of {summary['cases']} intact "
             f"(green success, amber miss, red loss)")
    plot(rows, a.step_s, title, a.png)
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
