// The abort-mode chart of an `auto` sweep, after the Shuttle's abort mode boundary charts: one
// band by abort time coloured by the mode flown (a shade per site, its name on the band), losses
// black with their reason in the cell's title, misses striped; the summary's boundaries as named
// vertical lines; its gaps listed with reason and margin. A cell opens a run of that abort time.
import { modeName, pretty } from "./abort.js";
import { el, fmt } from "./format.js";

// Shades per mode, one per site in the order the sites first appear.
const SHADES = {
  launch_site: ["#4fc3f7", "#0288d1", "#81d4fa"],
  downrange: ["#ba68c8", "#7e57c2", "#f06292", "#9575cd", "#ce93d8", "#ab47bc"],
  orbit: ["#26a69a", "#80cbc4"],
};
const SHORT = { launch_site: "RTLS", downrange: "DR", orbit: "ATO" };
// A site's name on the band: without its parenthesis or the part after a comma.
const shortSite = (name) => name.replace(/\s*\(.*\)\s*$/, "").replace(/,.*$/, "");
const LOSS = "#000";

// An `auto` sweep: its request's scenario says so (rows of every sweep may carry mode_flown);
// a scenario given by name: abort-auto, or rows flying more than one mode.
export function isAutoSweep(doc) {
  const scenario = doc.request?.scenario;
  if (typeof scenario === "string") return scenario === "abort-auto" || new Set((doc.rows || []).map((r) => r.mode_flown).filter(Boolean)).size > 1;
  return scenario?.abort?.mode === "auto";
}

// The colour of each (mode, site) key, in order of appearance.
function palette(rows) {
  const keys = new Map();
  const used = {};
  for (const r of rows) {
    if (!r.mode_flown || r.outcome === "loss") continue;
    const k = `${r.mode_flown}|${r.site_name ?? ""}`;
    if (keys.has(k)) continue;
    const shades = SHADES[r.mode_flown] ?? ["#90a4ae"];
    const i = (used[r.mode_flown] = (used[r.mode_flown] ?? -1) + 1);
    keys.set(k, { mode: r.mode_flown, site: r.site_name ?? null, color: shades[i % shades.length] });
  }
  return keys;
}

// Where time t falls on a band of equal cells centred on the rows' abort times (0..1), or null
// outside the band.
function position(times, t) {
  const n = times.length;
  if (!n || t < times[0] - 1e-9 || t > times[n - 1] + 1e-9) return null;
  if (n === 1) return 0.5;
  let i = 0;
  while (i < n - 2 && times[i + 1] <= t) i += 1;
  const fi = i + (t - times[i]) / (times[i + 1] - times[i]);
  return (fi + 0.5) / n;
}

const keyOf = (r) => `${r.mode_flown}|${r.site_name ?? ""}`;
const siteLabel = (mode, site) => (mode === "orbit" || !site ? modeName(mode) : `${modeName(mode)} → ${site}`);

export function modeChart(rows, summary, openCase) {
  const colors = palette(rows);
  const times = rows.map((r) => r.abort_time_s);
  const cells = rows.map((row) => {
    const t = fmt(row.abort_time_s, 1);
    const c = colors.get(keyOf(row));
    const color = row.outcome === "loss" || !c ? LOSS : c.color;
    const what = `${siteLabel(row.mode_flown, row.site_name)}: ${row.outcome} — ${row.outcome_reason ?? ""}${row.cause ? ` (${pretty(row.cause)})` : ""}`;
    const b = el("button", {
      type: "button", class: `cell mode-cell outcome-${row.outcome}-mode`,
      "data-outcome": row.outcome, "data-mode": row.mode_flown ?? "", "data-site": row.site_name ?? "", "data-abort-time": row.abort_time_s,
      style: row.outcome === "miss" ? `background: repeating-linear-gradient(45deg, ${color} 0 4px, #0b1118 4px 7px)` : `background: ${color}`,
      title: `abort at ${t} s: ${what}; margin ${fmt(row.margin, 2)}. Click to fly it.`,
      "aria-label": `Abort at ${t} s: ${what}. Open a run of this case.`,
    });
    b.addEventListener("click", () => openCase(row, b));
    return b;
  });

  // A name on each run of cells of one mode and site, where it fits.
  const names = [];
  for (let i = 0; i < rows.length;) {
    let j = i;
    while (j + 1 < rows.length && keyOf(rows[j + 1]) === keyOf(rows[i]) && (rows[j + 1].outcome === "loss") === (rows[i].outcome === "loss")) j += 1;
    const r = rows[i];
    if (r.outcome !== "loss" && r.mode_flown) {
      const text = `${SHORT[r.mode_flown] ?? pretty(r.mode_flown)}${r.site_name && r.mode_flown !== "orbit" ? ` ${shortSite(r.site_name)}` : ""}`;
      names.push(el("span", { class: "segment-name", style: `left: ${(100 * i) / rows.length}%; width: ${(100 * (j - i + 1)) / rows.length}%`, title: text, text }));
    }
    i = j + 1;
  }

  // Named vertical lines, their names on three levels above the band in time order, so that
  // neighbours stay readable.
  const bounds = [...(summary?.boundaries || [])].sort((a, b) => a.t_s - b.t_s);
  const lines = bounds.map((b, k) => {
    const x = position(times, b.t_s);
    if (x === null) return null;
    return el("div", { class: `boundary${x > 0.7 ? " label-left" : ""}`, "data-testid": "boundary", "data-name": b.name, style: `left: ${100 * x}%; top: ${-14 * (1 + (k % 3))}px`, title: `${pretty(b.name)} at ${fmt(b.t_s, 1)} s` },
      el("span", { text: `${pretty(b.name)} ${fmt(b.t_s, 0)} s` }));
  });

  const every = Math.max(1, Math.ceil(rows.length / 12));
  const ticks = rows.map((row, i) => el("span", { text: i % every === 0 || i === rows.length - 1 ? fmt(row.abort_time_s, 0) : "" }));
  const legend = el("ul", { class: "band-legend", "aria-label": "Legend" },
    [...colors.values()].map((c) => el("li", {}, el("span", { class: "swatch", style: `background: ${c.color}` }), el("b", { text: siteLabel(c.mode, c.site) }))),
    el("li", {}, el("span", { class: "swatch", style: `background: ${LOSS}; border: 1px solid #555` }), el("b", { text: "Loss" }), " hover for the reason"),
    el("li", {}, el("span", { class: "swatch", style: "background: repeating-linear-gradient(45deg, #9fb3c8 0 4px, #0b1118 4px 7px)" }), el("b", { text: "Miss" })));

  const gaps = summary?.gaps || [];
  const gapList = el("table", { class: "runs gaps", "data-testid": "sweep-gaps" },
    el("caption", { text: gaps.length ? "Gaps: abort times no mode covers" : "No gaps: every abort time has an intact mode" }),
    gaps.length ? el("thead", {}, el("tr", {}, ["From (s)", "To (s)", "Reason", "Margin"].map((h) => el("th", { text: h })))) : null,
    el("tbody", {}, gaps.map((g) => el("tr", { "data-reason": g.reason },
      el("td", { class: "num", text: fmt(g.from_s, 1) }), el("td", { class: "num", text: fmt(g.to_s, 1) }),
      el("td", { text: pretty(g.reason) }), el("td", { class: "num", text: fmt(g.margin, 2) })))));

  return el("section", { class: "panel", "aria-label": "Abort modes by abort time" },
    el("h2", {}, "Abort modes by abort time ", el("small", { text: "click a time to fly it" })),
    el("div", { class: "mode-chart", "data-testid": "abort-mode-chart" },
      el("div", { class: "band mode-band", "data-testid": "sweep-band", role: "group" }, cells),
      el("div", { class: "segment-names", "aria-hidden": "true" }, names),
      el("div", { class: "boundaries" }, lines)),
    el("div", { class: "band-ticks", "aria-hidden": "true" }, ticks),
    el("div", { class: "band-axis muted", text: "abort time (s after liftoff)" }),
    legend, gapList);
}
