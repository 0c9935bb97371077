#pragma once
// `lass serve`: the HTTP/WebSocket front (Boost.Beast over Asio) of the run archive and the
// worker pool. Every connection runs on its own strand with at most one write in flight; idle
// connections time out; bodies past api::kRequestLimits.body_bytes (1 MiB) get 413, answered
// before the body is read. Storage and validation run on a blocking pool, off the I/O threads.
// SIGINT/SIGTERM: stop accepting, interrupt running runs (marked `interrupted`), close
// WebSockets with 1012, flush the store, return 0.

#include <ostream>
#include <string>

#include "api/request_json.h"
#include "server/routes.h"

namespace lass::server {

inline constexpr std::size_t kBodyLimit = api::kRequestLimits.body_bytes;  // larger: 413

// The dashboard's folder, api::web_dir(): LASS_WEB_DIR, the installed share/lass/web, or web/.
std::string default_web_root();

// Runs until a signal; prints "listening on http://HOST:PORT" as the first line of `out`.
// Returns the process exit status.
int serve(const ServerOptions& options, std::ostream& out);

}  // namespace lass::server
