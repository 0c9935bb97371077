#pragma once
// The HTTP API of `lass serve` (docs/api.md, api/openapi.json): the route table and its
// handlers, in files by resource (meta_routes, run_routes, sample_routes, sweep_routes,
// study_routes, static_files). Every error is application/problem+json (RFC 9457). Transport-free:
// a request in, a response out; the Asio sessions ask exec_of() where a request may run.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "api/json_reader.h"
#include "server/batch_runner.h"
#include "server/http_util.h"
#include "server/hub.h"
#include "server/request_guard.h"
#include "server/router.h"
#include "server/run_manager.h"
#include "storage/store.h"

namespace lass::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;  // serve() sets the bound one (--port 0) before it accepts
  std::string db = "./lass.db";
  int workers = 0;  // 0: hardware threads
  std::size_t max_queue = 64;
  int client_runs = 0;   // runs one client may have running at once; 0: workers - 1, at least 1
  std::string token;     // empty: no authentication (--token, --token-file, LASS_TOKEN)
  std::string web_root;  // static files of the dashboard
  std::size_t ws_max_lag = 4096;  // frames a WebSocket client may fall behind before 1013
  int idle_timeout_s = 30;
  std::size_t max_connections = 512;  // open connections (WebSockets included); beyond: 503
  std::size_t max_websockets = 256;   // telemetry WebSockets; beyond: 503 to the upgrade
  std::string log_level = "info";     // spdlog level: trace, debug, info, warn, error, off
  FaultInjection faults;              // tests only: the hidden --inject-fault option
};

// The embedded OpenAPI document (api/openapi.json).
const std::string& openapi_document();

class Routes {
 public:
  Routes(storage::Store& store, Hub& hub, RunManager& runs, const ServerOptions& options);

  // Any request to a response; no exception leaves it. `client`: the remote address.
  Response handle(const Request& req, const std::string& client = {}) const;
  // Whether handle(req) refuses it before routing (request_guard.h: Host, Origin, token, type).
  bool refused(const Request& req) const;
  // A request answered in chunks (GET /api/runs/{id}/samples as CSV), on the blocking pool;
  // nullopt: handle() answers it (any error, too).
  std::optional<StreamedResponse> stream(const Request& req) const;
  // Where handle(req) may run (Router's Exec); a request that fails early runs anywhere.
  Exec exec_of(const Request& req) const;
  // The route label of a request's metrics (server/metrics.h): its route's pattern
  // ("/api/runs/{id}"), "static" for the dashboard's files, "unmatched" for anything else.
  std::string route_label(std::string_view target) const;
  // Run id of a /api/runs/{id}/telemetry target (nullopt otherwise).
  static std::optional<std::int64_t> telemetry_target(const std::string& target);
  // The run document of GET /api/runs/{id}.
  nlohmann::json run_document(const storage::RunRecord& r, bool full = true) const;
  // At shutdown: stops the running sweep or study (stored interrupted) and their worker.
  void stop_sweeps() { batches_.stop(); }

 private:
  // A route's handler: the member `f` of this Routes.
  Handler to(Response (Routes::*f)(const Call&)) {
    return [this, f](const Call& c) { return (this->*f)(c); };
  }
  Response route(const Request& req, const std::string& client) const;
  void add_meta_routes();
  Response metrics_response() const;  // GET /metrics (meta_routes.cpp)
  void add_run_routes();
  void add_sample_routes();
  void add_sweep_routes();
  void add_study_routes();
  Response static_file(const Request& req, const Target& t) const;

  // run_routes.cpp
  Response post_run(const Call& c);
  Response list_runs(const Call& c);
  Response get_run(const Call& c);
  Response delete_run(const Call& c);
  Response get_events(const Call& c);
  Response cancel_run(const Call& c);
  Response abort_run(const Call& c);  // abort_routes.cpp
  Response telemetry_without_upgrade(const Call& c);
  Response run_document_response(const storage::RunRecord& r);
  storage::RunRecord existing_run(const std::string& id_segment);
  // sample_routes.cpp
  Response get_samples(const Call& c);
  // sweep_routes.cpp
  Response post_sweep(const Call& c);
  Response get_sweep(const Call& c);
  Response cancel_sweep(const Call& c);
  Response sweep_response(std::int64_t id, http::status status);
  // study_routes.cpp
  Response post_study(const Call& c);
  Response list_studies(const Call& c);
  Response get_study(const Call& c);
  Response cancel_study(const Call& c);
  Response get_study_case(const Call& c);
  Response get_study_rows(const Call& c);
  // study_import_routes.cpp
  void add_study_import_routes();
  Response import_study(const Call& c);
  Response begin_import(const Call& c);
  Response import_rows(const Call& c);
  Response complete_import(const Call& c);
  storage::SweepRecord existing_study(const std::string& id_segment);
  nlohmann::json partial_study_document(const storage::SweepRecord& rec);

  struct CachedDocument {
    storage::RunRecord record;  // the row it was made from
    std::shared_ptr<const std::string> body;
  };

  storage::Store& store_;
  Hub& hub_;
  RunManager& runs_;
  const ServerOptions& options_;
  bool loopback_;  // bound to a loopback address (request_guard.h)
  Router router_;
  std::mutex idempotency_mutex_;
  std::mutex
      import_mutex_;  // one part of an import in parts at a time (its end read, then written)
  std::mutex doc_cache_mutex_;
  std::map<std::int64_t, CachedDocument> doc_cache_;  // run id -> its last document
  BatchRunner batches_;                               // sweeps and studies
};

// The scenario of a request body (`scenario`: an object or a built-in's name) validated, its
// errors appended under /scenario; nullopt when invalid. Over HTTP no vehicle file is read.
std::optional<api::LoadedScenario> request_scenario(api::JsonReader& body,
                                                    std::vector<api::FieldError>& errors);
// False, with an error at /scenario/vehicle_file, when a request's scenario names a vehicle file
// (the service reads no files named by a client).
bool no_vehicle_file(const nlohmann::json& scenario, std::vector<api::FieldError>& errors);
// A study's resource (GET /api/studies/{id}; `full`: with its request and document).
nlohmann::json study_document(const storage::SweepRecord& r, bool full);
// Whether a study was imported in parts (POST /api/studies/imports): its rows are in the row
// storage, its document has none.
bool imported_in_parts(const storage::SweepRecord& rec);
// FieldErrors as the [{path, message}] of a problem document.
nlohmann::json problem_errors(const std::vector<api::FieldError>& errors);

}  // namespace lass::server
