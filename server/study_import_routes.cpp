// Importing a `lass montecarlo` document made elsewhere (`lass montecarlo --mpi` on a cluster):
// whole in one request (POST /api/studies/import, within the 1 MiB of a body), or in parts
// (POST /api/studies/imports with the document minus its rows, then its rows in order, each part
// one body, then complete), so that a study of any size loads with no request and no server
// read ever holding it whole. A study imported in parts keeps its header as its document (study,
// summary, by_abort_time, rows_total: no `rows`) and its rows in the sweep row storage, by index;
// GET /api/studies/{id}/rows pages them. A restart leaves an unfinished import `importing`: its
// stored rows are kept, and the client resumes from the index a 409 names.
#include <limits>

#include "api/errors.h"
#include "api/request_json.h"
#include "api/result_json.h"
#include "server/routes.h"

namespace lass::server {

using nlohmann::json;

namespace {

// Rows one import may declare: 60 times the cluster study of docs/montecarlo.md (166,000).
constexpr std::int64_t kMaxImportRows = 10'000'000;

// The members of a `lass montecarlo` document (appended to an empty `errors`); `rows`: whether it
// carries them (whole) or must not (the header of an import in parts, which declares rows_total
// instead).
void check_members(const json& doc, bool rows, std::vector<api::FieldError>& errors) {
  auto need = [&](const char* key, json::value_t type, const char* what) {
    if (!doc.contains(key) || doc[key].type() != type)
      errors.push_back({std::string("/") + key,
                        (doc.contains(key) ? api::short_value(doc[key]) : std::string("absent")) +
                            ": must be " + what + " (the `lass montecarlo` document)"});
  };
  need("study", json::value_t::object, "an object");
  if (rows) need("rows", json::value_t::array, "an array");
  need("summary", json::value_t::object, "an object");
  if (doc.contains("by_abort_time") && !doc["by_abort_time"].is_array())
    errors.push_back({"/by_abort_time", api::short_value(doc["by_abort_time"]) +
                                            ": must be an array (the `lass montecarlo` document)"});
  if (!rows) {
    if (doc.contains("rows"))
      errors.push_back(
          {"/rows", "present: the rows follow in parts (POST /api/studies/{id}/rows)"});
    const json* n = doc.contains("rows_total") ? &doc["rows_total"] : nullptr;
    if (!n || !n->is_number_integer() || n->get<std::int64_t>() < 0 ||
        n->get<std::int64_t>() > kMaxImportRows)
      errors.push_back({"/rows_total", (n ? api::short_value(*n) : std::string("absent")) +
                                           ": must be the document's row count, an integer in "
                                           "[0, " +
                                           std::to_string(kMaxImportRows) + "]"});
  }
  if (errors.empty() && !doc["summary"].contains("p_success"))  // the members' shapes first
    errors.push_back({"/summary/p_success", "absent: the summary of a `lass montecarlo` run"});
}

// The first row of `rows` that is no row object with its `case`, as an error at /rows/i.
void check_rows(const json& rows, std::vector<api::FieldError>& errors) {
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!rows[i].is_object() || !rows[i].contains("case")) {
      errors.push_back({"/rows/" + std::to_string(i), "must be a row object with its `case`"});
      return;
    }
}

[[noreturn]] void invalid(const char* title, const std::vector<api::FieldError>& errors) {
  throw HttpError{http::status::unprocessable_entity, title,
                  std::to_string(errors.size()) + " invalid field(s)", problem_errors(errors)};
}

Response created(const storage::SweepRecord& rec) {
  Response r = json_response(http::status::created, study_document(rec, false));
  r.set(http::field::location, "/api/studies/" + std::to_string(rec.id));
  return r;
}

std::int64_t declared_rows(const storage::SweepRecord& rec) {
  const json doc = json::parse(rec.result_json, nullptr, false);
  return doc.is_object() ? doc.value("rows_total", std::int64_t{0}) : 0;
}

// A 409 unless the study is still importing.
void importing(const storage::SweepRecord& rec, const std::string& id_segment) {
  if (rec.status != "importing")
    throw HttpError{http::status::conflict, "Conflict",
                    "study " + id_segment + " is " + rec.status + ", not importing" +
                        (imported_in_parts(rec) ? "" : " (it was not imported in parts)")};
}

}  // namespace

bool imported_in_parts(const storage::SweepRecord& rec) {
  const json request = json::parse(rec.request_json, nullptr, false);
  return request.is_object() && request.value("in_parts", false);
}

void Routes::add_study_import_routes() {
  router_.add(http::verb::post, "/api/studies/import", to(&Routes::import_study));
  router_.add(http::verb::post, "/api/studies/imports", to(&Routes::begin_import));
  router_.add(http::verb::post, "/api/studies/{id}/rows", to(&Routes::import_rows));
  router_.add(http::verb::post, "/api/studies/{id}/complete", to(&Routes::complete_import));
}

// POST /api/studies/import: a whole `lass montecarlo` document, stored as a completed study (its
// shape checked, its numbers taken as they are).
Response Routes::import_study(const Call& c) {
  const json doc = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  check_members(doc, true, errors);
  if (errors.empty()) check_rows(doc["rows"], errors);
  if (!errors.empty()) invalid("Invalid study document", errors);
  const json request{{"imported", true}, {"study", doc["study"]}};
  const std::string label = doc["study"].value("scenario_name", std::string());
  const std::int64_t id = store_.create_sweep(label, request.dump(), api::code_version(), "study");
  store_.update_sweep(id, "completed", 1.0, doc.dump());
  store_.flush();
  return created(*store_.sweep(id));
}

// POST /api/studies/imports: the document minus its rows, with rows_total; a study `importing`.
Response Routes::begin_import(const Call& c) {
  const json header = api::parse_request_body(c.req.body());
  std::vector<api::FieldError> errors;
  check_members(header, false, errors);
  if (!errors.empty()) invalid("Invalid study header", errors);
  const json request{{"imported", true}, {"in_parts", true}, {"study", header["study"]}};
  const std::string label = header["study"].value("scenario_name", std::string());
  const std::int64_t id = store_.create_sweep(label, request.dump(), api::code_version(), "study",
                                              "importing", header.dump());
  return created(*store_.sweep(id));
}

// POST /api/studies/{id}/rows {first_row, rows}: the next rows, stored before the answer. A part
// must start where the stored rows end (a retried or lost part shows as a 409 naming the index
// expected); one at a time, so that two parts never both read the same end.
Response Routes::import_rows(const Call& c) {
  const json part = api::parse_request_body(c.req.body());
  std::lock_guard lock(import_mutex_);
  const storage::SweepRecord rec = existing_study(c.params[0]);
  importing(rec, c.params[0]);
  std::vector<api::FieldError> errors;
  const json* first = part.is_object() && part.contains("first_row") ? &part["first_row"] : nullptr;
  if (!first || !first->is_number_unsigned())
    errors.push_back({"/first_row", (first ? api::short_value(*first) : std::string("absent")) +
                                        ": must be the index of the part's first row, an "
                                        "integer >= 0"});
  if (!part.is_object() || !part.contains("rows") || !part["rows"].is_array() ||
      part["rows"].empty())
    errors.push_back(
        {"/rows", (part.is_object() && part.contains("rows") ? api::short_value(part["rows"])
                                                             : std::string("absent")) +
                      ": must be an array of at least one row"});
  else
    check_rows(part["rows"], errors);
  if (part.is_object())
    for (const auto& [key, value] : part.items())
      if (key != "first_row" && key != "rows")
        errors.push_back({"/" + key, "unknown member (a part is {first_row, rows})"});
  if (!errors.empty()) invalid("Invalid rows", errors);
  const std::int64_t stored = store_.sweep_rows_end(rec.id), total = declared_rows(rec);
  const std::int64_t first_row = static_cast<std::int64_t>(
      std::min<std::uint64_t>(first->get<std::uint64_t>(), std::numeric_limits<int>::max()));
  if (first_row != stored)
    throw HttpError{
        http::status::conflict, "Conflict",
        "first_row " + first->dump() + ": study " + c.params[0] + " has " + std::to_string(stored) +
            " rows stored; the next part starts at " + std::to_string(stored),
        json::array({{{"path", "/first_row"},
                      {"message", first->dump() + ": must be " + std::to_string(stored) +
                                      ", the rows stored so far"}}})};
  const json& rows = part["rows"];
  const std::int64_t end = stored + static_cast<std::int64_t>(rows.size());
  if (end > total)
    invalid("Invalid rows",
            {{"/rows", std::to_string(rows.size()) + " rows from " + std::to_string(stored) +
                           " end at " + std::to_string(end) + ": past rows_total " +
                           std::to_string(total)}});
  std::vector<std::pair<std::int64_t, std::string>> indexed;
  indexed.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    indexed.emplace_back(stored + static_cast<std::int64_t>(i), rows[i].dump());
  store_.add_sweep_rows(rec.id, std::move(indexed));
  store_.update_sweep(rec.id, "importing",
                      total ? static_cast<double>(end) / static_cast<double>(total) : 1.0);
  store_.flush();
  if (store_.sweep_rows_end(rec.id) != end) {  // the archive did not take them
    Response r = problem(http::status::service_unavailable, "Service unavailable",
                         "the archive did not store the part; send it again from first_row " +
                             std::to_string(stored));
    r.set(http::field::retry_after, "10");
    return r;
  }
  json doc = study_document(*store_.sweep(rec.id), false);
  doc["progress"]["rows_stored"] = end;
  return json_response(http::status::ok, doc);
}

// POST /api/studies/{id}/complete: every declared row stored -> completed.
Response Routes::complete_import(const Call& c) {
  std::lock_guard lock(import_mutex_);
  const storage::SweepRecord rec = existing_study(c.params[0]);
  importing(rec, c.params[0]);
  const std::int64_t stored = store_.sweep_rows_end(rec.id), total = declared_rows(rec);
  if (stored != total)
    invalid("Import incomplete",
            {{"/rows_total", std::to_string(total) + " rows declared, " + std::to_string(stored) +
                                 " stored: send rows from first_row " + std::to_string(stored) +
                                 " before completing"}});
  store_.update_sweep(rec.id, "completed", 1.0);  // no document: the rows stay where they are
  store_.flush();
  return json_response(http::status::ok, study_document(*store_.sweep(rec.id), false));
}

}  // namespace lass::server
