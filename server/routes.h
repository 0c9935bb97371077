#pragma once
// The HTTP API of `lass serve` (docs/api.md, api/openapi.json): routing, validation, the run
// documents and every error as application/problem+json (RFC 9457). Transport-free: a request
// in, a response out, so the Asio sessions stay small.

#include <boost/beast/http.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "server/hub.h"
#include "server/run_manager.h"
#include "server/sweep_runner.h"
#include "storage/store.h"

namespace lass::server {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;
  std::string db = "./lass.db";
  int workers = 0;  // 0: hardware threads
  std::size_t max_queue = 64;
  std::string token;              // empty: no authentication
  std::string web_root;           // static files of the dashboard
  std::size_t ws_max_lag = 4096;  // frames a WebSocket client may fall behind before 1013
  int idle_timeout_s = 30;
  FaultInjection faults;  // tests only: the hidden --inject-fault option
};

// A problem+json response; `errors` is [{path, message}] for validation problems.
Response problem(http::status status, const std::string& title, const std::string& detail,
                 const nlohmann::json& errors = nullptr);

// The embedded OpenAPI document (api/openapi.json).
const std::string& openapi_document();

class Routes {
 public:
  Routes(storage::Store& store, Hub& hub, RunManager& runs, const ServerOptions& options);

  Response handle(const Request& req);
  // Run id of a /api/runs/{id}/telemetry target (nullopt otherwise).
  static std::optional<std::int64_t> telemetry_target(const std::string& target);
  // The run document of GET /api/runs/{id}.
  nlohmann::json run_document(const storage::RunRecord& r, bool full = true) const;
  // At shutdown: stops the running sweep (stored interrupted) and the sweep worker.
  void stop_sweeps() { sweeps_.stop(); }

 private:
  Response route(const Request& req);
  Response post_run(const Request& req);
  Response list_runs(const Request& req);
  Response get_samples(const Request& req, std::int64_t id);
  Response static_file(const Request& req);
  Response post_sweep(const Request& req);
  Response get_sweep(std::int64_t id);
  Response run_document_response(const storage::RunRecord& r);

  struct CachedDocument {
    storage::RunRecord record;  // the row it was made from
    std::shared_ptr<const std::string> body;
  };

  storage::Store& store_;
  Hub& hub_;
  RunManager& runs_;
  const ServerOptions& options_;
  std::mutex idempotency_mutex_;
  std::mutex doc_cache_mutex_;
  std::map<std::int64_t, CachedDocument> doc_cache_;  // run id -> its last document
  SweepRunner sweeps_;
};

}  // namespace lass::server
