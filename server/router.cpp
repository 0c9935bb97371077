#include "server/router.h"

#include <sstream>

namespace lass::server {

namespace {

bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& segments,
             std::vector<std::string>& params) {
  if (pattern.size() != segments.size()) return false;
  params.clear();
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i].size() > 1 && pattern[i].front() == '{')
      params.push_back(segments[i]);
    else if (pattern[i] != segments[i])
      return false;
  }
  return true;
}

}  // namespace

void Router::add(http::verb method, const std::string& pattern, Handler handler, Exec exec) {
  std::vector<std::string> segments;
  std::stringstream ss(pattern);
  for (std::string seg; std::getline(ss, seg, '/');)
    if (!seg.empty()) segments.push_back(seg);
  routes_.push_back({method, std::move(segments), std::move(handler), exec, pattern});
}

const Route& Router::match(http::verb method, const Target& target,
                           std::vector<std::string>& params) const {
  const http::verb wanted = method == http::verb::head ? http::verb::get : method;
  std::string allow;
  for (const auto& r : routes_) {
    if (!matches(r.pattern, target.segments, params)) continue;
    if (r.method == wanted) return r;
    allow += (allow.empty() ? "" : ", ") + std::string(http::to_string(r.method));
  }
  if (allow.empty()) not_found("no route for " + target.path);
  throw HttpError{
      http::status::method_not_allowed, "Method not allowed",
      std::string(http::to_string(method)) + " is not allowed here (allowed: " + allow + ")",
      nullptr, allow};
}

const std::string* Router::pattern(const Target& target) const {
  std::vector<std::string> params;
  for (const auto& r : routes_)
    if (matches(r.pattern, target.segments, params)) return &r.text;
  return nullptr;
}

}  // namespace lass::server
