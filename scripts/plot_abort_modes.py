#!/usr/bin/env python3
"""Abort-mode boundary chart from mode-`auto` `lass sweep` JSON files (the determinator's
coverage studies of docs/aborts.md), in the manner of the Shuttle's abort mode boundary charts:
per study, one band coloured by the mode flown (return, downrange, abort to orbit; the site in
the band where it changes), lost abort times in black, the boundaries as vertical marks; below,
the margin of the flown abort by abort time.

    build/lass scenario abort-auto > /tmp/auto.json
    build/lass sweep /tmp/auto.json --from 10 --to 420 --step 5 > /tmp/auto_sweep.json
    /usr/bin/python3 scripts/plot_abort_modes.py docs/img/abort-modes.png \\
        "booster shutdown=/tmp/auto_sweep.json"

scripts/make_figures runs it for docs/img/abort-modes.png.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"launch_site": "#1f77b4", "downrange": "#2e8b57", "orbit": "#9467bd"}
GAP = 1.6
NAMES = {"launch_site": "return (pitch-around)", "downrange": "downrange", "orbit": "abort to orbit"}


def short(site):
    return (site or "").split(" (")[0].split(",")[0].replace("International Airport", "").strip()


def main():
    out, series = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
    fig, axes = plt.subplots(2, 1, figsize=(11, 2.2 + 1.1 * len(series) + 2.6), sharex=True,
                             gridspec_kw={"height_ratios": [1.1 * len(series), 2.6]})
    band, margin = axes
    for n, (label, path) in enumerate(series):
        k = GAP * n  # the band's centre: room for the labels above and below
        doc = json.load(open(path))
        rows = doc["rows"]
        t = [r["abort_time_s"] for r in rows]
        step = t[1] - t[0] if len(t) > 1 else 5
        last_site, n_label = None, 0
        for r in rows:
            lost = r["outcome"] != "success"
            color = "black" if lost else COLORS[r["mode_flown"]]
            band.barh(k, step, left=r["abort_time_s"] - step / 2, height=0.7, color=color)
            site = None if lost or r["mode_flown"] == "orbit" else short(r["site_name"])
            if site and site != last_site:  # staggered in two rows under the band
                band.text(r["abort_time_s"] - step / 2, k + 0.38 + 0.14 * (n_label % 2), site,
                          fontsize=6, ha="left", va="top")
                n_label += 1
            last_site = site
        for j, b in enumerate(doc["summary"]["boundaries"]):  # names staggered in two rows
            band.plot([b["t_s"] + step / 2] * 2, [k - 0.4, k + 0.4], color="red", lw=1.5)
            band.text(b["t_s"] + step / 2, k - 0.42 - 0.14 * (j % 2), b["name"].replace("_", " "),
                      fontsize=6, color="red", ha="center", va="bottom")
        m = [max(r["margin"], -0.5) for r in rows]
        margin.plot(t, m, "o-", ms=3, label=label)
    band.set_yticks([GAP * n for n in range(len(series))])
    band.set_yticklabels([s[0] for s in series], fontsize=8)
    band.set_ylim(GAP * (len(series) - 1) + 1.0, -0.9)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLORS.values()]
    handles.append(plt.Rectangle((0, 0), 1, 1, color="black"))
    band.legend(handles, list(NAMES.values()) + ["no intact abort"], fontsize=7, ncol=4,
                loc="lower right")
    band.set_title("mode flown by the determinator per abort time (red: boundaries)", fontsize=9)
    margin.axhline(0, color="gray", lw=0.8)
    margin.set_ylabel("margin of the flown abort\n(clipped at -0.5)", fontsize=8)
    margin.set_xlabel("abort time, s after liftoff")
    margin.legend(fontsize=7)
    margin.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
