// The LASS dashboard: a single page routed on the client (/new, /runs/{id}, /archive,
// /overlay?ids=, /sweeps, /sweeps/{id}, /studies, /studies/{id}), served by `lass serve` from web/ (the server answers
// index.html for these).
import "./style.css";
import { api } from "./api.js";
import { archiveView } from "./archive.js";
import { el } from "./format.js";
import { newRunView } from "./newrun.js";
import { overlayView, runView } from "./runview.js";
import { studyFormView, studyView } from "./study.js";
import { sweepFormView, sweepView } from "./sweep.js";

const app = document.getElementById("app");
let dispose = () => {};
let generation = 0;

export function navigate(path) {
  history.pushState(null, "", path);
  route();
}

async function route() {
  dispose();
  dispose = () => {};
  const mine = ++generation;
  app.replaceChildren();
  const path = location.pathname.replace(/\/+$/, "") || "/";
  const view = el("div", { class: "view" });
  app.append(view);
  let nav = "new";
  try {
    let m;
    if ((m = /^\/runs\/(\d+)$/.exec(path))) {
      nav = "";
      document.title = `LASS — run ${m[1]}`;
      const d = await runView(view, Number(m[1]));
      if (mine === generation) dispose = d;
      else d();
    } else if (path === "/archive") {
      nav = "archive";
      document.title = "LASS — archive";
      await archiveView(view, navigate);
    } else if (path === "/overlay") {
      nav = "archive";
      const ids = (new URLSearchParams(location.search).get("ids") || "").split(",").map(Number).filter((n) => n > 0);
      document.title = `LASS — overlay ${ids.join(", ")}`;
      const d = await overlayView(view, ids);
      if (mine === generation) dispose = d;
      else d();
    } else if ((m = /^\/sweeps\/(\d+)$/.exec(path))) {
      nav = "sweeps";
      document.title = `LASS — sweep ${m[1]}`;
      const d = await sweepView(view, Number(m[1]), navigate);
      if (mine === generation) dispose = d;
      else d();
    } else if ((m = /^\/studies\/(\d+)$/.exec(path))) {
      nav = "studies";
      document.title = `LASS — study ${m[1]}`;
      const d = await studyView(view, Number(m[1]), navigate);
      if (mine === generation) dispose = d;
      else d();
    } else if (path === "/studies") {
      nav = "studies";
      document.title = "LASS — Monte Carlo study";
      await studyFormView(view, navigate);
    } else if (path === "/sweeps") {
      nav = "sweeps";
      document.title = "LASS — abort sweep";
      await sweepFormView(view, navigate);
    } else {
      document.title = "LASS — new run";
      await newRunView(view, navigate);
    }
  } catch (e) {
    view.append(el("p", { class: "form-error", role: "alert", text: e.status === 404 ? `Not found: ${e.message}` : `Error: ${e.message}` }));
  }
  for (const a of document.querySelectorAll("[data-nav]")) a.toggleAttribute("aria-current", a.dataset.nav === nav);
}

document.addEventListener("click", (e) => {
  const a = e.target.closest("a[data-link]");
  if (!a || e.ctrlKey || e.metaKey || e.shiftKey || e.button !== 0) return;
  e.preventDefault();
  navigate(a.getAttribute("href"));
});
window.addEventListener("popstate", route);

async function health() {
  const h = document.getElementById("health");
  try {
    const s = await api.health();
    h.textContent = `server ${s.status} · ${s.running} running · ${s.queued} queued · ${s.workers} workers`;
    h.className = "health ok";
  } catch {
    h.textContent = "server unreachable";
    h.className = "health bad";
  }
}
health();
setInterval(health, 10000);
route();
