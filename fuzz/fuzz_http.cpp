// libFuzzer target: bytes as what a client sends on one connection, through the same path as
// `lass serve` (server/server.cpp HttpSession): Boost.Beast's request parser with the server's
// body and header limits, then Routes::handle — routing, query strings, JSON bodies, validation
// and problem responses — over a real SQLite archive in a temporary folder. No socket is opened.
// Pipelined requests are answered in turn while the response keeps the connection alive.
//
// The archive (docs/fuzzing.md): at start-up two runs (nominal, abort-launch-site) and one sweep
// are flown through the routes, then the run manager is stopped, so POST /api/runs validates in
// full and answers 503 without flying. A valid POST /api/sweeps is flown by the routes' one sweep
// thread (queue of 4, the rest 503): bounded. DELETE goes to a scratch archive holding a copy of
// the nominal run, rebuilt after each successful delete, so the main archive keeps its runs.
//
// Oracles beyond the sanitizers: no exception leaves Routes::handle, no 500, every error is a
// problem+json document whose status matches, every JSON response parses.
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>

#include "api/scenario_json.h"
#include "server/hub.h"
#include "server/routes.h"
#include "server/run_manager.h"
#include "server/server.h"
#include "storage/store.h"

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;
using lass::server::Request;
using lass::server::Response;
using nlohmann::json;

constexpr const char* kToken = "fuzz-token";  // the corpus's mutating requests carry it
constexpr int kMaxRequestsPerInput = 8;

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_http: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// One archive with its run manager and routes, as `lass serve` wires them.
struct Service {
  std::unique_ptr<lass::storage::Store> store;
  lass::server::Hub hub;
  std::unique_ptr<lass::server::RunManager> runs;
  std::unique_ptr<lass::server::Routes> routes;

  Service(const fs::path& db, const lass::server::ServerOptions& options) {
    store = std::make_unique<lass::storage::Store>(db.string());
    runs = std::make_unique<lass::server::RunManager>(*store, hub, 1, 4);
    routes = std::make_unique<lass::server::Routes>(*store, hub, *runs, options);
  }
  ~Service() {  // members in dependency order: routes (sweep thread), runs, store
    routes.reset();
    runs.reset();
    store.reset();
  }
};

Request make_request(http::verb verb, const std::string& target, const json& body = nullptr) {
  Request req{verb, target, 11};
  req.set(http::field::authorization, std::string("Bearer ") + kToken);
  if (!body.is_null()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body.dump();
  }
  req.prepare_payload();
  return req;
}

template <class Done>
void wait_for(Done done, const char* what) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) fail("fixture timed out", what);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool finished(lass::storage::Store& store, std::int64_t id) {
  const auto r = store.run(id);
  return r && r->status != "queued" && r->status != "running";
}

struct Fixture {
  fs::path dir;
  lass::server::ServerOptions options;
  std::unique_ptr<Service> main, scratch;

  Fixture() {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/lass-fuzz-http-XXXXXX";
    if (!mkdtemp(templ.data())) fail("mkdtemp", templ);
    dir = templ;
    options.db = (dir / "archive.db").string();
    options.token = kToken;
    options.web_root = lass::server::default_web_root();
    options.workers = 1;
    options.max_queue = 4;

    main = std::make_unique<Service>(options.db, options);
    auto post = [&](const std::string& target, const json& body) {
      const Response r = main->routes->handle(make_request(http::verb::post, target, body));
      if (r.result() != http::status::created) fail("fixture request refused", r.body());
    };
    post("/api/runs", {{"scenario", lass::api::builtin_scenario("nominal")}, {"label", "fuzz"}});
    post("/api/runs", {{"scenario", lass::api::builtin_scenario("abort-launch-site")}});
    post("/api/sweeps", {{"scenario", lass::api::builtin_scenario("abort-launch-site")},
                         {"from_s", 100},
                         {"to_s", 110},
                         {"step_s", 10},
                         {"label", "fuzz"}});
    wait_for([&] { return finished(*main->store, 1) && finished(*main->store, 2); }, "runs");
    wait_for(
        [&] {
          const auto s = main->store->sweep(1);
          return s && s->status != "queued" && s->status != "running";
        },
        "sweep");
    main->runs->stop();  // from here on a valid POST /api/runs is answered 503
    main->store->flush();
    rebuild_scratch();
  }

  ~Fixture() {
    main.reset();
    scratch.reset();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }

  // A fresh archive holding a copy of run 1 (run document, samples, events) at id 1.
  void rebuild_scratch() {
    scratch.reset();
    const fs::path db = dir / "scratch.db";
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix, ec);
    scratch = std::make_unique<Service>(db, options);
    scratch->runs->stop();
    auto& from = *main->store;
    auto& to = *scratch->store;
    const auto run = from.run(1);
    const std::int64_t id =
        to.create_run(run->label, run->scenario_json, run->scenario_hash, run->code_version);
    to.mark_running(id);
    for (const auto& s : from.samples(1, -1e300, 1e300, -1, -1)) to.add_sample(id, s);
    for (const auto& e : from.events(1)) to.add_event(id, e.seq, e.t_s, e.data);
    to.finish_run(id, run->status, run->result_json, run->error);
    to.flush();
  }
};

Fixture* fixture = nullptr;

void check_response(const Request& req, const Response& res) {
  const int status = static_cast<int>(res.result_int());
  std::ostringstream wire;
  wire << res;  // what async_write would send
  if (status < 200 || status > 599) fail("status out of range", wire.str());
  if (status == 500) fail("500: an unexpected exception inside a route", wire.str());
  if (req.method() == http::verb::head) return;
  const std::string type(res[http::field::content_type]);
  if (status >= 400) {
    if (type != "application/problem+json") fail("an error that is not problem+json", wire.str());
    const json body = json::parse(res.body(), nullptr, false);
    if (body.is_discarded() || !body.is_object() || body.value("status", 0) != status)
      fail("a problem document that does not parse or names another status", wire.str());
  } else if (type == "application/json") {
    if (json::parse(res.body(), nullptr, false).is_discarded())
      fail("a JSON response that does not parse", wire.str());
  }
}

// The server's answer to a request the parser refused (HttpSession::on_read).
Response refused(const beast::error_code& ec) {
  Response res = ec == http::error::body_limit
                     ? lass::server::problem(http::status::payload_too_large, "Payload too large",
                                             "request bodies are limited to 1 MiB")
                     : lass::server::problem(http::status::bad_request, "Bad request",
                                             "malformed HTTP request");
  res.keep_alive(false);
  res.prepare_payload();
  return res;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fixture = new Fixture();  // never destroyed: libFuzzer exits without unwinding
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(fixture->dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (int n = 0; n < kMaxRequestsPerInput && !rest.empty(); ++n) {
    http::request_parser<http::string_body> parser;
    parser.body_limit(lass::server::kBodyLimit);
    parser.header_limit(16 * 1024);
    parser.eager(true);
    beast::error_code ec;
    // Everything left is what the client sent; when the parser wants more, the client is done.
    while (!parser.is_done()) {
      const std::size_t used = parser.put(boost::asio::buffer(rest.data(), rest.size()), ec);
      rest.remove_prefix(used);
      if (ec && ec != http::error::need_more) break;
      ec = {};
      // Nothing taken (Beast takes no bytes of an empty buffer and may not say need_more): the
      // client has sent everything, so the connection ends here.
      if (used == 0) {
        parser.put_eof(ec);
        break;
      }
    }
    if (ec || !parser.is_done()) {
      // A connection that just ends (or idles out) gets no answer; anything else does.
      if (ec == http::error::partial_message || ec == http::error::end_of_stream) return 0;
      check_response(Request{}, refused(ec));
      return 0;
    }
    Request req = parser.release();
    // The upgrade of /api/runs/{id}/telemetry leaves HTTP (server.cpp); only the target is read.
    if (beast::websocket::is_upgrade(req) &&
        lass::server::Routes::telemetry_target(std::string(req.target())))
      return 0;
    const bool scratch = req.method() == http::verb::delete_;
    auto& routes = scratch ? *fixture->scratch->routes : *fixture->main->routes;
    const Response res = routes.handle(req);
    check_response(req, res);
    if (scratch && res.result() == http::status::no_content) fixture->rebuild_scratch();
    if (!res.keep_alive()) return 0;
  }
  return 0;
}
