#include "server/server.h"

#include <spdlog/spdlog.h>
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <iostream>
#include <set>
#include <thread>

#include "api/install_paths.h"
#include "api/result_json.h"
#include "server/log.h"
#include "server/metrics.h"

namespace lass::server {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

// How long one WebSocket write may hang (a client that stopped reading) before the connection is
// dropped, and how long the closing handshake may take.
constexpr auto kStuckWriteTimeout = std::chrono::seconds(10);
constexpr auto kCloseTimeout = std::chrono::seconds(5);
// Samples of a stored run read from the archive at a time for a WebSocket replay.
constexpr std::size_t kReplayPageSamples = 256;
// accept() failing for want of descriptors (EMFILE, ENFILE) or memory: retrying at once would
// spin, as the pending connection stays queued. The acceptor waits, doubling from the first to
// the last delay, until a session closes and frees one.
constexpr auto kAcceptBackoffFirst = std::chrono::milliseconds(50);
constexpr auto kAcceptBackoffLast = std::chrono::milliseconds(500);
// Kernel send buffer of a WebSocket: bounds what a slow client holds in the kernel, so its lag
// shows up in its position in the channel, where the policy sees it.
constexpr int kWsSendBuffer = 64 * 1024;
// After an early error (413, 400) the rest of the request is read and dropped, up to this much
// for this long, so that a client still sending its body reads the answer instead of a reset.
constexpr std::size_t kDrainLimit = 8 * 1024 * 1024;
constexpr auto kDrainTimeout = std::chrono::seconds(10);

class WsSession;

// One place among the open connections or the WebSockets (a counter of Context), given back when
// the session holding it ends. take() refuses one beyond `max`.
class Slot {
 public:
  static std::optional<Slot> take(std::atomic<std::size_t>& n, std::size_t max) {
    if (n.fetch_add(1) >= max) {
      --n;
      return std::nullopt;
    }
    return Slot(n);
  }
  Slot(Slot&& o) noexcept : n_(std::exchange(o.n_, nullptr)) {}
  Slot& operator=(Slot&&) = delete;
  ~Slot() {
    if (n_) --*n_;
  }

 private:
  explicit Slot(std::atomic<std::size_t>& n) : n_(&n) {}
  std::atomic<std::size_t>* n_;
};

// What the sessions share: the routes, the hub, the store, the live WebSocket sessions.
struct Context {
  const ServerOptions& options;
  storage::Store& store;
  Hub& hub;
  Routes& routes;
  net::thread_pool& blocking;  // handlers that touch storage or fly a launch (Exec::kBlockingPool)
  std::mutex sessions_mutex;
  std::vector<std::weak_ptr<WsSession>> sessions;
  std::atomic<bool> shutting_down{false};
  std::atomic<std::size_t> connections{0}, websockets{0};  // open now (Slot)
};

// One WebSocket follower of a run. It reads the run's channel at its own position: frames are
// shared, so a slow client costs nothing but its position. Policy for a slow client: once more
// than options.ws_max_lag frames produced since it joined wait for it, it is closed with 1013
// (try again later) after its write in flight completes. Every write has a deadline of its own
// (kStuckWriteTimeout, the closing handshake kCloseTimeout): past it the connection is dropped
// with a reset, which reaches a client that reads nothing, and frees what the kernel holds for it.
// The simulation and other clients are never slowed.
class WsSession : public Listener, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, Context& ctx, std::int64_t run_id, Slot connection, Slot ws)
      : ws_(std::move(socket)),
        deadline_(ws_.get_executor()),
        ctx_(ctx),
        run_id_(run_id),
        connection_(std::move(connection)),
        ws_slot_(std::move(ws)) {
    metrics::service().telemetry_clients.inc();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(
        net::socket_base::send_buffer_size(kWsSendBuffer), ignored);
  }

  ~WsSession() override { metrics::service().telemetry_clients.inc(-1); }

  void start(Request req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(beast::http::field::server, "lass"); }));
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  void wake() override {
    if (wake_pending_.exchange(true)) return;
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      self->wake_pending_ = false;
      self->pump();
    });
  }

  void shutdown() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      self->shutdown_ = true;
      self->pump();
    });
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    ws_.text(true);
    {
      std::lock_guard lock(ctx_.sessions_mutex);
      std::erase_if(ctx_.sessions, [](const auto& w) { return w.expired(); });
      ctx_.sessions.push_back(weak_from_this());
    }
    // The live channel while the run is in this process; otherwise the stored run, which is
    // complete (a channel leaves the hub only after its run's final state is committed). Reading
    // a stored run is storage work: on the blocking pool, then back on this session's strand.
    net::post(ctx_.blocking, [self = shared_from_this()] {
      try {
        auto channel = self->ctx_.hub.find(self->run_id_);
        auto rec = self->ctx_.store.run(self->run_id_);
        std::string status = rec ? rec->status : "unknown";
        if (!channel) channel = self->stored_channel(status);
        net::post(self->ws_.get_executor(),
                  [self, channel, status] { self->join(std::move(channel), status); });
      } catch (const std::exception& e) {  // the archive cannot be read: no telemetry to send
        spdlog::error("telemetry of run {}: {}", self->run_id_, e.what());
        net::post(self->ws_.get_executor(), [self] {
          self->close(websocket::close_code::internal_error, "the archive cannot be read");
        });
      }
    });
  }

  void join(std::shared_ptr<Channel> channel, const std::string& status) {
    channel_ = std::move(channel);
    join_size_ = channel_->size();
    json hello = {
        {"type", "hello"}, {"run_id", run_id_}, {"status", status}, {"keys", api::sample_keys()}};
    pending_text_ = std::make_shared<std::string>(hello.dump());
    do_read();
    channel_->listen(shared_from_this());
    pump();
  }

  // A stored run's frames, read from the archive a page at a time into a channel of this session
  // alone as the client takes them (replay_next, on the blocking pool): a session holds one page,
  // whatever the run's length. The events (a few per run) are read at once.
  std::shared_ptr<Channel> stored_channel(const std::string& status) {
    replay_ = std::make_unique<Replay>();
    replay_->events = ctx_.store.events(run_id_);
    replay_->status = status;
    // Room for one page with every event and the end frame: the client has taken the frames
    // before the next page is read.
    auto ch = std::make_shared<Channel>(kReplayPageSamples + replay_->events.size() + 1);
    replay_next(*ch);
    return ch;
  }

  // The next page of the replay; the end frame after the last. Interleaved by time as they were
  // produced: an event at t precedes the sample at t.
  void replay_next(Channel& ch) {
    Replay& r = *replay_;
    const auto samples = ctx_.store.samples(run_id_, -1e300, 1e300, r.after_seq,
                                            static_cast<int>(kReplayPageSamples));
    for (const auto& smp : samples) {
      while (r.next_event < r.events.size() && r.events[r.next_event].t_s <= smp.t_s)
        ch.append(make_event_frame(json::parse(r.events[r.next_event++].data)));
      ch.append(make_sample_frame(smp.seq, smp.to_json()));
      r.after_seq = smp.seq;
    }
    if (samples.size() < kReplayPageSamples) {
      while (r.next_event < r.events.size())
        ch.append(make_event_frame(json::parse(r.events[r.next_event++].data)));
      ch.close(r.status);
    }
  }

  // On this session's strand, once the client has taken every frame read: the next page, read
  // on the blocking pool (backpressure: a client that does not read is not read ahead for).
  void fetch_replay() {
    replay_->fetching = true;
    net::post(ctx_.blocking, [self = shared_from_this(), ch = channel_] {
      try {
        self->replay_next(*ch);
      } catch (const std::exception& e) {
        spdlog::error("telemetry of run {}: {}", self->run_id_, e.what());
        net::post(self->ws_.get_executor(), [self] {
          if (!self->closing_)
            self->close(websocket::close_code::internal_error, "the archive cannot be read");
        });
        return;
      }
      net::post(self->ws_.get_executor(), [self] {
        self->replay_->fetching = false;
        self->pump();
      });
    });
  }

  void do_read() {
    ws_.async_read(in_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return;  // closed or failed; writes finish on their own
    const json msg = json::parse(beast::buffers_to_string(in_.data()), nullptr, false);
    in_.consume(in_.size());
    if (msg.is_object() && msg.value("type", "") == "subscribe" && msg.contains("fields") &&
        msg["fields"].is_array()) {
      std::set<std::string> f = {"t_s"};
      for (const auto& v : msg["fields"])
        if (v.is_string()) f.insert(v.get<std::string>());
      fields_ = std::move(f);
    }
    do_read();
  }

  void pump() {
    if (closing_ || !channel_) return;  // not joined yet: join() pumps
    const std::size_t size = channel_->size();
    const std::size_t behind = size - std::max(pos_, join_size_);
    // A replay is read as the client takes it: it has no live frames to fall behind.
    if (!replay_ && !overflow_ && !ended_ && behind > ctx_.options.ws_max_lag) overflow_ = true;
    if (writing_) return;
    if (overflow_) {
      metrics::service().clients_dropped.inc();
      metrics::service().frames_dropped.inc(static_cast<double>(behind));
      return close(websocket::close_code::try_again_later, "client too slow");
    }
    if (shutdown_ && !ended_)
      return close(websocket::close_code::service_restart, "server stopping");
    if (pending_text_) return write(std::move(pending_text_), nullptr);
    if (ended_) return close(websocket::close_code::normal, "end of run");
    auto next = channel_->read(pos_, 1);  // moves pos_ on
    if (next.empty()) {
      if (replay_ && !replay_->fetching && !channel_->closed()) fetch_replay();
      return;
    }
    const FramePtr& f = next.front();
    if (f->kind == Frame::Kind::kEnd) ended_ = true;
    if (f->kind == Frame::Kind::kSample && fields_) {
      json data = json::object();
      for (const auto& k : *fields_)
        if (f->data->contains(k)) data[k] = (*f->data)[k];
      return write(std::make_shared<std::string>(
                       json{{"type", "sample"}, {"seq", f->seq}, {"data", data}}.dump()),
                   nullptr);
    }
    write(nullptr, f);
  }

  // Exactly one of text / frame; both are kept alive until the write completes.
  void write(std::shared_ptr<std::string> text, FramePtr frame) {
    writing_ = true;
    arm_deadline(kStuckWriteTimeout);
    const std::string& body = text ? *text : frame->text;
    ws_.async_write(net::buffer(body),
                    [self = shared_from_this(), text, frame](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      self->disarm_deadline();
                      if (ec) return self->drop();
                      self->pump();
                    });
  }

  void close(websocket::close_code code, const char* reason) {
    closing_ = true;
    arm_deadline(kCloseTimeout);
    ws_.async_close(websocket::close_reason(code, reason),
                    [self = shared_from_this()](beast::error_code) { self->disarm_deadline(); });
  }

  // One deadline at a time (a write or the closing handshake), on this session's strand. The
  // sequence number tells a wait that completed before disarm_deadline() from the current one.
  void arm_deadline(std::chrono::steady_clock::duration d) {
    deadline_.expires_after(d);
    deadline_.async_wait([self = shared_from_this(), seq = ++deadline_seq_](beast::error_code ec) {
      if (!ec && seq == self->deadline_seq_) self->drop();
    });
  }

  void disarm_deadline() {
    ++deadline_seq_;
    deadline_.cancel();
  }

  // An abortive close (SO_LINGER 0): the reset reaches the client at once, though it reads
  // nothing, and the kernel drops the unsent frames instead of keeping them for it.
  void drop() {
    closing_ = true;
    auto& socket = beast::get_lowest_layer(ws_).socket();
    beast::error_code ignored;
    socket.set_option(net::socket_base::linger(true, 0), ignored);
    socket.close(ignored);
  }

  websocket::stream<beast::tcp_stream> ws_;
  net::steady_timer deadline_;
  std::uint64_t deadline_seq_ = 0;
  Context& ctx_;
  std::int64_t run_id_;
  Slot connection_, ws_slot_;
  std::shared_ptr<Channel> channel_;
  struct Replay {  // a stored run's replay (stored_channel)
    std::vector<storage::Row> events;
    std::size_t next_event = 0;
    std::int64_t after_seq = -1;  // the last sample read
    std::string status;
    bool fetching = false;  // a page is being read (this session's strand)
  };
  std::unique_ptr<Replay> replay_;
  std::size_t pos_ = 0, join_size_ = 0;
  std::shared_ptr<std::string> pending_text_;
  std::optional<std::set<std::string>> fields_;
  beast::flat_buffer in_;
  std::atomic<bool> wake_pending_{false};
  bool writing_ = false, closing_ = false, ended_ = false, overflow_ = false, shutdown_ = false;
};

// One HTTP/1.1 connection: read a request, answer it, repeat while keep-alive (one request at a
// time by construction); a WebSocket upgrade hands the socket to a WsSession. A handler that
// touches storage or validates by flying runs on the blocking pool; its response is posted back
// to this connection's strand. Every answered request is logged once (server/log.h).
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Context& ctx, Slot slot)
      : stream_(std::move(socket)), ctx_(ctx), slot_(std::move(slot)) {
    beast::error_code ec;
    const auto peer = stream_.socket().remote_endpoint(ec);
    if (!ec) client_ = peer.address().to_string();
  }

  void start() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

 private:
  using Clock = std::chrono::steady_clock;

  void do_read() {
    parser_.emplace();
    parser_->body_limit(kBodyLimit);
    parser_->header_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(ctx_.options.idle_timeout_s));
    beast::http::async_read(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == beast::http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted)
      return close();
    started_ = Clock::now();
    if (ec) {
      // What of the request is known (the header, when the body was refused) names it in the log.
      const auto& head = parser_->get();
      method_ = head.method_string().empty() ? "-" : std::string(head.method_string());
      target_ = head.target().empty() ? "-" : std::string(head.target());
      if (ec == beast::http::error::body_limit)
        return reject(problem(
            beast::http::status::payload_too_large, "Payload too large",
            "request bodies are limited to " + std::to_string(kBodyLimit) + " bytes (1 MiB)"));
      return reject(
          problem(beast::http::status::bad_request, "Bad request", "malformed HTTP request"));
    }
    Request req = parser_->release();
    method_ = std::string(req.method_string());
    target_ = std::string(req.target());
    auto ws_run = websocket::is_upgrade(req) ? Routes::telemetry_target(target_)
                                             : std::optional<std::int64_t>();
    if (ws_run && ctx_.routes.refused(req)) ws_run.reset();  // handle() answers the refusal
    if (!ws_run && ctx_.routes.exec_of(req) == Exec::kIoThread)
      return send(ctx_.routes.handle(req));
    auto sp = std::make_shared<Request>(std::move(req));
    net::post(ctx_.blocking, [self = shared_from_this(), sp, ws_run] {
      // An upgrade to a stored run's telemetry becomes a WebSocket; anything else is answered.
      bool upgrade = false;
      try {
        upgrade = ws_run && self->ctx_.store.run(*ws_run);
      } catch (const std::exception&) {  // the archive cannot be read: handle() answers 503
      }
      if (upgrade)
        return net::post(self->stream_.get_executor(),
                         [self, sp, id = *ws_run] { self->upgrade(std::move(*sp), id); });
      if (auto streamed = self->ctx_.routes.stream(*sp)) {  // a big read, in chunks
        auto st = std::make_shared<StreamedResponse>(std::move(*streamed));
        return net::post(self->stream_.get_executor(), [self, st] { self->send_stream(st); });
      }
      auto res = std::make_shared<Response>(self->ctx_.routes.handle(*sp, self->client_));
      net::post(self->stream_.get_executor(), [self, res] { self->send(std::move(*res)); });
    });
  }

  void upgrade(Request req, std::int64_t run_id) {
    auto ws = Slot::take(ctx_.websockets, ctx_.options.max_websockets);
    if (!ws) {
      Response res =
          problem(beast::http::status::service_unavailable, "Too many WebSockets",
                  "this server holds at most " + std::to_string(ctx_.options.max_websockets) +
                      " telemetry WebSockets (--max-websockets); retry later");
      res.set(beast::http::field::retry_after, "5");
      res.set(beast::http::field::server, "lass");
      res.keep_alive(false);
      res.prepare_payload();
      return send(std::move(res));
    }
    stream_.expires_never();
    answered(101, 0);
    std::make_shared<WsSession>(stream_.release_socket(), ctx_, run_id, std::move(*slot_),
                                std::move(*ws))
        ->start(std::move(req));
  }

  void send(Response res) {
    auto sp = std::make_shared<Response>(std::move(res));
    const bool keep = sp->keep_alive() && !ctx_.shutting_down;
    stream_.expires_after(std::chrono::seconds(ctx_.options.idle_timeout_s));
    beast::http::async_write(
        stream_, *sp, [self = shared_from_this(), sp, keep](beast::error_code ec, std::size_t) {
          self->log(*sp, ec);
          if (ec || !keep) return self->close();
          self->do_read();
        });
  }

  // A streamed response: the head, then each chunk produced on the blocking pool once the one
  // before is written (a slow client holds back only its own read), then the last chunk. A
  // failure to produce a chunk ends the connection without the last chunk (the body is cut).
  void send_stream(std::shared_ptr<StreamedResponse> st) {
    st->head.chunked(true);
    const bool keep = st->head.keep_alive() && !ctx_.shutting_down;
    auto sr = std::make_shared<beast::http::response_serializer<beast::http::empty_body>>(st->head);
    stream_.expires_after(std::chrono::seconds(ctx_.options.idle_timeout_s));
    beast::http::async_write_header(
        stream_, *sr, [self = shared_from_this(), st, sr, keep](beast::error_code ec, std::size_t) {
          if (ec) return self->close();
          self->next_chunk(st, keep, 0);
        });
  }

  void next_chunk(std::shared_ptr<StreamedResponse> st, bool keep, std::size_t sent) {
    net::post(ctx_.blocking, [self = shared_from_this(), st, keep, sent] {
      auto chunk = std::make_shared<std::string>();
      bool more = false, failed = false;
      try {
        more = st->next(*chunk);
      } catch (const std::exception& e) {
        spdlog::error("{} {}: streaming failed: {}", self->method_, self->target_, e.what());
        failed = true;
      }
      net::post(self->stream_.get_executor(), [self, st, chunk, more, failed, keep, sent] {
        if (failed) return self->close();
        self->stream_.expires_after(std::chrono::seconds(self->ctx_.options.idle_timeout_s));
        if (!more) {
          return net::async_write(self->stream_, beast::http::make_chunk_last(),
                                  [self, st, keep, sent](beast::error_code ec, std::size_t) {
                                    self->answered(st->head.result_int(), sent);
                                    if (ec || !keep) return self->close();
                                    self->do_read();
                                  });
        }
        if (chunk->empty()) return self->next_chunk(st, keep, sent);  // empty: the last chunk
        net::async_write(self->stream_, beast::http::make_chunk(net::buffer(*chunk)),
                         [self, st, chunk, keep, sent](beast::error_code ec, std::size_t) {
                           if (ec) return self->close();
                           self->next_chunk(st, keep, sent + chunk->size());
                         });
      });
    });
  }

  // An error before the request was read whole: answer, half-close, then read and drop what the
  // client still sends (bounded) before closing. Closing with unread data would reset the
  // connection, and a client that sends its whole body before reading (no Expect: 100-continue,
  // Python's http.client) would see a broken pipe instead of the answer.
  void reject(Response res) {
    res.keep_alive(false);
    res.prepare_payload();
    auto sp = std::make_shared<Response>(std::move(res));
    stream_.expires_after(kDrainTimeout);
    beast::http::async_write(stream_, *sp,
                             [self = shared_from_this(), sp](beast::error_code ec, std::size_t) {
                               self->log(*sp, ec);
                               if (ec) return self->close();
                               beast::error_code ignored;
                               self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                               self->drain();
                             });
  }

  void drain() {
    constexpr std::size_t kChunk = 16 * 1024;
    if (drained_ >= kDrainLimit) return close();
    if (!drain_buffer_) drain_buffer_ = std::make_unique<char[]>(kChunk);
    stream_.async_read_some(net::buffer(drain_buffer_.get(), kChunk),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (ec) return self->close();  // EOF, the timeout or an error
                              self->drain();
                            });
  }

  void log(const Response& res, beast::error_code ec) {
    if (ec) spdlog::debug("{} {}: write failed: {}", method_, target_, ec.message());
    answered(res.result_int(), res.body().size());
  }

  // Every answered request: its log line and its metrics, by the route's pattern (never the
  // path: the labels stay few) and the method (one the client made up is "other").
  void answered(unsigned status, std::size_t bytes) {
    const double ms = elapsed_ms();
    log_request(method_, target_, status, bytes, ms);
    const bool known = beast::http::string_to_verb(method_) != beast::http::verb::unknown;
    const std::string method = known ? method_ : "other";
    const std::string route = ctx_.routes.route_label(target_);
    auto& m = metrics::service();
    m.http_requests.inc({method, route, std::to_string(status)});
    m.http_duration.observe({method, route}, ms / 1000);
  }

  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - started_).count();
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  Context& ctx_;
  std::optional<beast::http::request_parser<beast::http::string_body>> parser_;
  std::string client_;                    // the remote address (the fair run queue's key)
  std::string method_, target_;           // of the request being answered
  Clock::time_point started_;             // when it was read whole (or refused)
  std::unique_ptr<char[]> drain_buffer_;  // allocated by the first drain()
  std::size_t drained_ = 0;
  std::optional<Slot> slot_;  // among ctx.connections; handed on to a WebSocket
};

// Accepts connections one at a time. Out of descriptors it backs off (kAcceptBackoffFirst..Last)
// instead of spinning; beyond --max-connections a new connection is answered 503 and closed.
class Acceptor final : public std::enable_shared_from_this<Acceptor> {
 public:
  Acceptor(net::io_context& ioc, tcp::acceptor& acceptor, Context& ctx)
      : ioc_(ioc), acceptor_(acceptor), ctx_(ctx), backoff_timer_(ioc) {}
  void accept() {
    acceptor_.async_accept(net::make_strand(ioc_), [self = shared_from_this()](beast::error_code ec,
                                                                               tcp::socket socket) {
      if (ec == net::error::operation_aborted || !self->acceptor_.is_open()) return;
      if (ec == net::error::no_descriptors ||                          // EMFILE
          ec == boost::system::errc::too_many_files_open_in_system ||  // ENFILE
          ec == net::error::no_buffer_space || ec == net::error::no_memory)
        return self->back_off(ec);
      self->backoff_ = kAcceptBackoffFirst;
      if (!ec) self->admit(std::move(socket));
      self->accept();
    });
  }

 private:
  void back_off(beast::error_code ec) {
    if (backoff_ == kAcceptBackoffFirst)
      spdlog::warn("accept: {}; retrying every {}..{} ms until a connection closes", ec.message(),
                   kAcceptBackoffFirst.count(), kAcceptBackoffLast.count());
    backoff_timer_.expires_after(backoff_);
    backoff_ = std::min(backoff_ * 2, std::chrono::milliseconds(kAcceptBackoffLast));
    backoff_timer_.async_wait([self = shared_from_this()](beast::error_code wait_ec) {
      if (!wait_ec) self->accept();
    });
  }

  void admit(tcp::socket socket) {
    auto slot = Slot::take(ctx_.connections, ctx_.options.max_connections);
    if (!slot) return refuse(std::move(socket));
    // Responses and frames go out whole in one write each: Nagle would only hold a second
    // frame back until the client's (delayed) ACK of the first.
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    std::make_shared<HttpSession>(std::move(socket), ctx_, std::move(*slot))->start();
  }

  // Beyond the cap: one non-blocking write of a fixed 503 into the empty send buffer, then close.
  // No session, no timer, nothing read: the descriptor is free again at once.
  void refuse(tcp::socket socket) {
    static const std::string kBusy = [] {
      const std::string body =
          R"({"type":"about:blank","title":"Too many connections","status":503,)"
          R"("detail":"the server holds its maximum of open connections (--max-connections); )"
          R"(retry later"})";
      return "HTTP/1.1 503 Service Unavailable\r\nServer: lass\r\nConnection: close\r\n"
             "Retry-After: 5\r\nContent-Type: application/problem+json\r\nContent-Length: " +
             std::to_string(body.size()) + "\r\n\r\n" + body;
    }();
    beast::error_code ignored;
    socket.non_blocking(true, ignored);
    socket.write_some(net::buffer(kBusy), ignored);
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
    if (++refused_ % 1000 == 1)
      spdlog::warn("{} connection(s) refused: {} open (--max-connections)", refused_,
                   ctx_.options.max_connections);
  }

  net::io_context& ioc_;
  tcp::acceptor& acceptor_;
  Context& ctx_;
  net::steady_timer backoff_timer_;
  std::chrono::milliseconds backoff_ = kAcceptBackoffFirst;
  std::uint64_t refused_ = 0;
};

}  // namespace

std::string default_web_root() {
  return api::web_dir();
}

int serve(const ServerOptions& opts, std::ostream& out) {
  ServerOptions options = opts;
  if (options.workers <= 0)
    options.workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  storage::Store store(options.db);
  store.observe([](const storage::BatchReport& r) {
    auto& m = metrics::service();
    m.storage_write.observe(r.seconds);
    if (r.failed > 0) m.storage_errors.inc(static_cast<double>(r.failed));
  });
  // A live run's channel keeps what a client may lag behind, and at least the default.
  Hub hub(std::max(Hub::kDefaultKeepFrames, options.ws_max_lag + 1));
  RunManager runs(store, hub, options.workers, options.max_queue, options.faults,
                  options.client_runs);
  Routes routes(store, hub, runs, options);
  // Storage and validation off the I/O threads; as many as the workers, at least 4, so that a
  // few slow validations leave room for the archive's reads.
  const int blocking_threads = std::max(4, options.workers);
  net::thread_pool blocking(static_cast<std::size_t>(blocking_threads));
  Context ctx{options, store, hub, routes, blocking, {}, {}, {}, {}, {}};

  const int io_threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 2, 8);
  net::io_context ioc(io_threads);
  tcp::acceptor acceptor(ioc);
  const tcp::endpoint endpoint(net::ip::make_address(options.host), options.port);
  acceptor.open(endpoint.protocol());
  acceptor.set_option(net::socket_base::reuse_address(true));
  acceptor.bind(endpoint);
  acceptor.listen(net::socket_base::max_listen_connections);
  const auto bound = acceptor.local_endpoint();
  options.port = bound.port();  // Routes reads it: the Host and Origin a loopback server accepts
  std::make_shared<Acceptor>(ioc, acceptor, ctx)->accept();

  const std::string host = bound.address().is_v6() ? "[" + bound.address().to_string() + "]"
                                                   : bound.address().to_string();
  out << "listening on http://" << host << ":" << bound.port() << std::endl;
  spdlog::info(
      "lass serve {}: listening on http://{}:{}, archive {}, {} workers, {} I/O threads, "
      "{} blocking threads",
      api::code_version(), host, bound.port(), options.db, options.workers, io_threads,
      blocking_threads);
  if (!bound.address().is_loopback() && options.token.empty())
    spdlog::warn(
        "bound to {}, not loopback, without a token: Host and Origin are not checked, and anyone "
        "who reaches it may start, cancel and delete runs (--token-file, LASS_TOKEN)",
        host);
  if (store.interrupted_on_open() > 0)
    spdlog::warn("marked {} unfinished run(s) of a previous process interrupted",
                 store.interrupted_on_open());

  std::thread stopper;
  net::signal_set signals(ioc, SIGINT, SIGTERM);
  net::steady_timer grace(ioc);
  signals.async_wait([&](beast::error_code ec, int signal_number) {
    if (ec) return;
    spdlog::info("signal {}: stopping (runs in flight are interrupted)", signal_number);
    ctx.shutting_down = true;
    beast::error_code ignored;
    acceptor.close(ignored);
    // Joining the workers blocks: do it off the io threads, which keep serving meanwhile.
    stopper = std::thread([&] {
      runs.stop();
      routes.stop_sweeps();
      store.flush();
      net::post(ioc, [&] {
        std::vector<std::shared_ptr<WsSession>> live;
        {
          std::lock_guard lock(ctx.sessions_mutex);
          for (auto& w : ctx.sessions)
            if (auto s = w.lock()) live.push_back(std::move(s));
        }
        for (auto& s : live) s->shutdown();
        grace.expires_after(std::chrono::milliseconds(500));
        grace.async_wait([&](beast::error_code) { ioc.stop(); });
      });
    });
  });

  std::vector<std::thread> threads;
  for (int i = 1; i < io_threads; ++i) threads.emplace_back([&] { ioc.run(); });
  ioc.run();
  for (auto& t : threads) t.join();
  if (stopper.joinable()) stopper.join();
  blocking.join();  // requests in flight on the pool finish (their replies are dropped)
  runs.stop();
  routes.stop_sweeps();
  store.flush();
  spdlog::info("stopped");
  return 0;
}

}  // namespace lass::server
