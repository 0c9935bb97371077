// The sweep view (/sweeps, /sweeps/{id}): launch an abort sweep of a built-in abort scenario
// (POST /api/sweeps), watch its progress (GET /api/sweeps/{id}, polled), then read its abort
// coverage: outcome by abort time as a colored band (for an `auto` sweep the abort-mode chart of
// sweepmodes.js), terminal range to the site and peak load by
// abort time as curves, and the summary counts. A case of the band opens a new run of that abort
// time (POST /api/runs with the scenario's abort.time_s set). A queued or running sweep can be
// cancelled (POST /api/sweeps/{id}/cancel); a cancelled or interrupted one shows the cases it
// flew.
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { api } from "./api.js";
import { el, fmt } from "./format.js";
import { isAutoSweep, modeChart } from "./sweepmodes.js";

const SCENARIOS = ["abort-launch-site", "abort-downrange", "abort-auto"];
const OUTCOMES = [
  ["success", "Success", "terminal state inside the success box"],
  ["miss", "Miss", "reached the terminal state outside the box"],
  ["loss", "Loss", "loss of control or ground impact"],
];
const TERMINAL = new Set(["completed", "failed", "cancelled", "interrupted"]);
const POLL_MS = 500;

// [key of the request, label, unit, default]
const RANGE_FIELDS = [
  ["from_s", "First abort time", "s", 100],
  ["to_s", "Last abort time", "s", 250],
  ["step_s", "Step", "s", 10],
];

export async function sweepFormView(root, navigate) {
  const available = new Set((await api.scenarios()).map((s) => s.name));
  const names = SCENARIOS.filter((n) => available.has(n));
  const select = el("select", { id: "sweep-scenario" }, names.map((n) => el("option", { value: n, text: n })));
  const about = el("p", { class: "muted", "data-testid": "sweep-about" });
  const label = el("input", { id: "sweep-label", type: "text", maxlength: 200, placeholder: "optional" });
  const formError = el("p", { class: "form-error", role: "alert" });
  const otherErrors = el("ul", { class: "field-errors", "data-testid": "sweep-errors", "aria-live": "polite" });
  const submit = el("button", { type: "submit", class: "btn primary", id: "submit-sweep" }, "Sweep");
  const fields = new Map();
  const rangeSet = el("fieldset", {}, el("legend", { text: "Abort times (s after liftoff)" }),
    RANGE_FIELDS.map(([key, text, unit, def]) => {
      const input = el("input", { id: `sweep-${key}`, type: "number", step: "any", inputmode: "decimal", value: def });
      const err = el("span", { class: "field-error", id: `sweep-${key}-error`, "aria-live": "polite" });
      input.setAttribute("aria-describedby", err.id);
      fields.set(key, { input, err });
      return el("div", { class: "field" }, el("label", { for: input.id }, text, el("small", { text: ` (${unit})` })), input, err);
    }));

  let scenario = null;
  async function load() {
    scenario = await api.scenario(select.value);
    const a = scenario.abort || {};
    const s = a.success || {};
    const what = a.mode === "auto" ? "Mode auto: the determinator picks mode and site at each abort time" : `Mode ${a.mode ?? "—"} to ${a.landing_site?.name ?? "—"}`;
    about.textContent = `${what}; success: range to site ≤ ${fmt(s.max_range_nmi, 0)} nmi, ` +
      `altitude ${fmt(s.min_altitude_ft, 0)}–${fmt(s.max_altitude_ft, 0)} ft, peak load ≤ ${fmt(s.load_limit_g, 1)} g.`;
  }
  select.addEventListener("change", load);
  await load();

  function clearErrors() {
    for (const { input, err } of fields.values()) {
      err.textContent = "";
      input.removeAttribute("aria-invalid");
    }
    otherErrors.replaceChildren();
    formError.textContent = "";
  }

  const form = el("form", { class: "sweep-form", novalidate: true, "aria-label": "New abort sweep" },
    el("fieldset", {}, el("legend", { text: "Scenario" }),
      el("div", { class: "field" }, el("label", { for: select.id, text: "Built-in abort scenario" }), select),
      el("div", { class: "field" }, el("label", { for: label.id, text: "Label" }), label),
      el("div", { class: "wide" }, about)),
    rangeSet, otherErrors, formError, el("div", { class: "actions" }, submit));

  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    clearErrors();
    const body = { scenario };
    for (const [key, { input }] of fields) if (input.value !== "") body[key] = Number(input.value);
    if (label.value) body.label = label.value;
    submit.disabled = true;
    try {
      const sweep = await api.submitSweep(body);
      navigate(`/sweeps/${sweep.id}`);
    } catch (e) {
      submit.disabled = false;
      formError.textContent = e.errors?.length ? `The server refused the sweep: ${e.errors.length} invalid field(s).` : e.message;
      for (const { path, message } of e.errors || []) {
        const f = fields.get(path.replace(/^\//, ""));
        if (f) {
          f.err.textContent = message;
          f.input.setAttribute("aria-invalid", "true");
        } else otherErrors.append(el("li", { "data-path": path }, el("code", { text: path || "(body)" }), " ", message));
      }
    }
  });

  root.append(el("h1", {}, "Abort sweep ", el("small", { text: "the scenario's abort at every time of a range" })), form);
  return () => {};
}

export async function sweepView(root, id, navigate) {
  let timer = null;
  let disposed = false;
  const plots = [];
  const status = el("span", { class: "badge", "data-testid": "sweep-status" });
  const bar = el("progress", { max: 1, value: 0, "aria-label": "Progress of the sweep" });
  const pct = el("span", { "data-testid": "sweep-progress" });
  const notices = el("div", { class: "notices", role: "alert", "aria-live": "assertive" });
  const body = el("div", { class: "sweep-body" });
  const title = el("small");
  const cancelBtn = el("button", { type: "button", class: "btn danger", id: "cancel-sweep", hidden: true }, "Cancel sweep");
  cancelBtn.addEventListener("click", async () => {
    cancelBtn.disabled = true;
    try {
      const doc = await api.cancelSweep(id);
      if (disposed) return;
      clearTimeout(timer);
      header(doc);
      if (!TERMINAL.has(doc.status)) notices.textContent = "Cancelling: the cases in flight finish first…";
      timer = setTimeout(() => poll().catch((e) => (notices.textContent = e.message)), TERMINAL.has(doc.status) ? 0 : POLL_MS / 5);
    } catch (e) {
      cancelBtn.disabled = false;
      notices.textContent = `Could not cancel the sweep: ${e.message}`;
    }
  });
  root.append(el("section", { class: "run-header" },
    el("h1", {}, `Sweep ${id}`, title),
    el("div", { class: "run-meta" }, status, bar, pct, cancelBtn, el("a", { href: "/sweeps", "data-link": true, class: "btn", text: "New sweep" })),
    notices), body);

  function header(doc) {
    const r = doc.request || {};
    title.textContent = ` ${doc.label || ""} · ${r.scenario?.name ?? r.scenario ?? ""} · abort ${fmt(r.from_s, 0)}–${fmt(r.to_s, 0)} s every ${fmt(r.step_s ?? 5, 1)} s`;
    status.textContent = doc.status;
    status.className = `badge status-${doc.status}`;
    status.dataset.status = doc.status;
    const f = doc.progress?.fraction ?? 0;
    bar.value = f;
    pct.textContent = f > 0 && f < 1 ? `${(100 * f).toFixed(f < 0.1 ? 1 : 0)} %` : `${Math.round(100 * f)} %`;
    cancelBtn.hidden = TERMINAL.has(doc.status);
  }

  async function openCase(doc, row, button) {
    const given = doc.request.scenario;
    const scenario = typeof given === "string" ? await api.scenario(given) : structuredClone(given);
    scenario.abort = { ...scenario.abort, enabled: true, time_s: row.abort_time_s };
    button.disabled = true;
    try {
      const run = await api.submit({ scenario, realtime_factor: 0, label: `sweep ${doc.id} abort ${fmt(row.abort_time_s, 1)} s` });
      navigate(`/runs/${run.id}`);
    } catch (e) {
      button.disabled = false;
      notices.textContent = `Could not start the run: ${e.message}`;
    }
  }

  function coverage(doc) {
    const rows = doc.rows || [];
    const s = doc.summary || {};
    const success = doc.request?.scenario?.abort?.success || {};
    const counts = el("dl", { class: "sweep-summary", "data-testid": "sweep-summary" },
      [["Cases", s.cases], ["Success", s.success], ["Miss", s.miss], ["Loss", s.loss]].flatMap(([k, v]) => [
        el("dt", { text: k }), el("dd", { class: `count-${k.toLowerCase()}`, text: String(v ?? "—") })]),
      s.intact_fraction != null ? [el("dt", { text: "Intact" }), el("dd", { class: "count-intact", "data-testid": "intact-fraction", text: `${fmt(100 * s.intact_fraction, 1)} %` })] : null,
      el("dt", { text: "Success intervals" }),
      el("dd", { class: "wide", text: s.success_intervals?.length ? s.success_intervals.map(([a, b]) => `${fmt(a, 1)}–${fmt(b, 1)} s`).join(", ") : "none" }),
      s.boundaries?.length ? [el("dt", { text: "Boundaries" }), el("dd", { class: "wide", text: s.boundaries.map((b) => `${b.name.replaceAll("_", " ")} ${fmt(b.t_s, 1)} s`).join(", ") })] : null);

    const auto = isAutoSweep(doc);
    const cells = rows.map((row) => {
      const t = fmt(row.abort_time_s, 1);
      const b = el("button", {
        type: "button", class: `cell outcome-${row.outcome}`, "data-outcome": row.outcome, "data-abort-time": row.abort_time_s,
        title: `abort at ${t} s: ${row.outcome} — ${row.outcome_reason}; range ${fmt(row.range_to_site_nmi, 1)} nmi, peak ${fmt(row.max_accel_g, 2)} g. Click to fly it.`,
        "aria-label": `Abort at ${t} s: ${row.outcome}, ${row.outcome_reason}. Open a run of this case.`,
      });
      b.addEventListener("click", () => openCase(doc, row, b));
      return b;
    });
    const every = Math.max(1, Math.ceil(rows.length / 12));
    const ticks = rows.map((row, i) => el("span", { text: i % every === 0 || i === rows.length - 1 ? fmt(row.abort_time_s, 0) : "" }));
    const legend = el("ul", { class: "band-legend", "aria-label": "Legend" },
      OUTCOMES.map(([k, text, what]) => el("li", {}, el("span", { class: `swatch outcome-${k}` }), el("b", { text }), ` ${what}`)));
    const band = auto ? modeChart(rows, s, (row, b) => openCase(doc, row, b)) : el("section", { class: "panel", "aria-label": "Abort coverage" },
      el("h2", {}, "Outcome by abort time ", el("small", { text: "click a case to fly it" })),
      el("div", { class: "band", "data-testid": "sweep-band", role: "group" }, cells),
      el("div", { class: "band-ticks", "aria-hidden": "true" }, ticks),
      el("div", { class: "band-axis muted", text: "abort time (s after liftoff)" }),
      legend);

    const chartsBox = el("div", { class: "charts sweep-charts" });
    body.replaceChildren(el("div", { class: "sweep-top" }, band, el("section", { class: "panel", "aria-label": "Summary" }, el("h2", { text: "Summary" }), counts)), chartsBox);
    const t = rows.map((r) => r.abort_time_s);
    plots.push(curve(chartsBox, "Terminal range to site", "nmi", t, rows.map((r) => r.range_to_site_nmi), "#4fc3f7", success.max_range_nmi, 1));
    plots.push(curve(chartsBox, "Peak load (max_accel_g)", "g", t, rows.map((r) => r.max_accel_g), "#ffb74d", success.load_limit_g, 2));
    if (auto)
      plots.push(curve(chartsBox, "Margin of the mode flown, > 0 inside every criterion", "dimensionless", t, rows.map((r) => r.margin ?? null), "#ba68c8", 0, 2));
  }

  async function poll() {
    let doc;
    try {
      doc = await api.sweep(id);
    } catch (e) {
      if (e.status === 404 || disposed) throw e;
      notices.textContent = `Polling the sweep: ${e.message}; retrying.`;
      timer = setTimeout(() => poll().catch(() => {}), 4 * POLL_MS);
      return;
    }
    if (disposed) return;
    notices.textContent = "";
    header(doc);
    if (doc.status === "completed") coverage(doc);
    else if (TERMINAL.has(doc.status)) {
      // Cancelled or interrupted after some cases: those rows, under the reason.
      const why = el("p", { class: "form-error", "data-testid": "sweep-error", text: `Sweep ${doc.status}: ${doc.error || "no rows"}` });
      if (doc.rows?.length) {
        coverage(doc);
        body.prepend(why);
      } else body.replaceChildren(why);
    } else {
      if (!body.childElementCount) body.append(el("p", { class: "muted", text: "Flying the cases…" }));
      clearTimeout(timer);  // one polling chain, also after a cancel
      timer = setTimeout(() => poll().catch((e) => (notices.textContent = e.message)), POLL_MS);
    }
  }
  await poll();
  return () => {
    disposed = true;
    clearTimeout(timer);
    for (const p of plots) p.destroy();
  };
}

// One curve by abort time, points on, a dashed line at the success limit.
function curve(container, name, unit, t, y, color, limit, digits) {
  const box = el("figure", { class: "chart", "data-chart": name });
  box.append(el("figcaption", { text: `${name} (${unit})` }));
  container.append(box);
  const axis = { stroke: "#9fb3c8", grid: { stroke: "#1f2e3d", width: 1 }, ticks: { stroke: "#1f2e3d" } };
  const width = Math.max(320, Math.floor(((container.clientWidth || 1000) - 12) / 2) - 16);
  return new uPlot({
    width,
    height: 220,
    scales: { x: { time: false } },
    series: [
      { label: "abort time", value: (u, v) => (v == null ? "—" : `${fmt(v, 1)} s`) },
      { label: name, stroke: color, width: 1.5, spanGaps: false, points: { show: true, size: 6, fill: color }, value: (u, v) => (v == null ? "—" : `${fmt(v, digits)} ${unit}`) },
    ],
    axes: [
      { ...axis, label: "abort time (s after liftoff)", labelSize: 18, size: 36 },
      { ...axis, label: unit, labelSize: 18, size: 56 },
    ],
    hooks: {
      draw: [(u) => {
        if (limit == null || !Number.isFinite(limit)) return;
        const yy = u.valToPos(limit, "y", true);
        if (!(yy >= u.bbox.top && yy <= u.bbox.top + u.bbox.height)) return;
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = "rgba(102, 187, 106, 0.7)";
        ctx.setLineDash([5, 4]);
        ctx.beginPath();
        ctx.moveTo(u.bbox.left, yy);
        ctx.lineTo(u.bbox.left + u.bbox.width, yy);
        ctx.stroke();
        ctx.restore();
      }],
    },
  }, [t, y], box);
}
