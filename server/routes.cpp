#include "server/routes.h"

#include <spdlog/spdlog.h>
#include <algorithm>

#include "api/request_json.h"
#include "api/scenario_json.h"

namespace lass::server {

using nlohmann::json;

Routes::Routes(storage::Store& store, Hub& hub, RunManager& runs, const ServerOptions& options)
    : store_(store),
      hub_(hub),
      runs_(runs),
      options_(options),
      loopback_(is_loopback_host(options.host)),
      batches_(store, static_cast<unsigned>(std::max(1, static_cast<int>(runs.workers())))) {
  add_meta_routes();
  add_run_routes();
  add_sample_routes();
  add_sweep_routes();
  add_study_routes();
}

namespace {

// The routed paths: /api/... and /metrics; any other path is a dashboard file.
bool routed(const Target& t) {
  return !t.segments.empty() &&
         (t.segments[0] == "api" || (t.segments.size() == 1 && t.segments[0] == "metrics"));
}

}  // namespace

std::string Routes::route_label(std::string_view target) const {
  const auto t = parse_target(target);
  if (!t) return "unmatched";
  if (!routed(*t)) return "static";
  const std::string* pattern = router_.pattern(*t);
  return pattern ? *pattern : "unmatched";
}

std::optional<std::int64_t> Routes::telemetry_target(const std::string& target) {
  const auto t = parse_target(target);
  if (t && t->segments.size() == 4 && t->segments[0] == "api" && t->segments[1] == "runs" &&
      t->segments[3] == "telemetry")
    return parse_id(t->segments[2]);
  return std::nullopt;
}

bool Routes::refused(const Request& req) const {
  return refusal(req, {loopback_, options_.port, options_.token}).has_value();
}

Exec Routes::exec_of(const Request& req) const {
  const auto t = parse_target(req.target());
  if (!t || !routed(*t)) return Exec::kBlockingPool;  // files
  try {
    std::vector<std::string> params;
    return router_.match(req.method(), *t, params).exec;
  } catch (const HttpError&) {
    return Exec::kIoThread;  // a 404/405 is answered at once
  }
}

Response Routes::handle(const Request& req, const std::string& client) const {
  Response res;
  try {
    res = route(req, client);
  } catch (const HttpError& e) {
    res = problem(e.status, e.title, e.detail, e.errors);
    if (!e.allow.empty()) res.set(http::field::allow, e.allow);
  } catch (const api::ValidationError& e) {  // a request body that is not a JSON object
    res = problem(http::status::unprocessable_entity, "Invalid request body",
                  std::to_string(e.errors().size()) + " invalid field(s)",
                  problem_errors(e.errors()));
  } catch (const storage::WriteFailed& e) {  // read-only, full disk: nothing was stored
    spdlog::error("{} {}: archive write failed: {}", std::string_view(req.method_string()),
                  std::string_view(req.target()), e.what());
    res = problem(http::status::service_unavailable, "Archive unavailable",
                  std::string(e.what()) + "; nothing was stored, retry later");
    res.set(http::field::retry_after, "10");
  } catch (const storage::StorageError& e) {  // a read failed; no SQLite message leaves
    spdlog::error("{} {}: archive read failed: {}", std::string_view(req.method_string()),
                  std::string_view(req.target()), e.what());
    res = problem(http::status::service_unavailable, "Archive unavailable",
                  "the archive cannot be read; retry later");
    res.set(http::field::retry_after, "10");
  } catch (const std::exception& e) {
    // No internals (messages, paths) leave the server; the log has them.
    spdlog::error("{} {}: {}", std::string_view(req.method_string()),
                  std::string_view(req.target()), e.what());
    res = problem(http::status::internal_server_error, "Internal server error",
                  "the request could not be completed");
  }
  res.version(req.version());
  res.set(http::field::server, "lass");
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  if (req.method() == http::verb::head) {
    // The GET's length: its body's, or the one a handler counted without making the body.
    const auto n = res.body().size();
    res.body().clear();
    if (!res.has_content_length()) res.content_length(n);
  } else {
    res.prepare_payload();
  }
  return res;
}

Response Routes::route(const Request& req, const std::string& client) const {
  if (auto refused = refusal(req, {loopback_, options_.port, options_.token}))
    return std::move(*refused);
  const auto t = parse_target(req.target());
  if (!t) bad_request("the request target is not a valid origin-form URL (RFC 9112 3.2.1)");
  if (!routed(*t)) return static_file(req, *t);

  std::vector<std::string> params;
  const Route& r = router_.match(req.method(), *t, params);
  if (auto refused = type_refusal(req)) return std::move(*refused);
  return r.handler(Call{req, *t, params, client});
}

// The service reads no files named by a client: a scenario's `vehicle_file` would let a request
// probe the server's file system (the parse error quotes what it read) or block a thread on a
// FIFO. Over HTTP the built-in data set is flown; `lass run` reads vehicle files.
bool no_vehicle_file(const json& scenario, std::vector<api::FieldError>& errors) {
  if (!scenario.is_object() || !scenario.contains("vehicle_file") ||
      (scenario["vehicle_file"].is_string() &&
       scenario["vehicle_file"].get_ref<const std::string&>().empty()))
    return true;
  errors.push_back({"/scenario/vehicle_file",
                    "must be empty over HTTP: the service flies the built-in vehicle data set "
                    "(vehicle files are read by the command line, lass run)"});
  return false;
}

std::optional<api::LoadedScenario> request_scenario(api::JsonReader& body,
                                                    std::vector<api::FieldError>& errors) {
  const json scenario = api::read_scenario(body);
  if (!no_vehicle_file(scenario, errors)) return std::nullopt;
  try {
    return api::scenario_from_json(scenario, "scenario");
  } catch (const api::ValidationError& e) {
    for (const auto& fe : e.errors()) errors.push_back({"/scenario" + fe.path, fe.message});
  }
  return std::nullopt;
}

json problem_errors(const std::vector<api::FieldError>& errors) {
  json out = json::array();
  for (const auto& e : errors) out.push_back({{"path", e.path}, {"message", e.message}});
  return out;
}

}  // namespace lass::server
