#pragma once
// The route table of the HTTP API: method + path pattern -> handler. A pattern is a path of
// literal segments and `{name}` segments, which match any one decoded segment and are handed to
// the handler in order. A path that matches a pattern under another method is a 405 whose Allow
// header lists the table's methods for it; no pattern at all is a 404.

#include <functional>
#include <string>
#include <vector>

#include "server/http_util.h"

namespace lass::server {

// Where a handler runs: on the Asio I/O thread (cheap, no storage, no simulation), or on the
// blocking pool (storage reads and commits, validation that flies a launch).
enum class Exec { kIoThread, kBlockingPool };

struct Call {
  const Request& req;
  const Target& target;
  const std::vector<std::string>& params;  // the `{name}` segments, in order
  const std::string& client;               // the remote address (the fair run queue's key)
};

using Handler = std::function<Response(const Call&)>;

struct Route {
  http::verb method;
  std::vector<std::string> pattern;  // segments; "{...}" captures
  Handler handler;
  Exec exec;
  std::string text;  // the pattern as added ("/api/runs/{id}"): the metrics' route label
};

class Router {
 public:
  void add(http::verb method, const std::string& pattern, Handler handler,
           Exec exec = Exec::kBlockingPool);
  // The route of a request (HEAD takes GET's), its captures in `params`; throws HttpError 404/405.
  const Route& match(http::verb method, const Target& target,
                     std::vector<std::string>& params) const;
  // The pattern of the first route whose path matches, under any method (nullptr: none).
  const std::string* pattern(const Target& target) const;

 private:
  std::vector<Route> routes_;
};

}  // namespace lass::server
