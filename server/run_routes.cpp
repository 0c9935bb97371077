// /api/runs: submit (POST), list, one run's document, delete, events, cancel, and the telemetry
// WebSocket's plain-HTTP answer (426). Samples are in sample_routes.cpp, the interactive abort in
// abort_routes.cpp.
#include <set>

#include "api/request_json.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

namespace {

constexpr int kDefaultRunLimit = 50, kMaxRunLimit = 500;

const std::set<std::string> kStatuses = {"queued", "running",   "completed",
                                         "failed", "cancelled", "interrupted"};

json nullable(const std::string& s) {
  return s.empty() ? json(nullptr) : json(s);
}

// The scenario's `name` (nominal, abort-launch-site, ...) for listings and archive filters.
std::string scenario_name(const std::string& scenario_json) {
  const json s = json::parse(scenario_json, nullptr, false);
  return s.is_object() && s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>()
                                                                      : "";
}

Response created(const json& doc, std::int64_t id) {
  Response r = json_response(http::status::created, doc);
  r.set(http::field::location, "/api/runs/" + std::to_string(id));
  return r;
}

}  // namespace

void Routes::add_run_routes() {
  router_.add(http::verb::get, "/api/runs", to(&Routes::list_runs));
  router_.add(http::verb::post, "/api/runs", to(&Routes::post_run));
  router_.add(http::verb::get, "/api/runs/{id}", to(&Routes::get_run));
  router_.add(http::verb::delete_, "/api/runs/{id}", to(&Routes::delete_run));
  router_.add(http::verb::get, "/api/runs/{id}/events", to(&Routes::get_events));
  router_.add(http::verb::post, "/api/runs/{id}/cancel", to(&Routes::cancel_run));
  router_.add(http::verb::post, "/api/runs/{id}/abort", to(&Routes::abort_run));
  router_.add(http::verb::get, "/api/runs/{id}/telemetry", to(&Routes::telemetry_without_upgrade));
}

json Routes::run_document(const storage::RunRecord& r, bool full) const {
  const std::string self = "/api/runs/" + std::to_string(r.id);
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
               {{"self", self},
                {"samples", self + "/samples"},
                {"events", self + "/events"},
                {"telemetry", self + "/telemetry"}}}};
  if (full) {
    doc["scenario"] = json::parse(r.scenario_json, nullptr, false);
    doc["result"] =
        r.result_json.empty() ? json(nullptr) : json::parse(r.result_json, nullptr, false);
  }
  return doc;
}

// The stored run of a `{id}` segment, or a 404.
storage::RunRecord Routes::existing_run(const std::string& id_segment) {
  const auto id = parse_id(id_segment);
  if (!id) not_found("no such run");
  auto rec = store_.run(*id);
  if (!rec) not_found("no run " + id_segment);
  return *rec;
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

// POST /api/runs {scenario, realtime_factor, label}: validated in full (an abort scenario flies
// its launch to check the abort), stored queued, 201 with its Location.
Response Routes::post_run(const Call& c) {
  const json doc = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  api::JsonReader body(doc, "", errors);
  const double rf = api::read_realtime_factor(body);
  const std::string label = api::read_label(body);
  auto loaded = request_scenario(body, errors);
  body.finish();
  if (!errors.empty())
    throw HttpError{http::status::unprocessable_entity, "Invalid run request",
                    std::to_string(errors.size()) + " invalid field(s)", problem_errors(errors)};

  const std::string key(c.req["Idempotency-Key"]);
  const std::string body_hash = api::fnv1a_hex(doc.dump());
  std::lock_guard lock(idempotency_mutex_);
  if (!key.empty()) {
    if (auto prior = store_.idempotency(key)) {
      if (prior->second != body_hash)
        throw HttpError{http::status::unprocessable_entity, "Idempotency-Key reused",
                        "this Idempotency-Key was used with a different body"};
      if (auto rec = store_.run(prior->first)) return created(run_document(*rec), rec->id);
    }
  }
  const auto id = runs_.submit({std::move(*loaded), rf, label, key, body_hash, c.client});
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
  return created(run_document(*rec), *id);
}

Response Routes::list_runs(const Call& c) {
  const Target& t = c.target;
  only_query(t, {"status", "label", "limit", "cursor"});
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

Response Routes::get_run(const Call& c) {
  return run_document_response(existing_run(c.params[0]));
}

Response Routes::delete_run(const Call& c) {
  const auto rec = existing_run(c.params[0]);
  if (runs_.active(rec.id))
    throw HttpError{http::status::conflict, "Conflict",
                    "run " + c.params[0] + " is " + rec.status + "; cancel it first"};
  store_.delete_run(rec.id);
  return Response{http::status::no_content, 11};
}

Response Routes::get_events(const Call& c) {
  const auto rec = existing_run(c.params[0]);
  json events = json::array();
  for (const auto& row : store_.events(rec.id)) events.push_back(json::parse(row.data));
  return json_response(http::status::ok, {{"events", events}});
}

Response Routes::cancel_run(const Call& c) {
  const auto rec = existing_run(c.params[0]);
  if (runs_.cancel(rec.id) != RunManager::Cancel::kCancelled)
    throw HttpError{http::status::conflict, "Conflict",
                    "run " + c.params[0] + " is " + rec.status + " and cannot be cancelled"};
  store_.flush();
  return json_response(http::status::accepted, run_document(*store_.run(rec.id)));
}

Response Routes::telemetry_without_upgrade(const Call& c) {
  existing_run(c.params[0]);
  Response r = problem(http::status::upgrade_required, "Upgrade required",
                       "this endpoint is a WebSocket (Upgrade: websocket)");
  r.set(http::field::upgrade, "websocket");
  return r;
}

}  // namespace lass::server
