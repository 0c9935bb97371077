// POST /api/runs/{id}/abort: an abort commanded now in a running run, as Mission Control calls
// one (docs/api.md, "Interactive abort"). The block flown is the run scenario's abort block with
// the request's mode, failure and site; the run's worker commands it between two major cycles
// and answers, so a 202 means the core accepted it.
#include "api/request_json.h"
#include "api/result_strings.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

namespace {

// How long a request waits for the worker (a major cycle, or a wake-up of a paced run's wait,
// is milliseconds; a determinator's evaluation a fraction of a second).
constexpr auto kWorkerAnswerWait = std::chrono::seconds(10);

struct AbortRequest {
  AbortMode mode = AbortMode::kAuto;
  AbortFailure failure = AbortFailure::kBoosterShutdown;
  std::optional<std::string> site_name;
};

AbortRequest read_abort_request(api::JsonReader& body) {
  AbortRequest r;
  r.mode = api::abort_mode_from_string(
      body.one_of("mode", {"auto", "launch_site", "downrange", "orbit"}));
  if (body.has("failure"))
    r.failure =
        body.one_of("failure", {"booster_shutdown", "orbiter_engine_out"}) == "orbiter_engine_out"
            ? AbortFailure::kOrbiterEngineOut
            : AbortFailure::kBoosterShutdown;
  if (body.has("site_name")) r.site_name = body.string("site_name");
  return r;
}

// The run's abort block with the request's mode, failure and site; errors at /site_name.
AbortConfig abort_to_fly(const AbortConfig& block, const AbortRequest& r,
                         std::vector<api::FieldError>& errors) {
  AbortConfig a = block;
  a.mode = r.mode;
  a.failure = r.failure;
  if (!r.site_name) return a;  // a fixed-mode abort flies the scenario's landing_site
  if (r.mode != AbortMode::kLaunchSite && r.mode != AbortMode::kDownrange) {
    errors.push_back({"/site_name", api::short_value(*r.site_name) +
                                        ": only with mode launch_site or downrange (mode " +
                                        api::to_string(r.mode) + " chooses its own)"});
    return a;
  }
  for (const AbortSite& s : block.sites)
    if (s.name == *r.site_name) {
      a.site_name = s.name;
      a.site_lat_rad = s.lat_deg * kDegToRad;
      a.site_lon_rad = s.lon_deg * kDegToRad;
      return a;
    }
  std::string names;
  for (const AbortSite& s : block.sites) names += (names.empty() ? "" : ", ") + s.name;
  errors.push_back({"/site_name", api::short_value(*r.site_name) +
                                      ": must be the exact name of one of the run's candidate "
                                      "sites (its scenario's abort/sites): " +
                                      names});
  return a;
}

}  // namespace

Response Routes::abort_run(const Call& c) {
  const auto rec = existing_run(c.params[0]);
  const json doc = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  api::JsonReader body(doc, "", errors);
  const AbortRequest request = read_abort_request(body);
  body.finish();
  auto invalid = [&] {
    return HttpError{http::status::unprocessable_entity, "Invalid abort request",
                     std::to_string(errors.size()) + " invalid field(s)", problem_errors(errors)};
  };
  if (!errors.empty()) throw invalid();

  const std::string run = "run " + c.params[0];
  auto conflict = [&](const std::string& detail) {
    return HttpError{http::status::conflict, "Conflict", detail};
  };
  const auto block = runs_.abort_block(rec.id);
  if (!block)
    throw conflict(run + " is " + rec.status +
                   ": only a run flying in this server takes an abort command");
  const AbortConfig abort = abort_to_fly(*block, request, errors);
  if (!errors.empty()) throw invalid();

  const auto reply = runs_.command_abort(rec.id, abort, kWorkerAnswerWait);
  switch (reply.status) {
    case RunManager::Abort::kAccepted:
      break;
    case RunManager::Abort::kRefused:
      throw conflict(reply.reason);
    case RunManager::Abort::kNotRunning:
      throw conflict(run + " is queued: an abort is commanded during its flight");
    case RunManager::Abort::kNotActive:
      throw conflict(run + " has ended: only a run flying in this server takes an abort command");
    case RunManager::Abort::kNoAnswer: {
      Response r = problem(http::status::service_unavailable, "Service unavailable",
                           "the run's worker did not answer in time; nothing was commanded");
      r.set(http::field::retry_after, "1");
      return r;
    }
  }
  const bool to_site = abort.mode == AbortMode::kLaunchSite || abort.mode == AbortMode::kDownrange;
  return json_response(http::status::accepted,
                       {{"run_id", rec.id},
                        {"accepted", true},
                        {"mode", api::to_string(abort.mode)},
                        {"failure", api::to_string(abort.failure)},
                        {"site_name", to_site ? json(abort.site_name) : json(nullptr)},
                        {"t_s", reply.t_s}});
}

}  // namespace lass::server
