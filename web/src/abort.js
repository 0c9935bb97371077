// The abort in the run view: the outcome pill, mode flown, site and failure of the header; the
// candidates an `auto` abort weighed; the live abort panel (modes available now, from the
// run's `abort_modes` frames, and the ABORT button, POST /api/runs/{id}/abort). Every field of
// the result's `abort` block beyond outcome and reason is optional: an older run lacks them, and
// the UI then shows nothing for them.
import { api } from "./api.js";
import { el, fmt } from "./format.js";

export const pretty = (s) => String(s ?? "").replaceAll("_", " ");

// Mode names as the Shuttle's abort charts write them.
export const MODE_NAMES = { launch_site: "Return to launch site", downrange: "Downrange", orbit: "Abort to orbit", auto: "Auto" };
export const modeName = (m) => MODE_NAMES[m] ?? pretty(m);
const FAILURES = { booster_shutdown: "Booster shutdown", orbiter_engine_out: "Orbiter engine out" };

// "Return to launch site → KSC SLF", "Abort to orbit", "Downrange → Gander".
export function modeAndSite(mode, site) {
  if (!mode) return "";
  return mode !== "orbit" && site ? `${modeName(mode)} → ${site}` : modeName(mode);
}

// The mode flown and its site: the result's, else (an older run) the scenario's request.
export function flown(abort, scenarioAbort) {
  const mode = abort?.mode_flown ?? (scenarioAbort?.mode !== "auto" ? scenarioAbort?.mode : undefined);
  const site = abort?.mode_flown ? abort.site_name : scenarioAbort?.landing_site?.name;
  return { mode, site: mode === "orbit" ? null : site ?? null };
}

// The header's line: outcome pill, reason, mode flown → site, failure. Empty without an abort.
export function abortSummary(box, abort, scenarioAbort) {
  if (!abort?.outcome) {
    box.replaceChildren();
    box.hidden = true;
    return;
  }
  box.hidden = false;
  const f = flown(abort, scenarioAbort);
  const requested = abort.mode ?? scenarioAbort?.mode;
  const parts = [
    el("span", { class: `pill outcome-pill pill-${abort.outcome}`, "data-testid": "abort-outcome", "data-outcome": abort.outcome, text: `Abort ${abort.outcome}` }),
    el("span", { class: "abort-reason", "data-testid": "abort-reason", text: abort.outcome_reason || "" }),
  ];
  if (f.mode) {
    let text = modeAndSite(f.mode, f.site);
    if (f.mode === "orbit" && abort.orbit) text += ` (${fmt(abort.orbit.perigee_alt_nmi, 1)} × ${fmt(abort.orbit.apogee_alt_nmi, 1)} nmi)`;
    if (requested === "auto") text += " · picked by auto";
    parts.push(el("span", { class: "abort-mode", "data-testid": "abort-mode", "data-mode": f.mode, text }));
  }
  if (abort.failure) parts.push(el("span", { class: "abort-failure", "data-testid": "abort-failure", text: FAILURES[abort.failure] ?? pretty(abort.failure) }));
  if (abort.commanded_t_s != null) parts.push(el("span", { class: "muted", text: `at T+${fmt(abort.commanded_t_s, 1)} s` }));
  box.replaceChildren(...parts);
}

const marginText = (m) => (m == null ? "—" : `${m > 0 ? "+" : ""}${fmt(m, 3)}`);

// A JSON value with its keys sorted, to compare two settings objects.
const canon = (v) => JSON.stringify(v, (k, x) => (x && typeof x === "object" && !Array.isArray(x) ? Object.fromEntries(Object.entries(x).sort()) : x));

// The candidate flown: its mode and site, and (a site is weighed with more than one profile)
// its settings, else its margin.
function flownIndex(abort, rows) {
  const same = rows.map((c, i) => [c, i]).filter(([c]) => c.mode === abort.mode_flown && (c.site_name ?? null) === (abort.site_name ?? null));
  if (same.length <= 1) return same[0]?.[1] ?? -1;
  const bySettings = same.find(([c]) => abort.settings && canon(c.settings) === canon(abort.settings));
  return (bySettings ?? same.find(([c]) => c.margin === abort.margin) ?? same[0])[1];
}

// The profile of a candidate in a few words (its settings besides mode and site).
function profile(st) {
  if (!st) return "";
  const p = [];
  if (st.intermediate_altitude_ft != null) p.push(`h ${fmt(st.intermediate_altitude_ft / 1000, 0)}k ft`);
  if (st.terminal_energy?.velocity_fps != null) p.push(`V ${fmt(st.terminal_energy.velocity_fps, 0)} ft/s`);
  if (st.roll_deg != null) p.push(`roll ${fmt(st.roll_deg, 0)}°`);
  return p.join(", ");
}

// The candidates an `auto` abort weighed, best margin first, the flown one marked. Hidden when
// there are none.
export function candidatesTable(box, abort) {
  const all = abort?.candidates || [];
  box.hidden = !all.length;
  if (!all.length) return box.replaceChildren();
  const flownAt = flownIndex(abort, all);
  const rows = all.map((c, i) => ({ c, flown: i === flownAt })).sort((a, b) => (b.c.margin ?? -Infinity) - (a.c.margin ?? -Infinity));
  box.replaceChildren(
    el("h2", {}, "Abort modes weighed ", el("small", { text: `${all.length} candidates, best margin first` })),
    el("table", { class: "runs candidates", "data-testid": "abort-candidates" },
      el("thead", {}, el("tr", {}, ["", "Mode", "Site", "Profile", "Outcome", "Reason", "Range (nmi)", "Margin"].map((h) => el("th", { text: h })))),
      el("tbody", {}, rows.map(({ c, flown: isFlown }) => el("tr", { class: isFlown ? "flown" : "", "data-mode": c.mode, "data-site": c.site_name ?? "", "data-flown": isFlown ? "true" : "false" },
        el("td", { text: isFlown ? "▶ flown" : "" }),
        el("td", { text: modeName(c.mode) }),
        el("td", { text: c.site_name ?? "—" }),
        el("td", { class: "reason", text: profile(c.settings) }),
        el("td", {}, el("span", { class: `pill pill-${c.outcome}`, text: c.outcome ?? "—" })),
        el("td", { class: "reason", text: c.outcome_reason ?? "" }),
        el("td", { class: "num", text: fmt(c.range_to_site_nmi, 1) }),
        el("td", { class: `num ${c.margin > 0 ? "ok" : c.margin < 0 ? "bad" : ""}`, text: marginText(c.margin) }))))));
}

// The live abort panel: the latest abort_modes frame and the ABORT button.
export class AbortPanel {
  constructor(container, id) {
    this.id = id;
    this.modes = el("tbody");
    this.asOf = el("small", { "data-testid": "abort-modes-t" });
    this.select = el("select", { id: "abort-mode-select", "aria-label": "Abort mode" },
      ["auto", "launch_site", "downrange", "orbit"].map((m) => el("option", { value: m, text: modeName(m) })));
    this.button = el("button", { type: "button", class: "btn abort-btn", id: "abort-btn", "data-testid": "abort-btn" }, "ABORT");
    this.msg = el("p", { class: "abort-msg", "data-testid": "abort-msg", role: "status", "aria-live": "polite" });
    this.button.addEventListener("click", () => this.command());
    this.root = el("section", { class: "panel abort-panel", "data-testid": "abort-panel", "aria-label": "Abort" },
      el("h2", {}, "Abort ", this.asOf),
      el("table", { class: "runs abort-modes", "data-testid": "abort-modes" },
        el("thead", {}, el("tr", {}, ["Mode", "Site", "Available", "Margin"].map((h) => el("th", { text: h })))), this.modes),
      el("div", { class: "abort-controls" }, this.select, this.button), this.msg);
    this.modes.append(el("tr", {}, el("td", { colspan: 4, class: "muted", text: "waiting for the first abort-modes frame…" })));
    container.append(this.root);
  }

  // {t_s, failure?, modes: [{mode, site_name, available, outcome, outcome_reason, margin}],
  // pick?: {mode, site_name}}
  update(frame) {
    const failure = frame.failure ? ` · ${FAILURES[frame.failure] ?? pretty(frame.failure)} now` : "";
    this.asOf.textContent = `as of T+${fmt(frame.t_s, 0)} s${failure}`;
    const pick = frame.pick;
    const picked = (m) => pick && pick.mode === m.mode && (pick.site_name ?? null) === (m.site_name ?? null);
    this.modes.replaceChildren(...(frame.modes || []).map((m) => el("tr", {
      "data-mode": m.mode, "data-available": String(!!m.available), class: picked(m) ? "flown" : "",
      title: `${m.outcome ?? ""}${m.outcome_reason ? ` — ${m.outcome_reason}` : ""}${picked(m) ? " (auto's pick)" : ""}`,
    },
    el("td", { text: `${picked(m) ? "▶ " : ""}${modeName(m.mode)}` }),
    el("td", { text: m.site_name ?? "—" }),
    el("td", { class: m.available ? "ok" : "bad", text: m.available ? "yes" : "no" }),
    el("td", { class: `num ${m.margin > 0 ? "ok" : m.margin < 0 ? "bad" : ""}`, text: marginText(m.margin) }))));
  }

  async command() {
    this.button.disabled = true;
    this.select.disabled = true;
    this.msg.className = "abort-msg";
    this.msg.textContent = "commanding…";
    this.pending = true;
    try {
      const r = await api.abort(this.id, { mode: this.select.value });
      this.commanded = true;
      const t = r?.commanded_t_s ?? r?.t_s ?? this.abortT;
      this.msg.textContent = t != null ? `abort commanded at T+${fmt(t, 1)} s` : "abort commanded";
      this.msg.dataset.state = "commanded";
    } catch (e) {
      this.msg.textContent = e.message;
      this.msg.className = "abort-msg form-error";
      this.msg.dataset.state = "refused";
      this.pending = false;
      if (e.status !== 409) {
        this.button.disabled = false;
        this.select.disabled = false;
      }
    }
  }

  // The abort_commanded event: the button is spent; its time completes the message. An abort
  // of the scenario's own (not this button's) hides the panel.
  aborted(t_s) {
    this.abortT = t_s;
    if (!this.pending) this.root.hidden = true;
    this.button.disabled = true;
    this.select.disabled = true;
    if (this.commanded) this.msg.textContent = `abort commanded at T+${fmt(t_s, 1)} s`;
  }
}
