// lass_ws_load: N WebSocket clients on one telemetry URL, for scripts/bench. Each client reads
// until the server closes; it records every frame's arrival (CLOCK_MONOTONIC, taken before
// anything else is done with the frame) and keeps the text, which is parsed only once every
// client has finished, so the timing of one client never includes the parsing of another's
// frames (the Python client spent ~37 ms of CPU per burst of 200 frames, most of the latency it
// reported). Prints one JSON array, one object per client, with the keys the bench's Python
// client records: seqs, recv (s), t (t_s), hello (s or null), end (status or null), close.
//
//   lass_ws_load HOST PORT TARGET CLIENTS SECONDS
#include <utility>  // first: Boost 1.74's asio/awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // the clock of Python's time.monotonic()
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Client : std::enable_shared_from_this<Client> {
  Client(net::io_context& ioc, std::string host, std::string target)
      : ws(net::make_strand(ioc)), host(std::move(host)), target(std::move(target)) {}

  void start(const tcp::endpoint& ep) {
    beast::get_lowest_layer(ws).async_connect(
        ep, [self = shared_from_this()](beast::error_code ec) {
          if (ec) return self->fail("error connect");
          beast::get_lowest_layer(self->ws).expires_never();
          self->ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
          self->ws.read_message_max(0);
          self->ws.async_handshake(self->host, self->target, [self](beast::error_code ec2) {
            if (ec2) return self->fail("error handshake");
            self->read();
          });
        });
  }

  void read() {
    ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      const double now = monotonic_s();
      if (ec == websocket::error::closed) {
        self->close = std::to_string(self->ws.reason().code);
        return;
      }
      if (ec) return self->fail("error " + ec.message());
      self->arrivals.push_back(now);
      self->texts.push_back(beast::buffers_to_string(self->buffer.data()));
      self->buffer.consume(self->buffer.size());
      self->read();
    });
  }

  void fail(const std::string& why) {
    if (close.empty()) close = why;
  }

  void stop() {
    if (close.empty()) close = "bench deadline";
    beast::error_code ignored;
    beast::get_lowest_layer(ws).socket().close(ignored);
  }

  // The record, parsed now that the run is over.
  nlohmann::json record() const {
    nlohmann::json seqs = nlohmann::json::array(), recv = nlohmann::json::array(),
                   t = nlohmann::json::array(), hello = nullptr, end = nullptr;
    for (std::size_t i = 0; i < texts.size(); ++i) {
      const auto f = nlohmann::json::parse(texts[i], nullptr, false);
      if (!f.is_object()) continue;
      const std::string type = f.value("type", "");
      if (type == "sample") {
        seqs.push_back(f["seq"]);
        recv.push_back(arrivals[i]);
        t.push_back(f["data"]["t_s"]);
      } else if (type == "hello") {
        hello = arrivals[i];
      } else if (type == "end") {
        end = f.value("status", "");
      }
    }
    return {{"seqs", seqs}, {"recv", recv},
            {"t", t},       {"hello", hello},
            {"end", end},   {"close", close.empty() ? nullptr : nlohmann::json(close)}};
  }

  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buffer;
  std::string host, target, close;
  std::vector<double> arrivals;
  std::vector<std::string> texts;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: lass_ws_load HOST PORT TARGET CLIENTS SECONDS\n";
    return 2;
  }
  const std::string host = argv[1], target = argv[3];
  const auto port = static_cast<unsigned short>(std::stoi(argv[2]));
  const int clients = std::stoi(argv[4]);
  const double seconds = std::stod(argv[5]);

  net::io_context ioc(1);
  const tcp::endpoint ep(net::ip::make_address(host), port);
  std::vector<std::shared_ptr<Client>> all;
  for (int i = 0; i < clients; ++i) {
    all.push_back(std::make_shared<Client>(ioc, host + ":" + argv[2], target));
    all.back()->start(ep);
  }
  net::steady_timer deadline(ioc);
  deadline.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds)));
  deadline.async_wait([&](beast::error_code ec) {
    if (ec) return;
    for (auto& c : all) net::post(c->ws.get_executor(), [c] { c->stop(); });
  });
  // Ends when every client is closed; the deadline timer is cancelled then.
  {
    auto work = net::make_work_guard(ioc);
    net::steady_timer poll(ioc);
    std::function<void()> check = [&] {
      bool all_closed = true;
      for (auto& c : all) all_closed = all_closed && !c->close.empty();
      if (all_closed) {
        deadline.cancel();
        work.reset();
        return;
      }
      poll.expires_after(std::chrono::milliseconds(100));
      poll.async_wait([&](beast::error_code) { check(); });
    };
    check();
    ioc.run();
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : all) out.push_back(c->record());
  std::cout << out.dump() << "\n";
  return 0;
}
