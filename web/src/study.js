// The study view (/studies, /studies/{id}): start a Monte Carlo study of a built-in scenario with
// a dispersions block (POST /api/studies), watch its progress (GET /api/studies/{id}, polled),
// then read it: P(success) with its two-sided 90 % Clopper-Pearson band (per abort time, or one
// for a launch-only study), histograms of the figures over the flights, and the failed cases.
// The rows come in pages (GET /api/studies/{id}/rows, any study, one imported in parts too), up
// to MAX_ROWS: a cluster study's failed flights and histograms cover its first MAX_ROWS rows, and
// the view says so; P(success) and its band are the document's summary and by_abort_time, whole.
// A case flies with one click: its scenario (GET /api/studies/{id}/cases/{k}/scenario, for an
// abort row ?abort_time_s=T) becomes a new run (POST /api/runs).
import { api } from "./api.js";
import { el, fmt } from "./format.js";

const TERMINAL = new Set(["completed", "failed", "cancelled", "interrupted"]);
const POLL_MS = 500;
const PAGE_ROWS = 2000; // the server's largest page
const MAX_ROWS = 20000; // rows read for the failed flights and the histograms (~60 MB of JSON)
const SVG = "http://www.w3.org/2000/svg";

// The figures of a row shown as histograms: [key, label, unit, digits].
const FIGURES = [
  ["max_q_psf", "Peak dynamic pressure", "psf", 0],
  ["max_q_alpha_psf_deg", "Peak q·α", "psf·deg", 0],
  ["max_accel_g", "Peak load", "g", 2],
  ["velocity_error_fps", "Insertion velocity error", "ft/s", 2],
  ["altitude_error_ft", "Insertion altitude error", "ft", 0],
  ["flight_path_error_deg", "Insertion flight-path error", "deg", 3],
  ["inclination_error_deg", "Insertion inclination error", "deg", 3],
  ["range_to_site_nmi", "Abort range to site", "nmi", 1],
];

// The default dispersions of the form: 1 % on the launch azimuth and the pad's height (a user
// edits the JSON; docs/montecarlo.md lists the paths and distributions).
const DEFAULT_DISPERSIONS = {
  seed: 1,
  cases: 50,
  parameters: [{ path: "/scenario/launch/azimuth_deg", distribution: "normal", sigma_fraction: 0.01 }],
};

// A study's rows, page after page, at most MAX_ROWS; `total`: the rows it has.
async function studyRows(id) {
  const rows = [];
  let total = 0;
  while (rows.length < MAX_ROWS) {
    const page = await api.studyRows(id, rows.length, PAGE_ROWS);
    rows.push(...page.rows);
    total = page.rows_total;
    if (page.next == null || !page.rows.length) break;
  }
  return { rows: rows.slice(0, MAX_ROWS), total };
}

function svg(tag, attrs = {}) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

export async function studyFormView(root, navigate) {
  const names = (await api.scenarios()).map((s) => s.name);
  const select = el("select", { id: "study-scenario" }, names.map((n) => el("option", { value: n, text: n })));
  const label = el("input", { id: "study-label", type: "text", maxlength: 200, placeholder: "optional" });
  const dispersions = el("textarea", { id: "study-dispersions", rows: 8, spellcheck: "false", class: "mono" });
  dispersions.value = JSON.stringify(DEFAULT_DISPERSIONS, null, 2);
  const withAborts = el("input", { id: "study-aborts", type: "checkbox" });
  const times = ["from_s", "to_s", "step_s"].map((key, i) =>
    el("input", { id: `study-${key}`, type: "number", step: "any", value: [100, 250, 50][i], "aria-label": key }));
  const formError = el("p", { class: "form-error", role: "alert" });
  const errors = el("ul", { class: "field-errors", "data-testid": "study-errors", "aria-live": "polite" });
  const submit = el("button", { type: "submit", class: "btn primary", id: "submit-study" }, "Start study");
  const list = el("div", { "data-testid": "study-list" });

  const form = el("form", { class: "sweep-form", novalidate: true, "aria-label": "New Monte Carlo study" },
    el("fieldset", {}, el("legend", { text: "Scenario" }),
      el("div", { class: "field" }, el("label", { for: select.id, text: "Built-in scenario" }), select),
      el("div", { class: "field" }, el("label", { for: label.id, text: "Label" }), label),
      el("div", { class: "field wide" }, el("label", { for: dispersions.id, text: "Dispersions (JSON: seed, cases, parameters)" }), dispersions)),
    el("fieldset", {}, el("legend", { text: "Abort times (s after liftoff)" }),
      el("div", { class: "field check wide" }, el("label", { for: withAborts.id, text: "Fork each launch at abort times from, to, every" }), withAborts),
      times.map((t) => el("div", { class: "field" }, t))),
    errors, formError, el("div", { class: "actions" }, submit));

  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    errors.replaceChildren();
    formError.textContent = "";
    let scenario;
    try {
      scenario = { ...(await api.scenario(select.value)), dispersions: JSON.parse(dispersions.value) };
    } catch (e) {
      formError.textContent = `Dispersions: ${e.message}`;
      return;
    }
    const body = { scenario };
    if (withAborts.checked) {
      scenario.abort = { ...scenario.abort, enabled: true };
      body.abort_times = { from_s: Number(times[0].value), to_s: Number(times[1].value), step_s: Number(times[2].value) };
    }
    if (label.value) body.label = label.value;
    submit.disabled = true;
    try {
      const study = await api.submitStudy(body);
      navigate(`/studies/${study.id}`);
    } catch (e) {
      submit.disabled = false;
      formError.textContent = e.errors?.length ? `The server refused the study: ${e.errors.length} invalid field(s).` : e.message;
      for (const { path, message } of e.errors || [])
        errors.append(el("li", { "data-path": path }, el("code", { text: path || "(body)" }), " ", message));
    }
  });

  const studies = (await api.studies()).studies;
  if (studies.length)
    list.append(el("table", { class: "runs" }, el("caption", { text: "Recent studies" }),
      el("thead", {}, el("tr", {}, ["Study", "Status", "Label", "Created"].map((h) => el("th", { text: h })))),
      el("tbody", {}, studies.map((s) => el("tr", {},
        el("td", {}, el("a", { href: `/studies/${s.id}`, "data-link": true, text: `#${s.id}` })),
        el("td", {}, el("span", { class: `badge status-${s.status}`, text: s.status + (s.imported ? " (imported)" : "") })),
        el("td", { text: s.label }), el("td", { text: s.created_at }))))));

  root.append(el("h1", {}, "Monte Carlo study ", el("small", { text: "dispersed launches and their aborts" })), form, list);
  return () => {};
}

export async function studyView(root, id, navigate) {
  let timer = null;
  let disposed = false;
  const status = el("span", { class: "badge", "data-testid": "study-status" });
  const bar = el("progress", { max: 1, value: 0, "aria-label": "Progress of the study" });
  const pct = el("span", { "data-testid": "study-progress" });
  const notices = el("div", { class: "notices", role: "alert", "aria-live": "assertive" });
  const body = el("div", { class: "study-body" });
  const title = el("small");
  const cancelBtn = el("button", { type: "button", class: "btn danger", id: "cancel-study", hidden: true }, "Cancel study");
  cancelBtn.addEventListener("click", async () => {
    cancelBtn.disabled = true;
    try {
      header(await api.cancelStudy(id));
      clearTimeout(timer);
      timer = setTimeout(() => poll().catch((e) => (notices.textContent = e.message)), POLL_MS / 5);
    } catch (e) {
      cancelBtn.disabled = false;
      notices.textContent = `Could not cancel the study: ${e.message}`;
    }
  });
  root.append(el("section", { class: "run-header" },
    el("h1", {}, `Study ${id}`, title),
    el("div", { class: "run-meta" }, status, bar, pct, cancelBtn, el("a", { href: "/studies", "data-link": true, class: "btn", text: "New study" })),
    notices), body);

  function header(doc) {
    const s = doc.document?.study;
    title.textContent = ` ${doc.label || ""}${s ? ` · ${s.scenario_name} · ${s.cases} cases, seed ${s.seed}` : ""}${doc.imported ? " · imported" : ""}`;
    status.textContent = doc.status;
    status.className = `badge status-${doc.status}`;
    status.dataset.status = doc.status;
    const f = doc.progress?.fraction ?? 0;
    bar.value = f;
    pct.textContent = `${(100 * f).toFixed(f > 0 && f < 0.1 ? 1 : 0)} %`;
    cancelBtn.hidden = TERMINAL.has(doc.status);
  }

  // Case k (for an abort row, its abort) as a new run; its view opens.
  async function fly(doc, row, button) {
    button.disabled = true;
    try {
      const scenario = await api.studyCase(id, row.case, row.abort_time_s);
      const at = row.abort_time_s != null ? ` abort ${fmt(row.abort_time_s, 1)} s` : "";
      const run = await api.submit({ scenario, realtime_factor: 0, label: `study ${doc.id} case ${row.case}${at}` });
      navigate(`/runs/${run.id}`);
    } catch (e) {
      button.disabled = false;
      notices.textContent = `Could not fly case ${row.case}: ${e.message}`;
    }
  }

  function show(doc, rows, total) {
    const mc = doc.document;
    const s = mc.summary || {};
    const p = el("section", { class: "panel", "aria-label": "Probability of success" },
      el("h2", {}, "P(success) ", el("small", { text: "with its two-sided 90 % Clopper–Pearson band" })),
      el("p", { class: "p-success", "data-testid": "study-p-success" },
        el("b", { text: fmt(s.p_success, 3) }), ` [${fmt(s.p_success_lower_90, 3)}, ${fmt(s.p_success_upper_90, 3)}]`,
        el("span", { class: "muted", text: ` · ${s.successes ?? "—"} of ${s.flights ?? total} flights, ${s.cases ?? "—"} cases` })),
      mc.by_abort_time?.length ? probabilityChart(mc.by_abort_time) : null);
    const failed = rows.filter((r) => !r.success);
    const anyCase = el("input", { type: "number", min: 0, max: (s.cases ?? 1) - 1, value: 0, id: "fly-case", "aria-label": "Case to fly" });
    const flyAny = el("button", { type: "button", class: "btn", id: "fly-any-case", disabled: doc.imported || undefined }, "Fly case");
    flyAny.addEventListener("click", () => fly(doc, { case: Number(anyCase.value) }, flyAny));
    const failures = el("section", { class: "panel", "aria-label": "Failed cases" },
      el("h2", {}, `Failed flights (${failed.length}) `, el("small", { text: doc.imported ? "imported: no scenario to fly them from" : "click one to fly it" })),
      el("div", { class: "actions" }, anyCase, flyAny),
      failed.length ? el("div", { class: "study-failures" }, el("table", { class: "runs", "data-testid": "study-failures" },
        el("thead", {}, el("tr", {}, ["Case", "Abort at", "Outcome", "Why", ""].map((h) => el("th", { text: h })))),
        el("tbody", {}, failed.slice(0, 200).map((r) => {
          const b = el("button", { type: "button", class: "btn fly-case", "data-case": r.case, disabled: doc.imported || undefined }, "Fly");
          b.addEventListener("click", () => fly(doc, r, b));
          return el("tr", {}, el("td", { class: "num", text: String(r.case) }),
            el("td", { class: "num", text: r.abort_time_s != null ? `${fmt(r.abort_time_s, 1)} s` : "launch" }),
            el("td", { text: r.outcome || r.status }),
            el("td", { class: "reason", text: r.outcome_reason || r.termination_reason || "" }),
            el("td", {}, b));
        })))) : el("p", { class: "muted", text: "none" }));
    const histograms = el("div", { class: "charts study-histograms" },
      FIGURES.map(([key, name, unit, digits]) => histogram(name, unit, digits, rows.map((r) => r[key]), s.percentiles?.[key])).filter(Boolean));
    const capped = rows.length < total
      ? el("p", { class: "muted", "data-testid": "study-rows-capped",
        text: `The failed flights and the histograms cover the first ${rows.length.toLocaleString("en")} of ${total.toLocaleString("en")} flights; P(success) and its band cover all of them.` })
      : null;
    body.replaceChildren(...[el("div", { class: "study-top" }, p, failures), capped, histograms].filter(Boolean));
  }

  async function poll() {
    let doc;
    try {
      doc = await api.study(id);
    } catch (e) {
      if (e.status === 404 || disposed) throw e;
      notices.textContent = `Polling the study: ${e.message}; retrying.`;
      timer = setTimeout(() => poll().catch(() => {}), 4 * POLL_MS);
      return;
    }
    if (disposed) return;
    notices.textContent = "";
    header(doc);
    if (TERMINAL.has(doc.status)) {
      const { rows, total } = doc.document ? await studyRows(id) : { rows: [], total: 0 };
      if (disposed) return;
      if (total) show(doc, rows, total);
      else body.replaceChildren();
      if (doc.status !== "completed")
        body.prepend(el("p", { class: "form-error", "data-testid": "study-error", text: `Study ${doc.status}: ${doc.error || "no cases"}` }));
    } else {
      const waiting = doc.status === "importing"
        ? `Importing the rows: ${doc.progress?.rows_stored ?? 0} of ${doc.document?.rows_total ?? "?"} stored…`
        : "Flying the cases…";
      if (!body.childElementCount) body.append(el("p", { class: "muted", "data-testid": "study-waiting" }));
      const line = body.querySelector("[data-testid=study-waiting]");
      if (line) line.textContent = waiting;
      clearTimeout(timer);
      timer = setTimeout(() => poll().catch((e) => (notices.textContent = e.message)), POLL_MS);
    }
  }
  await poll();
  return () => {
    disposed = true;
    clearTimeout(timer);
  };
}

// P(success) by abort time: the 90 % band shaded, the estimate as points on a line.
function probabilityChart(by) {
  const W = 560, H = 220, L = 44, R = 10, T = 10, B = 34;
  const t0 = by[0].abort_time_s, t1 = by[by.length - 1].abort_time_s;
  const x = (t) => L + (t1 > t0 ? ((t - t0) / (t1 - t0)) * (W - L - R) : (W - L - R) / 2);
  const y = (p) => T + (1 - p) * (H - T - B);
  const box = svg("svg", { viewBox: `0 0 ${W} ${H}`, class: "p-chart", role: "img", "data-testid": "study-p-chart",
    "aria-label": `P(success) by abort time, ${by.length} abort times` });
  for (const p of [0, 0.5, 0.9, 1]) {
    box.append(svg("line", { x1: L, x2: W - R, y1: y(p), y2: y(p), class: "grid" }));
    const label = svg("text", { x: L - 6, y: y(p) + 4, "text-anchor": "end" });
    label.textContent = String(p);
    box.append(label);
  }
  const upper = by.map((b) => `${x(b.abort_time_s)},${y(b.p_success_upper_90)}`);
  const lower = by.map((b) => `${x(b.abort_time_s)},${y(b.p_success_lower_90)}`).reverse();
  box.append(svg("polygon", { points: [...upper, ...lower].join(" "), class: "band90" }));
  box.append(svg("polyline", { points: by.map((b) => `${x(b.abort_time_s)},${y(b.p_success)}`).join(" "), class: "estimate" }));
  for (const b of by) {
    const dot = svg("circle", { cx: x(b.abort_time_s), cy: y(b.p_success), r: 3.5, class: "estimate", "data-abort-time": b.abort_time_s });
    const tip = svg("title");
    tip.textContent = `abort at ${fmt(b.abort_time_s, 1)} s: P = ${fmt(b.p_success, 3)} [${fmt(b.p_success_lower_90, 3)}, ${fmt(b.p_success_upper_90, 3)}], ${b.successes} of ${b.cases}`;
    dot.append(tip);
    box.append(dot);
    const tick = svg("text", { x: x(b.abort_time_s), y: H - B + 14, "text-anchor": "middle" });
    tick.textContent = fmt(b.abort_time_s, 0);
    box.append(tick);
  }
  const axis = svg("text", { x: (L + W - R) / 2, y: H - 4, "text-anchor": "middle" });
  axis.textContent = "abort time (s after liftoff)";
  box.append(axis);
  return el("figure", { class: "chart" }, box);
}

// A histogram of one figure over the flights that have it (20 bins), with its p1/p50/p99.
function histogram(name, unit, digits, values, pct) {
  const v = values.filter((a) => a !== null && a !== undefined && Number.isFinite(a));
  if (!v.length) return null;
  const lo = Math.min(...v), hi = Math.max(...v);
  const n = 20, bins = new Array(n).fill(0);
  for (const a of v) bins[hi > lo ? Math.min(n - 1, Math.floor(((a - lo) / (hi - lo)) * n)) : 0]++;
  const W = 300, H = 120, peak = Math.max(...bins);
  const box = svg("svg", { viewBox: `0 0 ${W} ${H + 16}`, class: "histogram", role: "img", "aria-label": `${name}: ${v.length} flights from ${fmt(lo, digits)} to ${fmt(hi, digits)} ${unit}` });
  bins.forEach((c, i) => {
    const h = (c / peak) * H;
    const r = svg("rect", { x: (i * W) / n + 1, y: H - h, width: W / n - 2, height: h, class: "bin" });
    const tip = svg("title");
    tip.textContent = `${c} flight(s) in ${fmt(lo + ((hi - lo) * i) / n, digits)}–${fmt(lo + ((hi - lo) * (i + 1)) / n, digits)} ${unit}`;
    r.append(tip);
    box.append(r);
  });
  for (const [x, text, anchor] of [[0, fmt(lo, digits), "start"], [W, fmt(hi, digits), "end"]]) {
    const t = svg("text", { x, y: H + 13, "text-anchor": anchor });
    t.textContent = text;
    box.append(t);
  }
  const stats = pct ? ` · p1 ${fmt(pct.p1, digits)}, p50 ${fmt(pct.p50, digits)}, p99 ${fmt(pct.p99, digits)}` : "";
  return el("figure", { class: "chart", "data-histogram": name }, el("figcaption", { text: `${name} (${unit})${stats}` }), box);
}
