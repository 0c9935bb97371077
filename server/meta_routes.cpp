// The service's own resources: health, the metrics, the OpenAPI document, the telemetry
// dictionary and the built-in scenarios. All cheap and storage-free: they answer on the I/O
// threads, so health and metrics stay prompt while the blocking pool is busy.
#include <algorithm>

#include "api/powered_flight_cache.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/telemetry.h"
#include "server/metrics.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

void Routes::add_meta_routes() {
  const auto io = Exec::kIoThread;
  router_.add(
      http::verb::get, "/api/health",
      [this](const Call&) {
        const auto& cache = api::powered_flight_cache();
        return json_response(http::status::ok, {{"status", runs_.stopping() ? "stopping" : "ok"},
                                                {"version", api::code_version()},
                                                {"workers", runs_.workers()},
                                                {"running", runs_.running()},
                                                {"queued", runs_.queued()},
                                                {"powered_flight_cache",
                                                 {{"hits", cache.hits()},
                                                  {"misses", cache.flights()},
                                                  {"size", cache.size()},
                                                  {"capacity", cache.capacity()}}}});
      },
      io);
  router_.add(
      http::verb::get, "/metrics", [this](const Call&) { return metrics_response(); }, io);
  router_.add(
      http::verb::get, "/api/openapi.json",
      [](const Call&) {
        Response r{http::status::ok, 11};
        r.set(http::field::content_type, "application/json");
        r.body() = openapi_document();
        return r;
      },
      io);
  router_.add(
      http::verb::get, "/api/parameters",
      [](const Call&) {
        return json_response(http::status::ok, {{"parameters", api::telemetry_dictionary_json()}});
      },
      io);
  router_.add(
      http::verb::get, "/api/scenarios",
      [](const Call&) {
        json list = json::array();
        for (const auto& n : api::builtin_scenario_names())
          list.push_back({{"name", n}, {"href", "/api/scenarios/" + n}});
        return json_response(http::status::ok, {{"scenarios", list}});
      },
      io);
  router_.add(
      http::verb::get, "/api/scenarios/{name}",
      [](const Call& c) {
        const auto names = api::builtin_scenario_names();
        const std::string& name = c.params[0];
        if (std::find(names.begin(), names.end(), name) == names.end())
          not_found("no built-in scenario named \"" + name + "\"");
        return json_response(http::status::ok, api::builtin_scenario(name));
      },
      io);
}

// The gauges of state are read now; the counters moved with the work (server/metrics.h).
Response Routes::metrics_response() const {
  auto& m = metrics::service();
  m.runs_running.set(runs_.running());
  m.runs_queued.set(runs_.queued());
  m.runs_queue_limit.set(static_cast<double>(options_.max_queue));
  m.workers.set(runs_.workers());
  m.storage_queue_depth.set(static_cast<double>(store_.queued()));
  Response r{http::status::ok, 11};
  r.set(http::field::content_type, "text/plain; version=0.0.4; charset=utf-8");
  r.body() = m.render();
  return r;
}

}  // namespace lass::server
