// /api/studies: Monte Carlo studies (api/montecarlo.h) flown in the background by the runner of
// the sweeps and stored beside them (kind "study"): submit, import a document made elsewhere
// (`lass montecarlo --mpi` on a cluster), list, one study's document, cancel, and any case as a
// flyable scenario (the dashboard's "fly this case").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "api/errors.h"
#include "api/limits.h"
#include "api/montecarlo.h"
#include "api/request_json.h"
#include "api/result_json.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

namespace {

constexpr int kDefaultStudyLimit = 50, kMaxStudyLimit = 500;
// Rows of a page of GET /api/studies/{id}/rows (a row of nominal-dispersed is ~3 KB: 6 MB).
constexpr int kDefaultRowsLimit = 500, kMaxRowsLimit = 2000;

json nullable(const std::string& s) {
  return s.empty() ? json(nullptr) : json(s);
}

// Shortest text that reads back as the same double.
std::string exact(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// The study of a POST /api/studies body {scenario, abort_times?: {from_s, to_s, step_s}, cases?,
// seed?, label?}, read as `lass montecarlo` reads its file and options; errors are appended
// with the body's paths. Also rebuilds a stored study from its request.
std::optional<api::MonteCarloStudy> read_study(const json& doc,
                                               std::vector<api::FieldError>& errors,
                                               std::string* label = nullptr) {
  api::JsonReader body(doc, "", errors);
  api::StudyOverrides overrides;
  if (body.has("cases")) {
    const std::size_t before = errors.size();
    const double n = body.in_range("cases", 1, api::kWorkLimits.study_flights);
    if (errors.size() == before) {  // a number within the range: also whole
      if (n != std::floor(n))
        body.fail("cases", exact(n) + ": a whole number of cases");
      else
        overrides.cases = static_cast<std::size_t>(n);
    }
  }
  if (body.has("seed")) {
    const json& seed = body.raw("seed");
    if (!seed.is_number_unsigned())
      body.fail("seed", api::short_value(seed) + ": a non-negative integer");
    else
      overrides.seed = seed.get<std::uint64_t>();
  }
  if (body.has("abort_times")) {
    api::JsonReader times = body.object("abort_times");
    const double from_s = times.number("from_s"), to_s = times.number("to_s");
    const double step_s = times.number_or("step_s", 5);
    times.finish();
    overrides.abort_times = exact(from_s) + ":" + exact(to_s) + ":" + exact(step_s);
  }
  const std::string l = api::read_label(body);
  if (label) *label = l;
  const json scenario = api::read_scenario(body);
  body.finish();
  if (!no_vehicle_file(scenario, errors) || !errors.empty()) return std::nullopt;
  try {
    api::MonteCarloStudy study = api::study_from_json(scenario, "scenario", overrides);
    const std::size_t cases = study.base.dispersions.cases;
    const double flights = static_cast<double>(cases) * static_cast<double>(std::max<std::size_t>(
                                                            1, study.abort_times_s.size()));
    if (flights > api::kWorkLimits.study_flights) {
      errors.push_back(
          {"/cases", std::to_string(cases) + " cases x " +
                         std::to_string(study.abort_times_s.size()) + " abort times = " +
                         std::to_string(static_cast<std::size_t>(flights)) + " flights: at most " +
                         std::to_string(static_cast<std::size_t>(api::kWorkLimits.study_flights)) +
                         " per study"});
      return std::nullopt;
    }
    return study;
  } catch (const api::ValidationError& e) {
    static const std::map<std::string, std::string> names = {
        {"--abort-times", "/abort_times"}, {"--cases", "/cases"}, {"--seed", "/seed"}};
    for (const auto& fe : e.errors())
      errors.push_back(
          {names.count(fe.path) ? names.at(fe.path) : "/scenario" + fe.path, fe.message});
  }
  return std::nullopt;
}

}  // namespace

void Routes::add_study_routes() {
  router_.add(http::verb::get, "/api/studies", to(&Routes::list_studies));
  router_.add(http::verb::post, "/api/studies", to(&Routes::post_study));
  add_study_import_routes();  // study_import_routes.cpp
  router_.add(http::verb::get, "/api/studies/{id}", to(&Routes::get_study));
  router_.add(http::verb::get, "/api/studies/{id}/rows", to(&Routes::get_study_rows));
  router_.add(http::verb::post, "/api/studies/{id}/cancel", to(&Routes::cancel_study));
  router_.add(http::verb::get, "/api/studies/{id}/cases/{k}/scenario", to(&Routes::get_study_case));
}

// A study's resource: its state, and with `full` its request and its `lass montecarlo`
// document (null until it has one; a study imported in parts: its header, no rows).
json study_document(const storage::SweepRecord& r, bool full) {
  const std::string self = "/api/studies/" + std::to_string(r.id);
  const json request = json::parse(r.request_json, nullptr, false);
  json doc{{"id", r.id},
           {"status", r.status},
           {"created_at", r.created_at},
           {"started_at", nullable(r.started_at)},
           {"finished_at", nullable(r.finished_at)},
           {"label", r.label},
           {"code_version", r.code_version},
           {"imported", request.is_object() && request.value("imported", false)},
           {"progress", {{"fraction", r.progress_fraction}}},
           {"error", nullable(r.error)},
           {"links", {{"self", self}, {"cancel", self + "/cancel"}, {"rows", self + "/rows"}}}};
  if (!full) return doc;
  doc["request"] = request;
  if (!r.result_json.empty())
    doc["document"] = json::parse(r.result_json, nullptr, false);
  else
    doc["document"] = nullptr;
  return doc;
}

storage::SweepRecord Routes::existing_study(const std::string& id_segment) {
  const auto id = parse_id(id_segment);
  if (!id) not_found("no such study");
  auto rec = store_.sweep(*id);
  if (!rec || rec->kind != "study") not_found("no study " + id_segment);
  return *rec;
}

// POST /api/studies: validated like `lass montecarlo`, stored, flown in the background; 202.
Response Routes::post_study(const Call& c) {
  const json doc = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  std::string label;
  auto study = read_study(doc, errors, &label);
  if (!study)
    throw HttpError{http::status::unprocessable_entity, "Invalid study request",
                    std::to_string(errors.size()) + " invalid field(s)", problem_errors(errors)};
  const std::int64_t id = store_.create_sweep(label, doc.dump(), api::code_version(), "study");
  auto work = [study = std::move(*study)](BatchRunner::Sink& sink) {
    api::MonteCarloControl control;
    control.stop = sink.stop;
    control.on_progress = [&](std::size_t done, std::size_t total) { sink.progress(done, total); };
    // Row k * (abort times, or 1) + j: the document's order, so that a crash leaves its first
    // cases readable (partial_study_document).
    const std::size_t per_case = std::max<std::size_t>(1, study.abort_times_s.size());
    control.on_case = [&](std::size_t k, const std::vector<api::MonteCarloRow>& rows) {
      for (std::size_t j = 0; j < rows.size(); ++j)
        sink.row(static_cast<std::int64_t>(k * per_case + j),
                 api::montecarlo_row_to_json(study, rows[j]).dump());
    };
    const api::MonteCarloResult r = api::run_montecarlo(study, sink.jobs, control);
    return BatchRunner::Flown{api::montecarlo_to_json(study, r).dump(), r.cases_done,
                              study.base.dispersions.cases, r.complete};
  };
  if (!batches_.submit({id, "study", std::move(work)})) {
    store_.update_sweep(id, "failed", 0.0, "", "the queue of sweeps and studies was full");
    Response r = problem(http::status::service_unavailable, "Service unavailable",
                         "the queue of sweeps and studies is full; retry later");
    r.set(http::field::retry_after, "10");
    return r;
  }
  store_.flush();
  json body = study_document(*store_.sweep(id), false);
  body["status"] = "queued";  // as accepted, whatever the runner has done since
  body["started_at"] = nullptr;
  body["progress"]["fraction"] = 0.0;
  Response r = json_response(http::status::accepted, body);
  r.set(http::field::location, "/api/studies/" + std::to_string(id));
  return r;
}

Response Routes::list_studies(const Call& c) {
  const Target& t = c.target;
  only_query(t, {"limit", "cursor"});
  storage::SweepQuery q;
  q.kind = "study";
  const int limit = query_int(t, "limit", kDefaultStudyLimit, 1, kMaxStudyLimit);
  q.limit = limit + 1;
  q.before_id = read_cursor(t, "before");
  auto recs = store_.sweeps(q);
  json next = nullptr;
  if (static_cast<int>(recs.size()) > limit) {
    recs.resize(static_cast<std::size_t>(limit));
    next = make_cursor("before", recs.back().id);
  }
  json list = json::array();
  for (const auto& r : recs) list.push_back(study_document(r, false));
  return json_response(http::status::ok, {{"studies", list}, {"next", next}});
}

// A study cut short with no document (the server killed): its document rebuilt from the rows
// stored as they were flown, the first whole cases in order, as a stopped study's own document
// gives them; null when its request no longer reads.
json Routes::partial_study_document(const storage::SweepRecord& rec) {
  std::vector<api::FieldError> errors;
  const auto study = read_study(json::parse(rec.request_json, nullptr, false), errors);
  if (!study) return nullptr;
  const std::size_t per_case = std::max<std::size_t>(1, study->abort_times_s.size());
  api::MonteCarloResult partial;
  for (const std::string& data : leading_rows(store_, rec.id))
    partial.rows.push_back(
        api::montecarlo_row_from_json(*study, json::parse(data, nullptr, false)));
  partial.rows.resize(partial.rows.size() / per_case * per_case);  // whole cases only
  partial.cases_done = partial.rows.size() / per_case;
  partial.complete = partial.cases_done == study->base.dispersions.cases;
  return api::montecarlo_to_json(*study, partial);
}

Response Routes::get_study(const Call& c) {
  const storage::SweepRecord rec = existing_study(c.params[0]);
  json doc = study_document(rec, true);
  if (imported_in_parts(rec)) doc["progress"]["rows_stored"] = store_.sweep_rows_end(rec.id);
  if (rec.status == "interrupted" && rec.result_json.empty() && rec.started_at.size()) {
    doc["document"] = partial_study_document(rec);
    if (doc["document"].is_object()) {
      const std::size_t flown = doc["document"]["summary"]["cases"];
      const std::size_t total = doc["document"]["study"]["cases"];
      // As a stopped study's own state says it (BatchRunner::execute).
      doc["error"] = rec.error + ": " + cases_flown(flown, total);
      doc["progress"]["fraction"] = flown_fraction(flown, total);
    }
  }
  return json_response(http::status::ok, doc);
}

// GET /api/studies/{id}/rows?offset&limit: a page of any study's rows, from where they are kept
// (the row storage for an import in parts or a running study, the stored document otherwise, the
// rows rebuilt for an interrupted study); a queued or failed study has none. Stored rows are copied
// as their JSON text: no stored row or document is parsed into objects (a rebuilt one is).
Response Routes::get_study_rows(const Call& c) {
  storage::SweepRecord rec = existing_study(c.params[0]);
  only_query(c.target, {"offset", "limit"});
  const int offset = query_int(c.target, "offset", 0, 0, std::numeric_limits<int>::max());
  const int limit = query_int(c.target, "limit", kDefaultRowsLimit, 1, kMaxRowsLimit);
  std::vector<std::string> rows;
  std::int64_t total = 0;
  const auto read_page = [&](const storage::SweepRecord& r) {
    rows.clear();
    total = 0;
    if (imported_in_parts(r) || r.status == "running") {
      // The row storage: an import's parts, or a running study's rows as they are flown. The
      // workers fly cases in order but finish them out of it: a page ends at the first row not
      // yet stored, and `next` resumes there.
      total = store_.sweep_rows_end(r.id);
      for (auto& [index, data] : store_.sweep_rows(r.id, offset, limit)) {
        if (index != offset + static_cast<std::int64_t>(rows.size())) break;
        rows.push_back(std::move(data));
      }
    } else if (!r.result_json.empty()) {
      total = store_.document_array_length(r.id, "$.rows");
      rows = store_.document_array(r.id, "$.rows", offset, limit);
    } else if (r.status == "interrupted" && r.started_at.size()) {
      const json partial = partial_study_document(r);  // bounded: a study flown here
      if (partial.is_object()) {
        const json& all = partial["rows"];
        total = static_cast<std::int64_t>(all.size());
        for (std::int64_t i = offset; i < std::min<std::int64_t>(total, offset + limit); ++i)
          rows.push_back(all[static_cast<std::size_t>(i)].dump());
      }
    }
  };
  read_page(rec);
  // A study that ended between reading its record and its rows has moved them into its document
  // (the terminal update deletes the row storage): read them from where they are now.
  if (rec.status == "running" && total == 0) {
    rec = existing_study(c.params[0]);
    if (rec.status != "running") read_page(rec);
  }
  const std::int64_t end = offset + static_cast<std::int64_t>(rows.size());
  const std::string self = "/api/studies/" + std::to_string(rec.id) + "/rows";
  std::string body = "{\"rows\":[";
  for (std::size_t i = 0; i < rows.size(); ++i) (body += i ? "," : "") += rows[i];
  body += "],\"offset\":" + std::to_string(offset) + ",\"limit\":" + std::to_string(limit) +
          ",\"rows_total\":" + std::to_string(total) + ",\"next\":" +
          (end < total ? "\"" + self + "?offset=" + std::to_string(end) +
                             "&limit=" + std::to_string(limit) + "\""
                       : std::string("null")) +
          "}";
  Response r{http::status::ok, 11};
  r.set(http::field::content_type, "application/json");
  r.body() = std::move(body);
  return r;
}

// POST /api/studies/{id}/cancel, as for sweeps.
// An import in parts is cancelled at once, keeping the rows it has.
Response Routes::cancel_study(const Call& c) {
  std::unique_lock import_lock(import_mutex_);
  const auto rec = existing_study(c.params[0]);  // under the lock: no part lands between
  if (rec.status == "importing") {
    const std::int64_t stored = store_.sweep_rows_end(rec.id);
    store_.update_sweep(rec.id, "cancelled", rec.progress_fraction, "",
                        "cancelled during the import: " + std::to_string(stored) + " rows stored");
    store_.flush();
    return json_response(http::status::accepted, study_document(*store_.sweep(rec.id), false));
  }
  import_lock.unlock();
  const bool cancelled = batches_.cancel(rec.id) == BatchRunner::Cancel::kCancelled;
  store_.flush();
  if (!cancelled)
    throw HttpError{http::status::conflict, "Conflict",
                    "study " + c.params[0] + " is " + store_.sweep(rec.id)->status +
                        " and cannot be cancelled"};
  return json_response(http::status::accepted, study_document(*store_.sweep(rec.id), false));
}

// GET /api/studies/{id}/cases/{k}/scenario: case k as a scenario POST /api/runs flies to its row.
Response Routes::get_study_case(const Call& c) {
  const auto rec = existing_study(c.params[0]);
  const json request = json::parse(rec.request_json, nullptr, false);
  if (request.is_object() && request.value("imported", false))
    throw HttpError{http::status::conflict, "Conflict",
                    "study " + c.params[0] +
                        " was imported: its document carries no scenario to fly its cases from"};
  std::vector<api::FieldError> errors;
  const auto study = read_study(request, errors);
  if (!study)
    throw HttpError{http::status::conflict, "Conflict",
                    "study " + c.params[0] + "'s request no longer reads in this build"};
  const std::string& k = c.params[1];
  const std::size_t cases = study->base.dispersions.cases;
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), index);
  if (k.empty() || ec != std::errc{} || end != k.data() + k.size() || index >= cases)
    not_found("no case " + k + ": the study has " + std::to_string(cases));
  // ?abort_time_s=T: the abort row of that time (one of the study's abort times).
  only_query(c.target, {"abort_time_s"});
  std::optional<double> abort_time_s;
  if (auto it = c.target.query.find("abort_time_s"); it != c.target.query.end()) {
    const std::string& t = it->second;
    double v = 0;
    const auto [tend, tec] = std::from_chars(t.data(), t.data() + t.size(), v);
    const auto& times = study->abort_times_s;
    if (t.empty() || tec != std::errc{} || tend != t.data() + t.size() ||
        std::find(times.begin(), times.end(), v) == times.end())
      bad_request("not an abort time of the study",
                  json::array({{{"path", "?abort_time_s"},
                                {"message", "\"" + t + "\": one of the study's " +
                                                std::to_string(times.size()) + " abort times"}}}));
    abort_time_s = v;
  }
  return json_response(http::status::ok, api::case_scenario(*study, index, abort_time_s));
}

}  // namespace lass::server
