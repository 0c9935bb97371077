// libFuzzer target: bytes as a scenario document, through the entry points `lass run` and
// POST /api/runs use to turn JSON into a validated scenario (docs/fuzzing.md). No simulation is
// flown; validation runs INITIA and the abort checks, as it does for every request.
//
// Oracles beyond the sanitizers: the two JSON readers (the server's string parse, the CLI's file
// parse) agree; a rejected document's errors render as valid UTF-8 (the server quotes them in
// a problem+json body); an accepted scenario's canonical document is accepted again with the same
// canonical form and hash.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/scenario_json.h"

namespace {

using nlohmann::json;

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// A field error must survive the server's json::dump (which throws on invalid UTF-8).
void check_errors(const lass::api::ValidationError& e) {
  const std::string text = lass::api::describe(e);
  if (e.errors().empty()) fail("ValidationError without field errors", text);
  for (const auto& fe : e.errors()) {
    if (!fe.path.empty() && fe.path.front() != '/') fail("field path is not a JSON pointer", text);
    try {
      (void)json({{"path", fe.path}, {"message", fe.message}}).dump();
    } catch (const json::exception& x) {
      fail("field error is not valid UTF-8", text + "\n" + x.what());
    }
  }
}

// The CLI's reader (api::read_json_document) takes a path: an in-memory file stands in for it.
json read_like_the_cli(const std::string& text, bool& ok) {
  static const int fd = memfd_create("fuzz-scenario", 0);
  if (fd < 0 || ftruncate(fd, 0) != 0 ||
      pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    fail("memfd", "");
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    ok = true;
    return lass::api::read_json_document(path);
  } catch (const lass::api::ValidationError& e) {
    check_errors(e);
    ok = false;
    return nullptr;
  }
}

void launch(const json& doc) {
  lass::api::LoadedScenario first;
  try {
    first = lass::api::scenario_from_json(doc, "scenario");
  } catch (const lass::api::ValidationError& e) {
    check_errors(e);
    return;
  }
  try {
    const auto again = lass::api::scenario_from_json(first.canonical, "canonical");
    if (again.hash != first.hash || again.canonical != first.canonical)
      fail("canonical launch scenario is not a fixed point", first.canonical.dump());
  } catch (const lass::api::ValidationError& e) {
    fail("canonical launch scenario rejected", lass::api::describe(e) + first.canonical.dump());
  }
}

void free_flight(const json& doc) {
  lass::api::LoadedFreeFlight first;
  try {
    first = lass::api::free_flight_from_json(doc, "scenario");
  } catch (const lass::api::ValidationError& e) {
    check_errors(e);
    return;
  }
  try {
    const auto again = lass::api::free_flight_from_json(first.canonical, "canonical");
    if (again.hash != first.hash || again.canonical != first.canonical)
      fail("canonical free-flight scenario is not a fixed point", first.canonical.dump());
  } catch (const lass::api::ValidationError& e) {
    fail("canonical free-flight scenario rejected",
         lass::api::describe(e) + first.canonical.dump());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The server's parse (routes.cpp parse_body; its depth guard is exercised by fuzz_http).
  const json server_doc = json::parse(text, nullptr, false);
  bool cli_ok = false;
  const json cli_doc = read_like_the_cli(text, cli_ok);
  if (cli_ok == server_doc.is_discarded()) fail("the two JSON readers disagree", text);
  if (!cli_ok) return 0;
  if (cli_doc != server_doc) fail("the two JSON readers give different documents", text);
  // `lass run` dispatches on "kind"; POST /api/runs takes launch scenarios only.
  if (lass::api::is_free_flight(cli_doc))
    free_flight(cli_doc);
  else
    launch(cli_doc);
  return 0;
}
