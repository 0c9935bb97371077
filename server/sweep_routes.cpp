// /api/sweeps: submit (POST), one sweep's document, cancel. A sweep body is read by the same
// api request reader as a run's (one set of limits: size, depth, label).
#include "api/request_json.h"
#include "api/result_json.h"
#include "api/sweep.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

void Routes::add_sweep_routes() {
  router_.add(http::verb::post, "/api/sweeps", to(&Routes::post_sweep));
  router_.add(http::verb::get, "/api/sweeps/{id}", to(&Routes::get_sweep));
  router_.add(http::verb::post, "/api/sweeps/{id}/cancel", to(&Routes::cancel_sweep));
}

// POST /api/sweeps {scenario, from_s, to_s, step_s, label}: validated like a run and like
// `lass sweep`, stored, then flown in the background; 201 with the sweep's Location.
Response Routes::post_sweep(const Call& c) {
  const json doc = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  api::JsonReader body(doc, "", errors);
  const double from_s = body.number("from_s"), to_s = body.number("to_s");
  const double step_s = body.number_or("step_s", 5);
  const std::string label = api::read_label(body);
  auto loaded = request_scenario(body, errors);
  body.finish();
  if (errors.empty()) {
    try {  // the range rules of `lass sweep`, before anything is stored
      api::validate_sweep(*loaded, from_s, to_s, step_s);
    } catch (const api::ValidationError& e) {
      static const std::map<std::string, std::string> names = {
          {"--from", "/from_s"}, {"--to", "/to_s"}, {"--step", "/step_s"}};
      for (const auto& fe : e.errors())
        errors.push_back({names.count(fe.path) ? names.at(fe.path) : fe.path, fe.message});
    }
  }
  if (!errors.empty())
    throw HttpError{http::status::unprocessable_entity, "Invalid sweep request",
                    std::to_string(errors.size()) + " invalid field(s)", problem_errors(errors)};
  const std::int64_t id = store_.create_sweep(label, doc.dump(), api::code_version());
  auto work = [scenario = std::move(*loaded), from_s, to_s, step_s](BatchRunner::Sink& sink) {
    api::SweepControl control;
    control.stop = sink.stop;
    control.on_progress = [&](std::size_t done, std::size_t total) { sink.progress(done, total); };
    control.on_row = [&](std::size_t i, const api::SweepRow& row) {
      sink.row(static_cast<std::int64_t>(i), api::sweep_row_to_json(row).dump());
    };
    const api::SweepResult r = api::run_sweep(scenario, from_s, to_s, step_s, sink.jobs, control);
    return BatchRunner::Flown{api::sweep_to_json(r).dump(), r.rows.size(), r.cases_total,
                              r.complete};
  };
  if (!batches_.submit({id, "sweep", std::move(work)})) {
    store_.update_sweep(id, "failed", 0.0, "", "the sweep queue was full");
    Response r = problem(http::status::service_unavailable, "Service unavailable",
                         "the sweep queue is full; retry later");
    r.set(http::field::retry_after, "10");
    return r;
  }
  store_.flush();
  Response r = sweep_response(id, http::status::created);
  r.set(http::field::location, "/api/sweeps/" + std::to_string(id));
  return r;
}

Response Routes::sweep_response(std::int64_t id, http::status status) {
  auto rec = store_.sweep(id);
  if (!rec || rec->kind != "sweep") not_found("no sweep " + std::to_string(id));
  auto nullable = [](const std::string& s) { return s.empty() ? json(nullptr) : json(s); };
  json doc{{"id", rec->id},
           {"status", rec->status},
           {"created_at", rec->created_at},
           {"started_at", nullable(rec->started_at)},
           {"finished_at", nullable(rec->finished_at)},
           {"label", rec->label},
           {"code_version", rec->code_version},
           {"request", json::parse(rec->request_json, nullptr, false)},
           {"progress", {{"fraction", rec->progress_fraction}}},
           {"error", nullable(rec->error)}};
  if (!rec->result_json.empty()) {
    const json result = json::parse(rec->result_json, nullptr, false);
    doc["rows"] = result.value("rows", json::array());
    doc["summary"] = result.value("summary", json::object());
  } else if (rec->status == "interrupted") {
    // Cut short with no document (a crash): the rows stored as they were flown, as a stopped
    // sweep's document gives them (the first rows of the range, in order).
    api::SweepResult partial;
    const json request = json::parse(rec->request_json, nullptr, false);
    try {
      const double from_s = request.value("from_s", 0.0), to_s = request.value("to_s", 0.0),
                   step_s = request.value("step_s", 5.0);
      api::validate_sweep_range(from_s, to_s, step_s);
      partial.cases_total = api::sweep_times(from_s, to_s, step_s).size();
    } catch (const std::exception&) {  // an unreadable request: the rows alone
    }
    for (const std::string& data : leading_rows(store_, id))
      partial.rows.push_back(api::sweep_row_from_json(json::parse(data, nullptr, false)));
    partial.complete = partial.rows.size() == partial.cases_total;
    api::summarize(partial);
    const json result = api::sweep_to_json(partial);
    doc["rows"] = result["rows"];
    doc["summary"] = result["summary"];
    // As a stopped sweep's own document says it (BatchRunner::execute).
    doc["error"] = rec->error + ": " + cases_flown(partial.rows.size(), partial.cases_total);
    doc["progress"]["fraction"] = flown_fraction(partial.rows.size(), partial.cases_total);
  } else {
    doc["rows"] = nullptr;
    doc["summary"] = nullptr;
  }
  return json_response(status, doc);
}

Response Routes::get_sweep(const Call& c) {
  const auto id = parse_id(c.params[0]);
  if (!id) not_found("no such sweep");
  return sweep_response(*id, http::status::ok);
}

// POST /api/sweeps/{id}/cancel, as for runs.
Response Routes::cancel_sweep(const Call& c) {
  const auto id = parse_id(c.params[0]);
  if (!id) not_found("no such sweep");
  const auto rec = store_.sweep(*id);
  if (!rec || rec->kind != "sweep") not_found("no sweep " + c.params[0]);
  const bool cancelled = batches_.cancel(*id) == BatchRunner::Cancel::kCancelled;
  store_.flush();
  if (!cancelled)
    throw HttpError{
        http::status::conflict, "Conflict",
        "sweep " + c.params[0] + " is " + store_.sweep(*id)->status + " and cannot be cancelled"};
  return sweep_response(*id, http::status::accepted);
}

}  // namespace lass::server
