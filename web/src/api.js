// The HTTP calls of the dashboard, every one of them in api/openapi.json.

export class ApiError extends Error {
  constructor(status, problem) {
    super(problem?.detail || problem?.title || (typeof problem?.error === "string" ? problem.error : null) || `HTTP ${status}`);
    this.status = status;
    this.problem = problem || {};
    this.errors = problem?.errors || [];
  }
}

async function request(method, path, { body, headers } = {}) {
  const init = { method, headers: { Accept: "application/json", ...headers } };
  // Every change is sent as JSON, with or without a body: the server answers 415 otherwise
  // (a page of another site cannot send this type without a preflight, docs/api.md).
  if (method !== "GET") init.headers["Content-Type"] = "application/json";
  if (body !== undefined) init.body = JSON.stringify(body);
  const res = await fetch(path, init);
  if (res.status === 204) return null;
  const type = res.headers.get("Content-Type") || "";
  const data = type.includes("json") ? await res.json() : await res.text();
  if (!res.ok) throw new ApiError(res.status, typeof data === "object" ? data : { detail: data });
  return data;
}

let parametersPromise = null;
export const api = {
  health: () => request("GET", "/api/health"),
  parameters() {
    parametersPromise ??= request("GET", "/api/parameters").then((d) => d.parameters);
    return parametersPromise;
  },
  scenarios: () => request("GET", "/api/scenarios").then((d) => d.scenarios),
  scenario: (name) => request("GET", `/api/scenarios/${encodeURIComponent(name)}`),
  submit: (body) => request("POST", "/api/runs", { body }),
  runs({ status, label, limit = 50, cursor } = {}) {
    const q = new URLSearchParams();
    if (status) q.set("status", status);
    if (label) q.set("label", label);
    q.set("limit", String(limit));
    if (cursor) q.set("cursor", cursor);
    return request("GET", `/api/runs?${q}`);
  },
  run: (id) => request("GET", `/api/runs/${id}`),
  events: (id) => request("GET", `/api/runs/${id}/events`).then((d) => d.events),
  cancel: (id) => request("POST", `/api/runs/${id}/cancel`),
  // body {mode, site_name?, failure?}: 202 while powered flight lasts, 409 after it or a second time.
  abort: (id, body) => request("POST", `/api/runs/${id}/abort`, { body }),
  remove: (id) => request("DELETE", `/api/runs/${id}`),
  submitSweep: (body) => request("POST", "/api/sweeps", { body }),
  sweep: (id) => request("GET", `/api/sweeps/${id}`),
  cancelSweep: (id) => request("POST", `/api/sweeps/${id}/cancel`),
  submitStudy: (body) => request("POST", "/api/studies", { body }),
  studies: () => request("GET", "/api/studies?limit=20"),
  study: (id) => request("GET", `/api/studies/${id}`),
  cancelStudy: (id) => request("POST", `/api/studies/${id}/cancel`),
  studyRows: (id, offset, limit) => request("GET", `/api/studies/${id}/rows?offset=${offset}&limit=${limit}`),
  // Case k as a scenario; with an abort time, that abort row's (the abort enabled at it).
  studyCase: (id, k, abortTime) =>
    request("GET", `/api/studies/${id}/cases/${k}/scenario${abortTime != null ? `?abort_time_s=${abortTime}` : ""}`),
  // Every sample of a run (pages of 10000), only the given keys.
  async samples(id, fields) {
    const out = [];
    let cursor = null;
    do {
      const q = new URLSearchParams({ limit: "10000" });
      if (fields) q.set("fields", fields.join(","));
      if (cursor) q.set("cursor", cursor);
      const page = await request("GET", `/api/runs/${id}/samples?${q}`);
      out.push(...page.samples);
      cursor = page.next;
    } while (cursor);
    return out;
  },
  async samplesCsv(id) {
    const res = await fetch(`/api/runs/${id}/samples`, { headers: { Accept: "text/csv" } });
    if (!res.ok) throw new ApiError(res.status, await res.json().catch(() => null));
    return res.blob();
  },
  telemetryUrl(id) {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    return `${proto}//${location.host}/api/runs/${id}/telemetry`;
  },
};

export function download(blob, filename) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = filename;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
