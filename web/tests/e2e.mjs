// End-to-end test of the dashboard in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core; no browser download) against the real `lass serve` on a free port with a real
// SQLite file in a temporary folder. Screenshots of every view go to $LASS_E2E_ARTIFACTS.
// Exit status: 0 pass, 1 fail, 77 skipped (no browser, no bundle or no npm packages).
import { spawn } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { createInterface } from "node:readline";

const WEB = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const ROOT = path.resolve(WEB, "..");
const LASS_EXE = process.env.LASS_EXE || path.join(ROOT, "build", "lass");
const CHROMIUM = process.env.LASS_CHROMIUM || "/usr/bin/chromium";
const ARTIFACTS = process.env.LASS_E2E_ARTIFACTS || path.join(ROOT, "build", "e2e-artifacts");
const TOTAL_TIMEOUT_MS = 560_000; // the whole test, bounded; ctest's TIMEOUT is above it
const STEP = 120_000; // generous per-wait timeout for a loaded 2-core machine

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(77);
}
if (!existsSync(CHROMIUM)) skip(`${CHROMIUM} missing (scripts/setup installs Debian's chromium)`);
if (!existsSync(path.join(WEB, "node_modules", "playwright-core"))) skip("web/node_modules missing (scripts/setup runs npm ci)");
if (!existsSync(path.join(WEB, "dist", "app.js"))) skip("web/dist missing (scripts/build bundles it)");
if (!existsSync(LASS_EXE)) skip(`${LASS_EXE} missing`);
const { chromium } = await import("playwright-core");

const tmp = mkdtempSync(path.join(tmpdir(), "lass-e2e-"));
mkdirSync(ARTIFACTS, { recursive: true });
let server = null;
let context = null;
const consoleErrors = [];
let failed = false;

function check(cond, what) {
  if (!cond) throw new Error(`assertion failed: ${what}`);
  console.log(`ok - ${what}`);
}

async function startServer() {
  const proc = spawn(LASS_EXE, ["serve", "--port", "0", "--db", path.join(tmp, "lass.db"), "--web", WEB, "--workers", "2"], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  proc.stderr.on("data", (d) => process.stderr.write(`[lass] ${d}`));
  const first = await new Promise((resolve, reject) => {
    const rl = createInterface({ input: proc.stdout });
    const timer = setTimeout(() => reject(new Error("lass serve printed no address in 30 s")), 30_000);
    rl.once("line", (line) => {
      clearTimeout(timer);
      resolve(line);
    });
    proc.once("exit", (code) => reject(new Error(`lass serve exited with ${code}`)));
  });
  const m = /^listening on (http:\/\/\S+)/.exec(first);
  if (!m) throw new Error(`unexpected first line: ${first}`);
  return { proc, url: m[1] };
}

async function stopServer() {
  if (!server || server.proc.exitCode !== null) return;
  const exited = new Promise((r) => server.proc.once("exit", r));
  server.proc.kill("SIGTERM");
  const t = setTimeout(() => server.proc.kill("SIGKILL"), 10_000);
  await exited;
  clearTimeout(t);
}

async function shot(page, name) {
  await page.screenshot({ path: path.join(ARTIFACTS, `${name}.png`) });
  console.log(`   screenshot ${name}.png`);
}

const trackLength = (page) => page.evaluate(() => document.querySelector(".map .track-0")?.getAttribute("d")?.length ?? 0);
const chartPoints = (page) => page.evaluate(() => {
  // uPlot draws on canvases; the legend's x value and the number of drawn series tell us data is there.
  return document.querySelectorAll(".chart canvas").length;
});

// POST a JSON body from the test (not the page).
async function post(p, body) {
  const r = await fetch(`${server.url}${p}`, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  return { status: r.status, body: await r.json().catch(() => null) };
}
const getJson = async (p) => (await fetch(`${server.url}${p}`)).json();

// The ground track's labels: every pair of label boxes and every label against every other
// mark's symbol, measured in the page; the pairs that overlap.
const labelOverlaps = (page) => page.$$eval(".map .mark", (gs) => {
  const marks = gs.map((g) => ({ label: g.querySelector("text").textContent, text: g.querySelector("text").getBoundingClientRect(), glyph: g.querySelector("rect, path, circle").getBoundingClientRect() }));
  const hit = (a, b) => a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
  const bad = [];
  marks.forEach((a, i) => marks.forEach((b, j) => {
    if (i < j && hit(a.text, b.text)) bad.push(`${a.label} / ${b.label}`);
    if (i !== j && hit(a.text, b.glyph)) bad.push(`${a.label} / mark of ${b.label}`);
  }));
  return { labels: marks.map((m) => m.label), bad };
});

// The header's outcome pill: its outcome, text and colour.
const outcomePill = (page) => page.$eval("[data-testid=abort-outcome]", (e) => ({ outcome: e.dataset.outcome, text: e.textContent, bg: getComputedStyle(e).backgroundColor }));
const PILL_RGB = { success: "rgb(102, 187, 106)", miss: "rgb(255, 202, 40)", loss: "rgb(239, 83, 80)" };

async function submitFromForm(page, scenario, pacing, label) {
  await page.goto(`${server.url}/new`);
  await page.waitForSelector("#scenario-select option", { state: "attached", timeout: STEP });
  await page.selectOption("#scenario-select", scenario);
  await page.waitForFunction((s) => JSON.parse(document.querySelector("#scenario-json").value).name !== undefined && document.querySelector("#scenario-select").value === s, scenario);
  await page.waitForTimeout(300); // the scenario document replaces the form
  await page.check(`input[name=pacing][value="${pacing}"]`);
  await page.fill("#run-label", label);
  await page.click("#submit-run");
  await page.waitForURL(/\/runs\/\d+$/, { timeout: STEP });
  return Number(/\/runs\/(\d+)$/.exec(page.url())[1]);
}

async function main() {
  server = await startServer();
  console.log(`server at ${server.url}`);
  context = await chromium.launchPersistentContext(path.join(tmp, "profile"), {
    executablePath: CHROMIUM,
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1280, height: 800 },
    timeout: 60_000,
  });
  context.setDefaultTimeout(STEP);
  const page = context.pages()[0] || (await context.newPage());
  const apiCalls = [];
  // Chromium logs every 4xx response as "Failed to load resource"; the one 422 of the refused
  // run in step 5 and of the refused sweep in step 6 are expected (they are what the steps test)
  // and are the only ones let through: expect422 is the endpoint of the one awaited.
  let expect422 = null;
  let expect409 = false; // the refused ABORT of step 8b
  page.on("console", (m) => {
    if (m.type() !== "error") return;
    const expected = expect422 && /status of 422/.test(m.text()) && expect422.test(m.location().url || "");
    if (expected) expect422 = null;
    else if (expect409 && /status of 409/.test(m.text()) && /\/abort$/.test(m.location().url || "")) expect409 = false;
    else consoleErrors.push(`${m.text()} (${m.location().url || "?"})`);
  });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  // A refused API call says why in its problem document; kept for the failure report.
  page.on("response", async (r) => {
    if (r.status() < 400 || !r.url().includes("/api/")) return;
    const text = await r.text().catch(() => "");
    console.log(`   ${r.status()} ${r.request().method()} ${new URL(r.url()).pathname}: ${text.slice(0, 200)}`);
  });
  page.on("request", (r) => r.url().includes("/api/") && apiCalls.push(`${r.method()} ${new URL(r.url()).pathname}`));

  // 1. The nominal at x100 from the form; charts and ground track grow while it flies.
  await page.goto(`${server.url}/new`);
  await page.waitForSelector("#scenario-json");
  await shot(page, "new-run");
  const nominal = await submitFromForm(page, "nominal", "100", "e2e nominal");
  check(nominal > 0, `nominal submitted from the form, landed on /runs/${nominal}`);
  await page.waitForFunction(() => document.querySelector("[data-testid=link-state]")?.textContent.includes("live"));
  await page.waitForFunction(() => (document.querySelector(".map .track-0")?.getAttribute("d")?.length ?? 0) > 0);
  const len1 = await trackLength(page);
  const clock1 = await page.textContent("[data-testid=clock]");
  await page.waitForTimeout(1500);
  const len2 = await trackLength(page);
  const clock2 = await page.textContent("[data-testid=clock]");
  const statusMid = await page.textContent("[data-testid=run-status]");
  check(len2 > len1, `ground track grows while flying (${len1} -> ${len2} path characters)`);
  check(clock2 !== clock1, `mission clock advances (${clock1} -> ${clock2})`);
  check((await chartPoints(page)) >= 10, "ten or more time-history charts drawn");
  const legendAlt = await page.evaluate(() => document.querySelector("[data-chart=Altitude] figcaption")?.textContent || "");
  check(legendAlt === "Altitude (ft)", `altitude chart titled with its unit (${legendAlt})`);
  await shot(page, "run-live");
  check(statusMid !== "completed" || len2 > len1, `the run was in flight while watched (status ${statusMid})`);

  await page.waitForSelector("[data-testid=events] li[data-kind=insertion]", { timeout: STEP });
  check(true, "insertion event on the timeline");
  await page.waitForSelector("[data-testid=outcome][data-status=completed]", { timeout: STEP });
  const outcome = await page.textContent("[data-testid=outcome]");
  check(/Insertion/.test(outcome) && /nmi/.test(outcome), `outcome shows the insertion state (${outcome.slice(0, 80)}…)`);
  await page.waitForTimeout(500);
  await shot(page, "run-complete");
  await page.setViewportSize({ width: 1920, height: 1080 });
  await page.waitForTimeout(500);
  await shot(page, "run-complete-1920");
  await page.setViewportSize({ width: 1280, height: 800 });

  // 2. A deep link survives a reload: the archived run is replayed.
  await page.reload();
  await page.waitForSelector("[data-testid=outcome][data-status=completed]", { timeout: STEP });
  await page.waitForSelector("[data-testid=events] li[data-kind=insertion]", { timeout: STEP });
  check(page.url().endsWith(`/runs/${nominal}`), "reloaded /runs/{id} shows the same run, completed, with its insertion");
  await page.waitForFunction(() => (document.querySelector(".map .track-0")?.getAttribute("d")?.length ?? 0) > 0);

  // 3. An abort run as fast as possible: landing site and abort point on the map, outcome.
  const abort = await submitFromForm(page, "abort-downrange", "0", "e2e abort");
  await page.waitForSelector("[data-testid=outcome][data-status]", { timeout: STEP });
  const abortOutcome = await page.textContent("[data-testid=outcome]");
  check(/Abort outcome/.test(abortOutcome), `abort run ${abort} shows its abort outcome`);
  await page.waitForSelector(".map .mark-site", { timeout: STEP });
  await page.waitForSelector(".map .mark-abort", { timeout: STEP });
  check(true, "landing site and abort point marked on the ground track");
  const served = (await getJson(`/api/runs/${abort}`)).result.abort;
  const pill = await outcomePill(page);
  check(served.outcome === "success" && pill.outcome === "success" && pill.bg === PILL_RGB.success,
    `the header's outcome pill of abort-downrange is a green success (${pill.text}, ${pill.bg}; served ${served.outcome})`);
  const labels = await labelOverlaps(page);
  check(labels.labels.length >= 3 && labels.bad.length === 0, `no ground-track label overlaps another or a mark (${labels.labels.join(", ")}; overlaps: ${labels.bad.join(", ") || "none"})`);
  await shot(page, "run-abort-downrange");

  // 3b. A lost abort (abort-launch-site at 40 s): the header leads with a red loss and its reason,
  // the run's status only a small badge beside; pad and KSC labels apart; no live abort panel.
  const als = await getJson("/api/scenarios/abort-launch-site");
  als.abort.time_s = 40;
  const lost = await post("/api/runs", { scenario: als, realtime_factor: 0, label: "e2e lost abort" });
  check(lost.status === 201 || lost.status === 202, `abort-launch-site at 40 s submitted (${lost.status})`);
  await page.goto(`${server.url}/runs/${lost.body.id}`);
  await page.waitForSelector("[data-testid=outcome][data-status=completed]", { timeout: STEP });
  await page.waitForSelector("[data-testid=abort-outcome]");
  const lostServed = (await getJson(`/api/runs/${lost.body.id}`)).result.abort;
  const lostPill = await outcomePill(page);
  const lostReason = await page.textContent("[data-testid=abort-reason]");
  const lostStatus = await page.textContent("[data-testid=run-status]");
  check(lostServed.outcome === "loss" && lostPill.outcome === "loss" && lostPill.bg === PILL_RGB.loss && lostReason === lostServed.outcome_reason && lostReason.length > 0,
    `a lost abort leads with a red loss pill and its reason (${lostPill.text}: ${lostReason})`);
  check(lostStatus === "completed" && (await page.$eval("[data-testid=run-status]", (e) => e.classList.contains("small"))), "the run's status stays a small secondary badge");
  check(/Return to launch site/.test(await page.textContent("[data-testid=abort-mode]")), "the mode flown beside it");
  const lostLabels = await labelOverlaps(page);
  check(lostLabels.labels.length >= 3 && lostLabels.bad.length === 0, `pad, site, abort and present-position labels apart (${lostLabels.labels.join(", ")}; overlaps: ${lostLabels.bad.join(", ") || "none"})`);
  check(!(await page.isVisible("[data-testid=abort-panel]")) && !(await page.isVisible("[data-testid=abort-candidates]")), "no live abort panel and no candidates for a finished launch-site abort");
  await shot(page, "run-abort-lost");

  // 4. The archive: both runs listed; overlay them.
  await page.click("nav a[data-nav=archive]");
  await page.waitForSelector(`tr[data-run="${nominal}"]`);
  await page.waitForSelector(`tr[data-run="${abort}"]`);
  check(true, "archive lists both runs");
  // Filter by scenario name: only the abort run stays, then clear the filter.
  await page.fill("#filter-scenario", "abort-downrange");
  await page.dispatchEvent("#filter-scenario", "change");
  await page.waitForSelector(`tr[data-run="${nominal}"]`, { state: "detached", timeout: 20000 });
  check(await page.isVisible(`tr[data-run="${abort}"]`), "scenario filter keeps the abort run only");
  await page.fill("#filter-scenario", "");
  await page.dispatchEvent("#filter-scenario", "change");
  await page.waitForSelector(`tr[data-run="${nominal}"]`);
  await page.check(`tr[data-run="${nominal}"] input[type=checkbox]`);
  await page.check(`tr[data-run="${abort}"] input[type=checkbox]`);
  await shot(page, "archive");
  await page.click("#overlay-btn");
  await page.waitForURL(/\/overlay\?ids=/);
  await page.waitForSelector(".map .track-1");
  await page.waitForSelector("[data-chart=Altitude] canvas");
  const series = await page.evaluate(() => document.querySelector("[data-chart=Altitude] .u-legend")?.textContent || "");
  check(series.includes(`#${nominal}`) && series.includes(`#${abort}`), "overlay charts carry both runs");
  await page.waitForTimeout(500);
  await shot(page, "overlay");

  // 5. A bad field in the JSON editor: the server's message beside it.
  await page.goto(`${server.url}/new`);
  await page.waitForSelector("#scenario-json");
  await page.waitForFunction(() => document.querySelector("#scenario-json").value.length > 100);
  const text = await page.inputValue("#scenario-json");
  const doc = JSON.parse(text);
  doc.orbit.perigee_alt_nmi = 120;  // the apogee, 100, is now below it
  await page.fill("#scenario-json", JSON.stringify(doc, null, 2));
  expect422 = /\/api\/runs$/;
  await page.click("#submit-run");
  await page.waitForSelector("[data-testid=json-errors] li[data-path='/scenario/orbit/apogee_alt_nmi']");
  const msg = await page.textContent("[data-testid=json-errors]");
  check(/must not be below perigee/.test(msg), `the server's message beside the JSON editor (${msg.trim()})`);
  const fieldMsg = await page.textContent("#f-orbit-apogee_alt_nmi-error");
  check(/perigee/.test(fieldMsg), "and beside the apogee field of the form");
  check(/\/new$/.test(page.url()), "a refused run stays on the form");
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.setViewportSize({ width: 1280, height: 1000 });
  await shot(page, "new-run-errors");
  await page.setViewportSize({ width: 1280, height: 800 });

  // 6. An abort sweep from the Sweeps view: a refused range with the server's message beside the
  // field, then abort-launch-site 100-130 s every 10 s: four cases on the coverage band, the
  // summary, both curves; the /sweeps/{id} link survives a reload; a case opens a run of it.
  await page.click("nav a[data-nav=sweeps]");
  await page.waitForURL(/\/sweeps$/);
  await page.waitForSelector("#sweep-scenario option[value=abort-launch-site]", { state: "attached" });
  await page.selectOption("#sweep-scenario", "abort-launch-site");
  await page.waitForFunction(() => /launch_site/.test(document.querySelector("[data-testid=sweep-about]")?.textContent || ""));
  await page.fill("#sweep-from_s", "130");
  await page.fill("#sweep-to_s", "100");
  await page.fill("#sweep-step_s", "10");
  expect422 = /\/api\/sweeps$/;
  await page.click("#submit-sweep");
  await page.waitForFunction(() => document.querySelector("#sweep-to_s-error")?.textContent.length > 0);
  const toMsg = await page.textContent("#sweep-to_s-error");
  check(/before/.test(toMsg), `the server's message beside the last-abort-time field (${toMsg})`);
  check(/\/sweeps$/.test(page.url()), "a refused sweep stays on the form");
  await page.fill("#sweep-from_s", "100");
  await page.fill("#sweep-to_s", "130");
  await page.fill("#sweep-label", "e2e sweep");
  await page.click("#submit-sweep");
  await page.waitForURL(/\/sweeps\/\d+$/);
  const sweepId = Number(/\/sweeps\/(\d+)$/.exec(page.url())[1]);
  await page.waitForSelector("[data-testid=sweep-status][data-status=completed]", { timeout: STEP });
  const band = async () => page.$$eval("[data-testid=sweep-band] .cell", (cs) => cs.map((c) => `${c.dataset.abortTime}:${c.dataset.outcome}`));
  const cells = await band();
  check(cells.length === 4 && cells.every((c) => /^\d+:(success|miss|loss)$/.test(c)) && cells.map((c) => c.split(":")[0]).join() === "100,110,120,130",
    `sweep ${sweepId}: four cases on the coverage band (${cells.join(" ")})`);
  const summary = await page.textContent("[data-testid=sweep-summary]");
  const counts = Object.fromEntries(["success", "miss", "loss"].map((k) => [k, cells.filter((c) => c.endsWith(`:${k}`)).length]));
  const shown = await page.$$eval("[data-testid=sweep-summary] dd", (ds) => ds.map((d) => d.textContent));
  check(shown[0] === "4" && Number(shown[1]) === counts.success && Number(shown[2]) === counts.miss && Number(shown[3]) === counts.loss,
    `summary counts match the band (${summary.replace(/\s+/g, " ").slice(0, 90)})`);
  const captions = await page.$$eval(".sweep-charts figcaption", (fs) => fs.map((f) => f.textContent));
  check(captions.join("|") === "Terminal range to site (nmi)|Peak load (max_accel_g) (g)" && (await page.$$(".sweep-charts canvas")).length >= 2,
    `range and peak-load curves drawn with units (${captions.join(", ")})`);
  await page.reload();
  await page.waitForSelector("[data-testid=sweep-status][data-status=completed]", { timeout: STEP });
  check((await band()).join() === cells.join() && page.url().endsWith(`/sweeps/${sweepId}`), "reloaded /sweeps/{id} shows the same coverage");
  await page.waitForTimeout(500);
  await shot(page, "sweep-launch-site");
  await page.click("[data-testid=sweep-band] .cell[data-abort-time='120']");
  await page.waitForURL(/\/runs\/\d+$/, { timeout: STEP });
  await page.waitForSelector("[data-testid=outcome][data-status]", { timeout: STEP });
  const caseOutcome = await page.textContent("[data-testid=outcome]");
  const caseRun = (await (await fetch(`${server.url}/api/runs/${/\/runs\/(\d+)$/.exec(page.url())[1]}`)).json()).scenario.abort.time_s;
  check(caseRun === 120 && /Abort outcome/.test(caseOutcome), `a case of the band opens a run of that abort time (abort.time_s ${caseRun})`);

  // 6b. A long sweep (5-420 s every 0.05 s: 8301 cases, many seconds on two cores): its progress
  // bar moves while it runs, "Cancel sweep" stops it, and the view shows it cancelled with the
  // cases flown so far (fewer than the range's) and the reason.
  await page.click("nav a[data-nav=sweeps]");
  await page.waitForURL(/\/sweeps$/);
  await page.waitForSelector("#sweep-scenario option[value=abort-launch-site]", { state: "attached" });
  await page.selectOption("#sweep-scenario", "abort-launch-site");
  await page.fill("#sweep-from_s", "5");
  await page.fill("#sweep-to_s", "420");
  await page.fill("#sweep-step_s", "0.05");
  await page.fill("#sweep-label", "e2e long sweep");
  await page.click("#submit-sweep");
  await page.waitForURL(/\/sweeps\/\d+$/);
  const longId = Number(/\/sweeps\/(\d+)$/.exec(page.url())[1]);
  await page.waitForFunction(() => {
    const bar = document.querySelector(".run-meta progress");
    return document.querySelector("[data-testid=sweep-status]")?.dataset.status === "running" && bar.value > 0 && bar.value < 1;
  }, null, { timeout: STEP });
  const moving = await page.$eval(".run-meta progress", (b) => b.value);
  check(moving > 0 && moving < 1 && (await page.isVisible("#cancel-sweep")),
    `sweep ${longId}: the progress bar moves while it runs (${(100 * moving).toFixed(1)} %) and "Cancel sweep" is shown`);
  await page.click("#cancel-sweep");
  await page.waitForSelector("[data-testid=sweep-status][data-status=cancelled]", { timeout: STEP });
  await page.waitForSelector("[data-testid=sweep-error]");
  const reason = await page.textContent("[data-testid=sweep-error]");
  const flown = (await band()).length;
  const m = /(\d+) of 8301 cases flown/.exec(reason);
  check(m && Number(m[1]) === flown && flown > 0 && flown < 8301,
    `the cancelled sweep shows its ${flown} cases flown of 8301 and why (${reason.trim()})`);
  check(!(await page.isVisible("#cancel-sweep")), "no Cancel button once the sweep has ended");
  const stored = await (await fetch(`${server.url}/api/sweeps/${longId}`)).json();
  check(stored.status === "cancelled" && stored.rows.length === flown && stored.summary.complete === false && stored.summary.cases_total === 8301,
    `the server agrees: ${stored.status}, ${stored.rows.length} rows, cases_total ${stored.summary.cases_total}`);

  // 6c. The abort-mode chart of an auto sweep (abort-auto, 30-240 s every 30 s): a band coloured
  // by mode and site, losses black with their reason, the boundaries as named lines, the gaps
  // listed, the margin curve, the intact fraction; a case opens a run whose candidates table
  // marks the flown mode, and the map marks that mode's site.
  const scenarioNames = (await getJson("/api/scenarios")).scenarios.map((x) => x.name);
  {
    check(scenarioNames.includes("abort-auto"), "abort-auto among the built-in scenarios");
    await page.click("nav a[data-nav=sweeps]");
    await page.waitForSelector("#sweep-scenario option[value=abort-auto]", { state: "attached" });
    await page.selectOption("#sweep-scenario", "abort-auto");
    await page.waitForFunction(() => /auto/.test(document.querySelector("[data-testid=sweep-about]")?.textContent || ""));
    await page.fill("#sweep-from_s", "30");
    await page.fill("#sweep-to_s", "240");
    await page.fill("#sweep-step_s", "30");
    await page.fill("#sweep-label", "e2e auto sweep");
    await page.click("#submit-sweep");
    await page.waitForURL(/\/sweeps\/\d+$/);
    const autoId = Number(/\/sweeps\/(\d+)$/.exec(page.url())[1]);
    await page.waitForSelector("[data-testid=sweep-status][data-status=completed]", { timeout: STEP });
    await page.waitForSelector("[data-testid=abort-mode-chart]");
    const autoDoc = await getJson(`/api/sweeps/${autoId}`);
    const autoCells = await page.$$eval("[data-testid=abort-mode-chart] .cell", (cs) => cs.map((c) => ({ t: Number(c.dataset.abortTime), mode: c.dataset.mode, site: c.dataset.site, outcome: c.dataset.outcome, bg: getComputedStyle(c).backgroundColor, title: c.title })));
    check(autoCells.length === 8 && autoCells.every((c, i) => c.t === autoDoc.rows[i].abort_time_s && c.mode === autoDoc.rows[i].mode_flown && c.site === (autoDoc.rows[i].site_name ?? "")),
      `sweep ${autoId}: eight cells, each the mode and site flown (${autoCells.map((c) => `${c.t}:${c.mode}${c.site ? `/${c.site}` : ""}:${c.outcome}`).join(" ")})`);
    const losses = autoCells.filter((c) => c.outcome === "loss");
    check(losses.every((c) => c.bg === "rgb(0, 0, 0)" && c.title.includes(autoDoc.rows.find((r) => r.abort_time_s === c.t).outcome_reason)),
      `losses black with their reason on hover (${losses.length} of them)`);
    const modes = new Set(autoCells.filter((c) => c.outcome !== "loss").map((c) => `${c.mode}|${c.site}`));
    const colors = new Set(autoCells.filter((c) => c.outcome === "success").map((c) => c.bg));
    check(colors.size <= modes.size && autoCells.filter((c) => c.outcome === "success").every((c) => c.bg !== "rgb(0, 0, 0)"), `one colour per mode and site (${modes.size} modes/sites, ${colors.size} colours among the successes)`);
    const lines = await page.$$eval("[data-testid=boundary]", (bs) => bs.map((b) => b.dataset.name));
    const inRange = (autoDoc.summary.boundaries || []).filter((b) => b.t_s >= 30 && b.t_s <= 240).map((b) => b.name);
    check(lines.length === inRange.length && inRange.every((n) => lines.includes(n)), `the boundaries in the range drawn as named lines (${lines.join(", ") || "none"})`);
    const gapRows = await page.$$eval("[data-testid=sweep-gaps] tbody tr", (rs) => rs.map((r) => r.textContent));
    check(gapRows.length === (autoDoc.summary.gaps || []).length, `the gaps listed with reason and margin (${gapRows.join(" | ") || "none"})`);
    const intact = await page.textContent("[data-testid=intact-fraction]");
    check(intact === `${(100 * autoDoc.summary.intact_fraction).toFixed(1)} %`, `intact fraction in the summary (${intact})`);
    check((await page.$$eval(".sweep-charts figcaption", (fs) => fs.map((f) => f.textContent))).some((c) => /^Margin/.test(c)), "the margin curve drawn");
    await page.waitForTimeout(500);
    await shot(page, "sweep");  // docs/img/dashboard-sweep.png (scripts/make_figures)
    // A case of the chart: prefer one flown to a site.
    const pick = autoCells.find((c) => c.outcome === "success" && c.site) || autoCells.find((c) => c.site) || autoCells[0];
    await page.click(`[data-testid=abort-mode-chart] .cell[data-abort-time='${pick.t}']`);
    await page.waitForURL(/\/runs\/\d+$/, { timeout: STEP });
    await page.waitForSelector("[data-testid=outcome][data-status=completed]", { timeout: STEP });
    const autoRun = (await getJson(`/api/runs/${/\/runs\/(\d+)$/.exec(page.url())[1]}`)).result.abort;
    await page.waitForSelector("[data-testid=abort-candidates]");
    const cand = await page.$$eval("[data-testid=abort-candidates] tbody tr", (rs) => rs.map((r) => ({ mode: r.dataset.mode, site: r.dataset.site, flown: r.dataset.flown })));
    const flownRows = cand.filter((c) => c.flown === "true");
    check(cand.length === autoRun.candidates.length && flownRows.length === 1 && flownRows[0].mode === autoRun.mode_flown && flownRows[0].site === (autoRun.site_name ?? ""),
      `the auto run at ${pick.t} s lists its ${cand.length} candidates, the flown one (${autoRun.mode_flown} ${autoRun.site_name ?? ""}) marked`);
    if (autoRun.site_name) {
      const siteLabel = await page.textContent(".map .mark-site text");
      check(siteLabel === autoRun.site_name, `the map marks the flown site (${siteLabel})`);
    }
    check((await labelOverlaps(page)).bad.length === 0, "its labels apart too");
  }

  // 8. The live abort panel on a paced nominal (x20): the modes available now from the
  // abort_modes frames, the ABORT button (mode auto) commands the abort (202), the panel says
  // when and the button is spent; a second abort is refused (409); the run ends in an abort.
  const openapi = await getJson("/api/openapi.json");
  {
    check(!!openapi.paths?.["/api/runs/{id}/abort"]?.post, "POST /api/runs/{id}/abort in the OpenAPI document");
    const paced = await post("/api/runs", { scenario: "nominal", realtime_factor: 20, label: "e2e live abort" });
    await page.goto(`${server.url}/runs/${paced.body.id}`);
    await page.waitForSelector("[data-testid=abort-panel]");
    await page.waitForSelector("[data-testid=abort-modes] tr[data-mode]", { timeout: STEP });
    const frame = await page.$$eval("[data-testid=abort-modes] tr[data-mode]", (rs) => rs.map((r) => `${r.dataset.mode}:${r.dataset.available}`));
    check(frame.length >= 1, `the live abort panel shows the modes of the latest abort_modes frame (${frame.join(" ")})`);
    check((await page.inputValue("#abort-mode-select")) === "auto", "the mode selector defaults to auto");
    await page.waitForSelector("[data-testid=abort-modes] tr[data-available=true]", { timeout: STEP });
    await shot(page, "run-abort-panel");
    await page.click("#abort-btn");
    await page.waitForSelector("[data-testid=abort-msg][data-state]", { timeout: STEP });
    const said = await page.textContent("[data-testid=abort-msg]");
    check(/^abort commanded at T\+\d/.test(said) && (await page.isDisabled("#abort-btn")), `ABORT commanded: "${said}", button disabled`);
    const again = await post(`/api/runs/${paced.body.id}/abort`, { mode: "auto" });
    check(again.status === 409, `a second abort is refused (${again.status} ${JSON.stringify(again.body).slice(0, 100)})`);
    await page.waitForSelector("[data-testid=outcome][data-status=completed]", { timeout: STEP });
    await page.waitForSelector("[data-testid=abort-outcome]");
    const liveServed = (await getJson(`/api/runs/${paced.body.id}`)).result.abort;
    const livePill = await outcomePill(page);
    check(livePill.outcome === liveServed.outcome && livePill.bg === PILL_RGB[liveServed.outcome] && !(await page.isVisible("[data-testid=abort-panel]")),
      `the commanded abort ends in ${liveServed.outcome} (${liveServed.mode_flown} ${liveServed.site_name ?? ""}), shown in the pill; the panel gone`);
    await page.waitForTimeout(500);
    await shot(page, "run-abort");  // docs/img/dashboard-run-abort.png (scripts/make_figures)

    // 8b. ABORT in the coast after insertion: the server's 409 text beside the button.
    const late = await post("/api/runs", { scenario: "nominal", realtime_factor: 20, label: "e2e late abort" });
    await page.goto(`${server.url}/runs/${late.body.id}`);
    await page.waitForSelector("[data-testid=events] li[data-kind=insertion]", { timeout: STEP });
    expect409 = true;
    await page.click("#abort-btn");
    await page.waitForSelector("[data-testid=abort-msg][data-state]", { timeout: STEP });
    const refused = await page.$eval("[data-testid=abort-msg]", (m) => ({ state: m.dataset.state, text: m.textContent }));
    check(refused.state === "refused" && /powered flight/.test(refused.text) && (await page.isDisabled("#abort-btn")), `ABORT after insertion refused with the server's text (${refused.text})`);
  }

  // 9. A Monte Carlo study from the Studies view: abort-launch-site with 8 dispersed cases forked
  // at 100-250 s every 50 s: P(success) per abort time with its 90 % band, the histograms, the
  // failed flights listed; a failed flight (or case 0) flies with one click as a run of that case.
  {
    check(!!openapi.paths?.["/api/studies/{id}/cases/{k}/scenario"]?.get, "GET /api/studies/{id}/cases/{k}/scenario in the OpenAPI document");
    await page.click("nav a[data-nav=studies]");
    await page.waitForURL(/\/studies$/);
    await page.waitForSelector("#study-scenario option[value=abort-launch-site]", { state: "attached" });
    await page.selectOption("#study-scenario", "abort-launch-site");
    await page.fill("#study-dispersions", JSON.stringify({ seed: 3, cases: 8, parameters: [
      { path: "/scenario/launch/azimuth_deg", distribution: "normal", sigma_fraction: 0.01 }] }));
    await page.check("#study-aborts");
    await page.fill("#study-from_s", "100");
    await page.fill("#study-to_s", "250");
    await page.fill("#study-step_s", "50");
    await page.fill("#study-label", "e2e study");
    await page.click("#submit-study");
    await page.waitForURL(/\/studies\/\d+$/);
    const studyId = Number(/\/studies\/(\d+)$/.exec(page.url())[1]);
    await page.waitForSelector("[data-testid=study-status][data-status=completed]", { timeout: STEP });
    const served = (await getJson(`/api/studies/${studyId}`)).document;
    const dots = await page.$$eval("[data-testid=study-p-chart] circle", (cs) => cs.map((c) => Number(c.dataset.abortTime)));
    check(dots.join() === "100,150,200,250" && served.by_abort_time.length === 4,
      `study ${studyId}: P(success) at each of the 4 abort times with its 90 % band (${dots.join(", ")})`);
    const pText = await page.textContent("[data-testid=study-p-success]");
    check(pText.includes(served.summary.p_success.toFixed(3)), `the overall P(success) shown (${pText.trim().slice(0, 60)})`);
    const hist = await page.$$eval("[data-histogram]", (fs) => fs.map((f) => f.dataset.histogram));
    check(hist.includes("Peak dynamic pressure") && hist.includes("Peak q·α") && hist.includes("Peak load"), `histograms of the figures (${hist.join(", ")})`);
    const failedRows = served.rows.filter((r) => !r.success);
    const listed = await page.$$eval("[data-testid=study-failures] tbody tr", (rs) => rs.length);
    check(listed === Math.min(200, failedRows.length), `the ${failedRows.length} failed flights listed`);
    await page.setViewportSize({ width: 1280, height: 1100 });
    await page.waitForTimeout(300);
    await shot(page, "study");  // docs/img/dashboard-study.png (scripts/make_figures)
    await page.setViewportSize({ width: 1280, height: 800 });
    const row = failedRows[0] || served.rows[0];
    if (failedRows.length) await page.click(`[data-testid=study-failures] .fly-case >> nth=0`);
    else await page.click("#fly-any-case");
    await page.waitForURL(/\/runs\/\d+$/, { timeout: STEP });
    await page.waitForSelector("[data-testid=outcome][data-status]", { timeout: STEP });
    const flownCase = (await getJson(`/api/runs/${/\/runs\/(\d+)$/.exec(page.url())[1]}`)).scenario;
    check(flownCase.launch.azimuth_deg === row.inputs["/scenario/launch/azimuth_deg"] && (!failedRows.length || flownCase.abort.time_s === row.abort_time_s),
      `a case flies with one click: run of case ${row.case} (azimuth ${flownCase.launch.azimuth_deg} deg, abort ${flownCase.abort.time_s} s)`);

    // 9b. The same document imported in parts (header, two parts of rows, complete): its view
    // reads the rows through the pages and shows the same failed flights and histograms.
    const { rows: allRows, ...rest } = served;
    const begun = await post("/api/studies/imports", { ...rest, rows_total: allRows.length });
    const half = Math.ceil(allRows.length / 2);
    const parts = [await post(`/api/studies/${begun.body.id}/rows`, { first_row: 0, rows: allRows.slice(0, half) }),
      await post(`/api/studies/${begun.body.id}/rows`, { first_row: half, rows: allRows.slice(half) }),
      await post(`/api/studies/${begun.body.id}/complete`)];
    check(begun.status === 201 && parts.every((r) => r.status === 200) && parts[2].body.status === "completed",
      `study ${studyId}'s document imported in parts as study ${begun.body.id} (${allRows.length} rows in 2 parts)`);
    await page.goto(`${server.url}/studies/${begun.body.id}`);
    await page.waitForSelector("[data-testid=study-status][data-status=completed]", { timeout: STEP });
    await page.waitForSelector("[data-testid=study-p-success]", { timeout: STEP });
    const partsListed = await page.$$eval("[data-testid=study-failures] tbody tr", (rs) => rs.length);
    const partsHist = await page.$$eval("[data-histogram]", (fs) => fs.length);
    const partsDots = await page.$$eval("[data-testid=study-p-chart] circle", (cs) => cs.length);
    check(partsListed === listed && partsHist === hist.length && partsDots === 4 && !(await page.isVisible("[data-testid=study-rows-capped]")),
      `the part-imported study's view shows its rows from the pages: ${partsListed} failed flights, ${partsHist} histograms, P(success) at 4 abort times`);

    // 9c. More rows than the view reads (20,000): small rows in parts; the view says what it covers.
    const many = 20050;
    const bigStudy = await post("/api/studies/imports", { ...rest, rows_total: many });
    for (let first = 0; first < many; first += 8000) {
      const rows = Array.from({ length: Math.min(8000, many - first) }, (_, i) =>
        ({ case: first + i, success: (first + i) % 7 !== 0, outcome: "failure", max_q_psf: 600 + ((first + i) % 50) }));
      await post(`/api/studies/${bigStudy.body.id}/rows`, { first_row: first, rows });
    }
    const bigDone = await post(`/api/studies/${bigStudy.body.id}/complete`);
    await page.goto(`${server.url}/studies/${bigStudy.body.id}`);
    await page.waitForSelector("[data-testid=study-rows-capped]", { timeout: STEP });
    const capText = await page.textContent("[data-testid=study-rows-capped]");
    check(bigDone.body?.status === "completed" && capText.includes("first 20,000 of 20,050 flights"),
      `a study of ${many} rows: the view reads its first 20,000 and says so (${capText.slice(0, 80)})`);
  }

  // 7. Only endpoints of api/openapi.json; no console errors.
  const allowed = [/^GET \/api\/health$/, /^GET \/api\/parameters$/, /^GET \/api\/scenarios(\/[\w-]+)?$/, /^(GET|POST) \/api\/runs$/, /^(GET|DELETE) \/api\/runs\/\d+$/, /^GET \/api\/runs\/\d+\/(samples|events|telemetry)$/, /^POST \/api\/runs\/\d+\/(cancel|abort)$/, /^POST \/api\/sweeps$/, /^GET \/api\/sweeps\/\d+$/, /^POST \/api\/sweeps\/\d+\/cancel$/,
    /^(GET|POST) \/api\/studies$/, /^GET \/api\/studies\/\d+(\/rows)?$/, /^POST \/api\/studies\/\d+\/cancel$/, /^GET \/api\/studies\/\d+\/cases\/\d+\/scenario$/];
  const stray = apiCalls.filter((c) => !allowed.some((re) => re.test(c)));
  check(stray.length === 0, `only documented endpoints called (${new Set(apiCalls).size} distinct; stray: ${stray.join(", ") || "none"})`);
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(" | ") || "none"})`);
}

const watchdog = setTimeout(async () => {
  console.error(`FAIL: the test did not finish in ${TOTAL_TIMEOUT_MS / 1000} s`);
  await cleanup();
  process.exit(1);
}, TOTAL_TIMEOUT_MS);

async function cleanup() {
  try { if (context) await context.close(); } catch (e) { console.error(`closing the browser: ${e}`); }
  context = null;
  await stopServer().catch(() => {});
  rmSync(tmp, { recursive: true, force: true });
}

try {
  await main();
} catch (e) {
  failed = true;
  console.error(`FAIL: ${e.stack || e}`);
  if (consoleErrors.length) console.error(`console errors: ${consoleErrors.join(" | ")}`);
} finally {
  clearTimeout(watchdog);
  await cleanup();
}
console.log(failed ? "dashboard e2e: FAILED" : `dashboard e2e: passed; screenshots in ${ARTIFACTS}`);
process.exit(failed ? 1 : 0);
