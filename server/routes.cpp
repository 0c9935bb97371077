#include "server/routes.h"

#include "api/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "api/errors.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/telemetry.h"

namespace lass::server {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr int kDefaultRunLimit = 50, kMaxRunLimit = 500;
constexpr int kDefaultSampleLimit = 1000, kMaxSampleLimit = 10000, kMaxBuckets = 10000;

// A client error that becomes a problem response.
struct HttpError {
  http::status status;
  std::string title, detail;
  json errors = nullptr;
  std::string allow = {};  // the Allow header of a 405 (RFC 9110 15.5.6)
};

[[noreturn]] void bad_request(const std::string& detail, const json& errors = nullptr) {
  throw HttpError{http::status::bad_request, "Bad request", detail, errors};
}
[[noreturn]] void not_found(const std::string& detail) {
  throw HttpError{http::status::not_found, "Not found", detail};
}

// A request body as JSON, discarded when malformed or nested deeper than kMaxDepth: the
// serializer that quotes a bad value in an error message recurses once per level, and 100,000
// nested arrays (200 kB, well under the body limit) overflowed the stack (test_hostile.py).
json parse_body(const std::string& body) {
  constexpr int kMaxDepth = 64;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : body) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if ((c == '[' || c == '{') && ++depth > kMaxDepth) {
      return json(json::value_t::discarded);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return json::parse(body, nullptr, false);
}

// Responses quote what the client sent (a decoded path segment, a query value), which may be any
// bytes: invalid UTF-8 is written as U+FFFD instead of throwing, since json::dump's type_error
// from inside handle()'s catch block used to end the server (GET /api/scenarios/%ff).
std::string dump_for_client(const json& body) {
  return body.dump(-1, ' ', false, json::error_handler_t::replace);
}

Response json_response(http::status status, const json& body) {
  Response res{status, 11};
  res.set(http::field::content_type, "application/json");
  res.body() = dump_for_client(body);
  return res;
}

std::string url_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      int v = 0;
      auto r = std::from_chars(s.data() + i + 1, s.data() + i + 3, v, 16);
      if (r.ec == std::errc() && r.ptr == s.data() + i + 3) {
        out += static_cast<char>(v);
        i += 2;
        continue;
      }
    }
    out += s[i] == '+' ? ' ' : s[i];
  }
  return out;
}

struct Target {
  std::vector<std::string> segments;  // decoded path segments
  std::string path;
  std::map<std::string, std::string> query;
};

Target parse_target(std::string_view target) {
  Target t;
  const auto q = target.find('?');
  t.path = std::string(target.substr(0, q));
  std::string_view path = target.substr(0, q);
  std::size_t pos = 0;
  while (pos < path.size()) {
    auto next = path.find('/', pos);
    if (next == std::string_view::npos) next = path.size();
    if (next > pos) t.segments.push_back(url_decode(path.substr(pos, next - pos)));
    pos = next + 1;
  }
  if (q != std::string_view::npos) {
    std::string_view qs = target.substr(q + 1);
    while (!qs.empty()) {
      auto amp = qs.find('&');
      std::string_view kv = qs.substr(0, amp);
      auto eq = kv.find('=');
      if (!kv.empty())
        t.query[url_decode(kv.substr(0, eq))] =
            eq == std::string_view::npos ? "" : url_decode(kv.substr(eq + 1));
      if (amp == std::string_view::npos) break;
      qs = qs.substr(amp + 1);
    }
  }
  return t;
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  std::int64_t v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

double query_number(const Target& t, const std::string& key, double fallback) {
  auto it = t.query.find(key);
  if (it == t.query.end()) return fallback;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used == it->second.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  bad_request(
      "query parameter " + key + " must be a number",
      json::array({{{"path", "?" + key}, {"message", "\"" + it->second + "\": not a number"}}}));
}

int query_int(const Target& t, const std::string& key, int fallback, int lo, int hi) {
  auto it = t.query.find(key);
  if (it == t.query.end()) return fallback;
  int v = 0;
  auto r = std::from_chars(it->second.data(), it->second.data() + it->second.size(), v);
  if (r.ec != std::errc() || r.ptr != it->second.data() + it->second.size() || v < lo || v > hi)
    bad_request(
        "query parameter " + key + " must be an integer in [" + std::to_string(lo) + ", " +
            std::to_string(hi) + "]",
        json::array({{{"path", "?" + key},
                      {"message", "\"" + it->second + "\": must be an integer in [" +
                                      std::to_string(lo) + ", " + std::to_string(hi) + "]"}}}));
  return v;
}

// Cursors are opaque to clients: the hex of "<kind>:<number>".
std::string make_cursor(const std::string& kind, std::int64_t n) {
  const std::string plain = kind + ":" + std::to_string(n);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : plain) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}

std::int64_t read_cursor(const Target& t, const std::string& kind) {
  auto it = t.query.find("cursor");
  if (it == t.query.end() || it->second.empty()) return 0;
  const std::string& c = it->second;
  std::string plain;
  bool ok = c.size() % 2 == 0;
  for (std::size_t i = 0; ok && i < c.size(); i += 2) {
    int v = 0;
    auto r = std::from_chars(c.data() + i, c.data() + i + 2, v, 16);
    ok = r.ec == std::errc() && r.ptr == c.data() + i + 2;
    plain += static_cast<char>(v);
  }
  if (ok && plain.rfind(kind + ":", 0) == 0) {
    std::int64_t n = 0;
    const char* b = plain.data() + kind.size() + 1;
    const char* e = plain.data() + plain.size();
    auto r = std::from_chars(b, e, n);
    if (r.ec == std::errc() && r.ptr == e && n >= 0) return n;
  }
  bad_request("invalid cursor",
              json::array({{{"path", "?cursor"}, {"message", "not a cursor of this listing"}}}));
}

json nullable(const std::string& s) {
  return s.empty() ? json(nullptr) : json(s);
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

const std::set<std::string> kStatuses = {"queued", "running",   "completed",
                                         "failed", "cancelled", "interrupted"};

std::string content_type_of(const fs::path& p) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"}};
  auto it = types.find(p.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

// The service reads no files named by a client: a scenario's `vehicle_file` would let a request
// probe the server's file system (the parse error quotes what it read) or block an I/O thread on
// a FIFO. Over HTTP the built-in data set is flown; `lass run` reads vehicle files.
bool refuse_vehicle_file(const json& scenario, json& errors) {
  if (!scenario.is_object() || !scenario.contains("vehicle_file")) return false;
  const json& v = scenario["vehicle_file"];
  if (v.is_string() && v.get_ref<const std::string&>().empty()) return false;
  errors.push_back({{"path", "/scenario/vehicle_file"},
                    {"message",
                     "must be empty over HTTP: the service flies the built-in vehicle data set "
                     "(vehicle files are read by the command line, lass run)"}});
  return true;
}

}  // namespace

Response problem(http::status status, const std::string& title, const std::string& detail,
                 const json& errors) {
  json body = {{"type", "about:blank"},
               {"title", title},
               {"status", static_cast<int>(status)},
               {"detail", detail}};
  if (!errors.is_null()) {
    body["type"] = "urn:lass:problem:validation";
    body["errors"] = errors;
  }
  Response res{status, 11};
  res.set(http::field::content_type, "application/problem+json");
  res.body() = dump_for_client(body);
  return res;
}

Routes::Routes(storage::Store& store, Hub& hub, RunManager& runs, const ServerOptions& options)
    : store_(store),
      hub_(hub),
      runs_(runs),
      options_(options),
      sweeps_(store, static_cast<unsigned>(std::max(1, static_cast<int>(runs.workers())))) {}

std::optional<std::int64_t> Routes::telemetry_target(const std::string& target) {
  const Target t = parse_target(target);
  if (t.segments.size() == 4 && t.segments[0] == "api" && t.segments[1] == "runs" &&
      t.segments[3] == "telemetry")
    return parse_id(t.segments[2]);
  return std::nullopt;
}

namespace {

// The scenario's `name` (nominal, abort-launch-site, ...) for listings and archive filters.
std::string scenario_name(const std::string& scenario_json) {
  const json s = json::parse(scenario_json, nullptr, false);
  return s.is_object() && s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>()
                                                                      : "";
}

}  // namespace

json Routes::run_document(const storage::RunRecord& r, bool full) const {
  json doc = {{"id", r.id},
              {"status", r.status},
              {"created_at", r.created_at},
              {"started_at", nullable(r.started_at)},
              {"finished_at", nullable(r.finished_at)},
              {"label", r.label},
              {"scenario_name", scenario_name(r.scenario_json)},
              {"scenario_hash", r.scenario_hash},
              {"code_version", r.code_version},
              {"progress", {{"t_s", r.progress_t_s}, {"fraction", r.progress_fraction}}},
              {"error", nullable(r.error)},
              {"links",
               {{"self", "/api/runs/" + std::to_string(r.id)},
                {"samples", "/api/runs/" + std::to_string(r.id) + "/samples"},
                {"events", "/api/runs/" + std::to_string(r.id) + "/events"},
                {"telemetry", "/api/runs/" + std::to_string(r.id) + "/telemetry"}}}};
  if (full) {
    doc["scenario"] = json::parse(r.scenario_json, nullptr, false);
    doc["result"] =
        r.result_json.empty() ? json(nullptr) : json::parse(r.result_json, nullptr, false);
  }
  return doc;
}

// GET /api/runs/{id}: the document is a function of the stored row alone, so the text made for an
// identical row is served again (a finished run's row never changes): no JSON parsed or written
// per request. The cache is bounded; an entry is replaced as soon as its row differs.
Response Routes::run_document_response(const storage::RunRecord& r) {
  constexpr std::size_t kMaxCachedDocuments = 256;
  std::shared_ptr<const std::string> body;
  {
    std::lock_guard lock(doc_cache_mutex_);
    auto it = doc_cache_.find(r.id);
    if (it != doc_cache_.end() && it->second.record == r) body = it->second.body;
  }
  if (!body) {
    body = std::make_shared<const std::string>(dump_for_client(run_document(r)));
    std::lock_guard lock(doc_cache_mutex_);
    if (doc_cache_.size() >= kMaxCachedDocuments && !doc_cache_.count(r.id))
      doc_cache_.erase(doc_cache_.begin());  // the oldest run
    doc_cache_[r.id] = CachedDocument{r, body};
  }
  Response res{http::status::ok, 11};
  res.set(http::field::content_type, "application/json");
  res.body() = *body;
  return res;
}

Response Routes::handle(const Request& req) {
  Response res;
  try {
    res = route(req);
  } catch (const HttpError& e) {
    res = problem(e.status, e.title, e.detail, e.errors);
    if (!e.allow.empty()) res.set(http::field::allow, e.allow);
  } catch (const storage::WriteFailed& e) {  // read-only, full disk: nothing was stored
    res = problem(http::status::service_unavailable, "Archive unavailable",
                  std::string(e.what()) + "; nothing was stored, retry later");
    res.set(http::field::retry_after, "10");
  } catch (const storage::StorageError&) {  // a read failed; no SQLite message leaves
    res = problem(http::status::service_unavailable, "Archive unavailable",
                  "the archive cannot be read; retry later");
    res.set(http::field::retry_after, "10");
  } catch (const std::exception&) {
    // No internals (messages, paths) leave the server.
    res = problem(http::status::internal_server_error, "Internal server error",
                  "the request could not be completed");
  }
  res.version(req.version());
  res.set(http::field::server, "lass");
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  if (req.method() == http::verb::head) {
    const auto n = res.body().size();
    res.body().clear();
    res.content_length(n);
  } else {
    res.prepare_payload();
  }
  return res;
}

Response Routes::route(const Request& req) {
  const Target t = parse_target(req.target());
  const auto& s = t.segments;
  const http::verb m = req.method();
  const bool mutating = m == http::verb::post || m == http::verb::delete_ || m == http::verb::put ||
                        m == http::verb::patch;
  auto allow = [&](std::initializer_list<http::verb> verbs, const char* allow_header) {
    for (auto v : verbs)
      if (v == m || (v == http::verb::get && m == http::verb::head)) return;
    HttpError e{
        http::status::method_not_allowed, "Method not allowed",
        std::string(req.method_string()) + " is not allowed here (allowed: " + allow_header + ")",
        nullptr, allow_header};
    throw e;
  };

  if (s.empty() || s[0] != "api") return static_file(req);

  if (mutating && !options_.token.empty()) {
    const std::string auth(req[http::field::authorization]);
    if (auth != "Bearer " + options_.token) {
      Response r = problem(http::status::unauthorized, "Unauthorized",
                           "this server needs Authorization: Bearer <token> for changes");
      r.set(http::field::www_authenticate, "Bearer");
      return r;
    }
  }

  if (s.size() == 2 && s[1] == "health") {
    allow({http::verb::get}, "GET");
    return json_response(http::status::ok, {{"status", runs_.stopping() ? "stopping" : "ok"},
                                            {"version", api::code_version()},
                                            {"workers", runs_.workers()},
                                            {"running", runs_.running()},
                                            {"queued", runs_.queued()}});
  }
  if (s.size() == 2 && s[1] == "openapi.json") {
    allow({http::verb::get}, "GET");
    Response r{http::status::ok, 11};
    r.set(http::field::content_type, "application/json");
    r.body() = openapi_document();
    return r;
  }
  if (s.size() == 2 && s[1] == "parameters") {
    allow({http::verb::get}, "GET");
    return json_response(http::status::ok, {{"parameters", api::telemetry_dictionary_json()}});
  }
  if (s.size() >= 2 && s[1] == "scenarios" && s.size() <= 3) {
    allow({http::verb::get}, "GET");
    const auto names = api::builtin_scenario_names();
    if (s.size() == 2) {
      json list = json::array();
      for (const auto& n : names) list.push_back({{"name", n}, {"href", "/api/scenarios/" + n}});
      return json_response(http::status::ok, {{"scenarios", list}});
    }
    if (std::find(names.begin(), names.end(), s[2]) == names.end())
      not_found("no built-in scenario named \"" + s[2] + "\"");
    return json_response(http::status::ok, api::builtin_scenario(s[2]));
  }
  if (s.size() >= 2 && s[1] == "runs") {
    if (s.size() == 2) {
      allow({http::verb::get, http::verb::post}, "GET, POST");
      return m == http::verb::post ? post_run(req) : list_runs(req);
    }
    const auto id = parse_id(s[2]);
    if (!id || s.size() > 4) not_found("no such run");
    if (s.size() == 3) {
      allow({http::verb::get, http::verb::delete_}, "GET, DELETE");
      auto rec = store_.run(*id);
      if (!rec) not_found("no run " + s[2]);
      if (m == http::verb::delete_) {
        if (runs_.active(*id))
          throw HttpError{http::status::conflict, "Conflict",
                          "run " + s[2] + " is " + rec->status + "; cancel it first"};
        store_.delete_run(*id);
        Response r{http::status::no_content, 11};
        return r;
      }
      return run_document_response(*rec);
    }
    if (s[3] == "samples") {
      allow({http::verb::get}, "GET");
      return get_samples(req, *id);
    }
    if (s[3] == "events") {
      allow({http::verb::get}, "GET");
      if (!store_.run(*id)) not_found("no run " + s[2]);
      json events = json::array();
      for (const auto& row : store_.events(*id)) events.push_back(json::parse(row.data));
      return json_response(http::status::ok, {{"events", events}});
    }
    if (s[3] == "cancel") {
      allow({http::verb::post}, "POST");
      auto rec = store_.run(*id);
      if (!rec) not_found("no run " + s[2]);
      if (runs_.cancel(*id) != RunManager::Cancel::kCancelled)
        throw HttpError{http::status::conflict, "Conflict",
                        "run " + s[2] + " is " + rec->status + " and cannot be cancelled"};
      store_.flush();
      return json_response(http::status::accepted, run_document(*store_.run(*id)));
    }
    if (s[3] == "telemetry") {
      allow({http::verb::get}, "GET");
      if (!store_.run(*id)) not_found("no run " + s[2]);
      Response r = problem(http::status::upgrade_required, "Upgrade required",
                           "this endpoint is a WebSocket (Upgrade: websocket)");
      r.set(http::field::upgrade, "websocket");
      return r;
    }
  }
  if (s.size() >= 2 && s[1] == "sweeps" && s.size() <= 4) {
    if (s.size() == 2) {
      allow({http::verb::post}, "POST");
      return post_sweep(req);
    }
    if (s.size() == 4 && s[3] != "cancel") not_found("no route for " + t.path);
    if (s.size() == 3)
      allow({http::verb::get}, "GET");
    else
      allow({http::verb::post}, "POST");
    const auto id = parse_id(s[2]);
    if (!id) not_found("no such sweep");
    if (s.size() == 3) return get_sweep(*id);
    // POST /api/sweeps/{id}/cancel, as for runs.
    if (!store_.sweep(*id)) not_found("no sweep " + s[2]);
    const bool cancelled = sweeps_.cancel(*id) == SweepRunner::Cancel::kCancelled;
    store_.flush();
    if (!cancelled)
      throw HttpError{
          http::status::conflict, "Conflict",
          "sweep " + s[2] + " is " + store_.sweep(*id)->status + " and cannot be cancelled"};
    Response r = get_sweep(*id);
    r.result(http::status::accepted);
    return r;
  }
  not_found("no route for " + t.path);
}

// POST /api/sweeps {scenario, from_s, to_s, step_s, label}: validated like a run and like
// `lass sweep`, stored, then flown in the background; 201 with the sweep's Location.
Response Routes::post_sweep(const Request& req) {
  json body = parse_body(req.body());
  if (body.is_discarded() || !body.is_object())
    throw HttpError{http::status::unprocessable_entity, "Invalid request body",
                    "the body must be a JSON object",
                    json::array({{{"path", ""}, {"message", "malformed JSON or not an object"}}})};
  json errors = json::array();
  double range[3] = {0, 0, 5};
  const char* keys[3] = {"from_s", "to_s", "step_s"};
  for (auto it = body.begin(); it != body.end(); ++it) {
    const std::string& k = it.key();
    if (k != "scenario" && k != "label" && k != "from_s" && k != "to_s" && k != "step_s")
      errors.push_back({{"path", "/" + k}, {"message", "unknown field"}});
  }
  for (int i = 0; i < 3; ++i) {
    if (!body.contains(keys[i])) {
      if (i < 2)
        errors.push_back(
            {{"path", std::string("/") + keys[i]}, {"message", "missing: required field"}});
      continue;
    }
    const json& v = body[keys[i]];
    if (!v.is_number())
      errors.push_back(
          {{"path", std::string("/") + keys[i]}, {"message", v.dump() + ": must be a number"}});
    else
      range[i] = v.get<double>();
  }
  std::string label;
  if (body.contains("label")) {
    if (!body["label"].is_string())
      errors.push_back({{"path", "/label"}, {"message", "must be a string"}});
    else
      label = body["label"].get<std::string>();
  }
  std::optional<api::LoadedScenario> loaded;
  try {
    const json scenario = body.value("scenario", json::object());
    if (!refuse_vehicle_file(scenario, errors))
      loaded = api::scenario_from_json(scenario, "scenario");
  } catch (const api::ValidationError& e) {
    for (const auto& fe : e.errors())
      errors.push_back({{"path", "/scenario" + fe.path}, {"message", fe.message}});
  }
  if (errors.empty()) {
    try {  // the range rules of `lass sweep`, before anything is stored
      api::validate_sweep_range(range[0], range[1], range[2]);
    } catch (const api::ValidationError& e) {
      static const std::map<std::string, std::string> names = {
          {"--from", "/from_s"}, {"--to", "/to_s"}, {"--step", "/step_s"}};
      for (const auto& fe : e.errors())
        errors.push_back({{"path", names.count(fe.path) ? names.at(fe.path) : fe.path},
                          {"message", fe.message}});
    }
  }
  if (!errors.empty())
    throw HttpError{http::status::unprocessable_entity, "Invalid sweep request",
                    std::to_string(errors.size()) + " invalid field(s)", errors};
  const std::int64_t id = store_.create_sweep(label, body.dump(), api::code_version());
  if (!sweeps_.submit({id, std::move(*loaded), range[0], range[1], range[2]})) {
    store_.update_sweep(id, "failed", 0.0, "", "the sweep queue was full");
    Response r = problem(http::status::service_unavailable, "Service unavailable",
                         "the sweep queue is full; retry later");
    r.set(http::field::retry_after, "10");
    return r;
  }
  store_.flush();
  Response r = get_sweep(id);
  r.result(http::status::created);
  r.set(http::field::location, "/api/sweeps/" + std::to_string(id));
  return r;
}

Response Routes::get_sweep(std::int64_t id) {
  auto rec = store_.sweep(id);
  if (!rec) not_found("no sweep " + std::to_string(id));
  json doc{{"id", rec->id},
           {"status", rec->status},
           {"created_at", rec->created_at},
           {"started_at", rec->started_at.empty() ? json(nullptr) : json(rec->started_at)},
           {"finished_at", rec->finished_at.empty() ? json(nullptr) : json(rec->finished_at)},
           {"label", rec->label},
           {"code_version", rec->code_version},
           {"request", json::parse(rec->request_json, nullptr, false)},
           {"progress", {{"fraction", rec->progress_fraction}}},
           {"error", rec->error.empty() ? json(nullptr) : json(rec->error)}};
  if (!rec->result_json.empty()) {
    const json result = json::parse(rec->result_json, nullptr, false);
    doc["rows"] = result.value("rows", json::array());
    doc["summary"] = result.value("summary", json::object());
  } else {
    doc["rows"] = nullptr;
    doc["summary"] = nullptr;
  }
  return json_response(http::status::ok, doc);
}

Response Routes::post_run(const Request& req) {
  json body = parse_body(req.body());
  if (body.is_discarded())
    throw HttpError{http::status::unprocessable_entity, "Invalid request body",
                    "the body is not JSON",
                    json::array({{{"path", ""}, {"message", "malformed JSON"}}})};
  json errors = json::array();
  if (!body.is_object()) {
    errors.push_back({{"path", ""}, {"message", "the body must be a JSON object"}});
  } else {
    for (auto it = body.begin(); it != body.end(); ++it)
      if (it.key() != "scenario" && it.key() != "realtime_factor" && it.key() != "label")
        errors.push_back({{"path", "/" + it.key()}, {"message", "unknown field"}});
  }
  double rf = 0;
  std::string label;
  json scenario = json::object();
  if (body.is_object()) {
    if (body.contains("realtime_factor")) {
      const auto& v = body["realtime_factor"];
      if (!v.is_number() || v.get<double>() < 0 || v.get<double>() > 10000)
        errors.push_back({{"path", "/realtime_factor"},
                          {"message", v.dump() + ": must be a number in [0, 10000]"}});
      else
        rf = v.get<double>();
    }
    if (body.contains("label")) {
      const auto& v = body["label"];
      if (!v.is_string() || v.get<std::string>().size() > 200)
        errors.push_back(
            {{"path", "/label"}, {"message", "must be a string of at most 200 characters"}});
      else
        label = v.get<std::string>();
    }
    if (body.contains("scenario")) scenario = body["scenario"];
  }
  std::optional<api::LoadedScenario> loaded;
  try {
    if (!refuse_vehicle_file(scenario, errors))
      loaded = api::scenario_from_json(scenario, "scenario");
  } catch (const api::ValidationError& e) {
    for (const auto& fe : e.errors())
      errors.push_back({{"path", "/scenario" + fe.path}, {"message", fe.message}});
  }
  if (!errors.empty())
    throw HttpError{http::status::unprocessable_entity, "Invalid run request",
                    std::to_string(errors.size()) + " invalid field(s)", errors};

  const std::string key(req["Idempotency-Key"]);
  const std::string body_hash = api::fnv1a_hex(body.dump());
  std::lock_guard lock(idempotency_mutex_);
  if (!key.empty()) {
    if (auto prior = store_.idempotency(key)) {
      if (prior->second != body_hash)
        throw HttpError{http::status::unprocessable_entity, "Idempotency-Key reused",
                        "this Idempotency-Key was used with a different body"};
      if (auto rec = store_.run(prior->first)) {
        Response r = json_response(http::status::created, run_document(*rec));
        r.set(http::field::location, "/api/runs/" + std::to_string(rec->id));
        return r;
      }
    }
  }
  const auto id = runs_.submit({std::move(*loaded), rf, label, key, body_hash});
  if (!id) {
    Response r = problem(
        http::status::service_unavailable, "Service unavailable",
        runs_.stopping() ? "the server is shutting down" : "the run queue is full; retry later");
    r.set(http::field::retry_after, "5");
    return r;
  }
  auto rec = store_.run(*id);
  if (!rec)  // committed before submit() returned; absent only if the archive failed
    throw HttpError{http::status::service_unavailable, "Archive unavailable",
                    "the run was accepted but cannot be read back from the archive"};
  if (rec->status != "queued") {  // a free worker was faster than this reply: describe the run
    rec->status = "queued";       // as it was accepted
    rec->started_at.clear();
    rec->finished_at.clear();
    rec->result_json.clear();
    rec->error.clear();
    rec->progress_t_s = rec->progress_fraction = 0;
  }
  Response r = json_response(http::status::created, run_document(*rec));
  r.set(http::field::location, "/api/runs/" + std::to_string(*id));
  return r;
}

Response Routes::list_runs(const Request& req) {
  const Target t = parse_target(req.target());
  for (const auto& [k, v] : t.query)
    if (k != "status" && k != "label" && k != "limit" && k != "cursor")
      bad_request("unknown query parameter " + k,
                  json::array({{{"path", "?" + k}, {"message", "unknown query parameter"}}}));
  storage::RunQuery q;
  if (auto it = t.query.find("status"); it != t.query.end()) {
    if (!kStatuses.count(it->second))
      bad_request("unknown status",
                  json::array({{{"path", "?status"},
                                {"message", "\"" + it->second +
                                                "\": one of queued, running, completed, failed, "
                                                "cancelled, interrupted"}}}));
    q.status = it->second;
  }
  if (auto it = t.query.find("label"); it != t.query.end()) q.label = it->second;
  const int limit = query_int(t, "limit", kDefaultRunLimit, 1, kMaxRunLimit);
  q.limit = limit + 1;
  q.before_id = read_cursor(t, "before");
  auto recs = store_.runs(q);
  json next = nullptr;
  if (static_cast<int>(recs.size()) > limit) {
    recs.resize(static_cast<std::size_t>(limit));
    next = make_cursor("before", recs.back().id);
  }
  json list = json::array();
  for (const auto& r : recs) list.push_back(run_document(r, false));
  return json_response(http::status::ok, {{"runs", list}, {"next", next}});
}

Response Routes::get_samples(const Request& req, std::int64_t id) {
  const Target t = parse_target(req.target());
  if (!store_.run(id)) not_found("no run " + std::to_string(id));
  for (const auto& [k, v] : t.query)
    if (k != "fields" && k != "from_s" && k != "to_s" && k != "limit" && k != "cursor" &&
        k != "count")
      bad_request("unknown query parameter " + k,
                  json::array({{{"path", "?" + k}, {"message", "unknown query parameter"}}}));
  // The selected keys, in dictionary order; t_s always.
  std::vector<std::string> fields;
  if (auto it = t.query.find("fields"); it != t.query.end() && !it->second.empty()) {
    std::set<std::string> wanted;
    std::stringstream ss(it->second);
    for (std::string f; std::getline(ss, f, ',');)
      if (!f.empty()) wanted.insert(f);
    json errors = json::array();
    const auto& keys = api::sample_keys();
    for (const auto& w : wanted)
      if (std::find(keys.begin(), keys.end(), w) == keys.end())
        errors.push_back({{"path", "?fields"},
                          {"message", "\"" + w + "\": not a telemetry key (GET /api/parameters)"}});
    if (!errors.empty()) bad_request("unknown telemetry field", errors);
    for (const auto& k : keys)
      if (k == "t_s" || wanted.count(k)) fields.push_back(k);
  } else {
    fields = api::sample_keys();
  }
  const double from_s = query_number(t, "from_s", -1e300), to_s = query_number(t, "to_s", 1e300);
  // Where each of `fields` is in a sample's layout (-1: absent), found once per layout.
  std::shared_ptr<const storage::SampleLayout> layout;
  std::vector<int> where;
  auto fields_of = [&](const storage::StoredSample& s) -> const std::vector<int>& {
    if (s.layout != layout) {
      layout = s.layout;
      where.clear();
      for (const auto& k : fields) where.push_back(layout->find(k));
    }
    return where;
  };
  // A numeric field's value; NaN for text and for null (a non-finite number is null in JSON).
  auto number_at = [](const storage::StoredSample& s, int f) {
    if (f < 0 || s.type(f) != storage::FieldType::kNumber || !std::isfinite(s.number(f)))
      return std::numeric_limits<double>::quiet_NaN();
    return s.number(f);
  };
  auto pick = [&](const storage::StoredSample& s) {
    json o = json::object();
    const auto& at = fields_of(s);
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (at[i] >= 0) o[fields[i]] = s.value(at[i]);
    return o;
  };

  const std::string accept(req[http::field::accept]);
  if (accept.find("text/csv") != std::string::npos) {
    std::string out;
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    out += '\n';
    for (const auto& smp : store_.samples(id, from_s, to_s, -1, -1)) {
      const auto& at = fields_of(smp);
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i) out += ',';
        const int f = at[i];
        if (f < 0) continue;
        if (smp.type(f) == storage::FieldType::kNumber) {
          if (std::isfinite(smp.number(f))) out += format_number(smp.number(f));
        } else if (smp.type(f) == storage::FieldType::kText) {
          out += smp.text(f);
        } else if (const json v = smp.value(f); !v.is_null()) {  // a v1 archive's other value
          out += v.is_number()   ? format_number(v.get<double>())
                 : v.is_string() ? v.get<std::string>()
                                 : v.dump();
        }
      }
      out += '\n';
    }
    Response r{http::status::ok, 11};
    r.set(http::field::content_type, "text/csv; charset=utf-8");
    r.set(http::field::content_disposition,
          "attachment; filename=\"lass-run-" + std::to_string(id) + "-samples.csv\"");
    r.body() = std::move(out);
    return r;
  }

  if (t.query.count("count")) {
    // Equal-time buckets over the selected interval, min/max/mean of each numeric key.
    const int n = query_int(t, "count", 100, 1, kMaxBuckets);
    const auto rows = store_.samples(id, from_s, to_s, -1, -1);
    json buckets = json::array();
    if (!rows.empty()) {
      const double t0 = rows.front().t_s, t1 = rows.back().t_s;
      const double width = t1 > t0 ? (t1 - t0) / n : 1.0;
      struct Acc {
        std::map<std::string, double> min, max, sum;
        int count = 0;
      };
      std::vector<Acc> acc(static_cast<std::size_t>(n));
      for (const auto& row : rows) {
        const auto& at = fields_of(row);
        auto b = static_cast<std::size_t>(
            std::clamp(static_cast<int>(std::floor((row.t_s - t0) / width)), 0, n - 1));
        Acc& a = acc[b];
        ++a.count;
        for (std::size_t i = 0; i < fields.size(); ++i) {
          const double v = number_at(row, at[i]);
          if (std::isnan(v)) continue;
          const std::string& k = fields[i];
          if (!a.min.count(k)) {
            a.min[k] = a.max[k] = v;
            a.sum[k] = 0;
          }
          a.min[k] = std::min(a.min[k], v);
          a.max[k] = std::max(a.max[k], v);
          a.sum[k] += v;
        }
      }
      for (int i = 0; i < n; ++i) {
        const Acc& a = acc[static_cast<std::size_t>(i)];
        json mn = json::object(), mx = json::object(), mean = json::object();
        for (const auto& [k, v] : a.min) {
          mn[k] = v;
          mx[k] = a.max.at(k);
          mean[k] = a.sum.at(k) / a.count;
        }
        buckets.push_back({{"t_from_s", t0 + i * width},
                           {"t_to_s", t0 + (i + 1) * width},
                           {"count", a.count},
                           {"min", mn},
                           {"max", mx},
                           {"mean", mean}});
      }
    }
    return json_response(http::status::ok, {{"buckets", buckets}});
  }

  const int limit = query_int(t, "limit", kDefaultSampleLimit, 1, kMaxSampleLimit);
  const std::int64_t after = read_cursor(t, "after") - 1;  // cursor n: seq >= n
  const auto rows = store_.samples(id, from_s, to_s, after, limit + 1);
  json samples = json::array();
  json next = nullptr;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<int>(i) == limit) {
      next = make_cursor("after", rows[i].seq);
      break;
    }
    samples.push_back(pick(rows[i]));
  }
  return json_response(http::status::ok, {{"samples", samples}, {"next", next}});
}

Response Routes::static_file(const Request& req) {
  if (req.method() != http::verb::get && req.method() != http::verb::head)
    throw HttpError{http::status::method_not_allowed, "Method not allowed",
                    "static files are GET only", nullptr, "GET, HEAD"};
  const Target t = parse_target(req.target());
  // No segment may climb, hide or smuggle a separator; the resolved file must stay in the root.
  for (const auto& seg : t.segments)
    if (seg == ".." || seg == "." || seg.find('/') != std::string::npos ||
        seg.find('\\') != std::string::npos || seg.find('\0') != std::string::npos ||
        seg.front() == '.')
      not_found("no such file");
  if (options_.web_root.empty()) not_found("no such file");
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(options_.web_root, ec);
  fs::path p = root;
  for (const auto& seg : t.segments) p /= seg;
  if (t.segments.empty()) p /= "index.html";
  p = fs::weakly_canonical(p, ec);
  // The dashboard is a single page: a client-side route (/runs/42, /archive) has no dot in its
  // last segment and no file of that name, so it gets index.html and the page routes itself.
  // Asset names (app.js) keep their 404.
  if (!ec && !t.segments.empty() && t.segments.back().find('.') == std::string::npos &&
      !fs::exists(p, ec))
    p = root / "index.html";
  const auto rel = p.lexically_relative(root);
  if (ec || rel.empty() || *rel.begin() == ".." || !fs::is_regular_file(p, ec))
    not_found("no such file");
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  Response r{http::status::ok, 11};
  r.set(http::field::content_type, content_type_of(p));
  r.body() = ss.str();
  return r;
}

}  // namespace lass::server
