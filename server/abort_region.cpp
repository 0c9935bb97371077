#include "server/abort_region.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "api/result_strings.h"
#include "core/abort_modes.h"
#include "core/sequencing_tolerances.h"

namespace lass::server {

using nlohmann::json;

namespace {

// Each mode's candidate to report: the one choose_candidate picks among that mode's (nullopt:
// the decision flew none of it, e.g. no site ahead yet).
std::optional<AbortCandidate> best_of(const AbortDecision& d, AbortMode mode) {
  std::vector<AbortCandidate> own;
  for (const AbortCandidate& c : d.candidates)
    if (c.config.mode == mode) own.push_back(c);
  if (own.empty()) return std::nullopt;
  return own[choose_candidate(own)];
}

bool available(const std::optional<AbortCandidate>& c) {
  return c && c->outcome == AbortOutcome::kSuccess;
}

json site_of(const AbortCandidate& c) {
  return c.config.mode == AbortMode::kOrbit ? json(nullptr) : json(c.config.site_name);
}

json margin_json(double m) {
  return std::isfinite(m) ? json(m) : json(nullptr);
}

json mode_json(AbortMode mode, const std::optional<AbortCandidate>& c) {
  if (!c)
    return {{"mode", api::to_string(mode)},
            {"site_name", nullptr},
            {"available", false},
            {"outcome", nullptr},
            {"outcome_reason", "no candidate of this mode here"},
            {"margin", nullptr}};
  return {{"mode", api::to_string(mode)},        {"site_name", site_of(*c)},
          {"available", available(c)},           {"outcome", api::to_string(c->outcome)},
          {"outcome_reason", c->outcome_reason}, {"margin", margin_json(c->margin)}};
}

std::string margin_text(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", m);
  return buf;
}

// "<site>" or "abort to orbit": what a detail names.
std::string target_text(const AbortCandidate& c) {
  return c.config.mode == AbortMode::kOrbit ? "abort to orbit" : c.config.site_name;
}

std::string lost_text(const std::optional<AbortCandidate>& c) {
  if (!c) return "no candidate of this mode";
  return "best " + target_text(*c) + ": " + api::to_string(c->outcome) + ", " + c->outcome_reason;
}

}  // namespace

AbortConfig evaluation_request(const AbortConfig& block, bool orbiter_burning) {
  AbortConfig a = block;
  a.mode = AbortMode::kAuto;
  a.failure = orbiter_burning ? AbortFailure::kOrbiterEngineOut : AbortFailure::kBoosterShutdown;
  return a;
}

double next_evaluation_t(double t_s, double realtime_factor, double cost_s) {
  constexpr double kMaxWallShare = 0.5;
  const double wanted_s = realtime_factor * cost_s / kMaxWallShare;  // simulated s per evaluation
  const double steps = std::max(1.0, std::ceil(wanted_s / kArdIntervalS));
  return t_s + steps * kArdIntervalS;
}

AbortRegion::Update AbortRegion::update(double t_s, AbortFailure failure, const AbortDecision& d) {
  Update u;
  std::array<std::optional<AbortCandidate>, kReportedModes.size()> best;
  std::array<bool, kReportedModes.size()> now{};
  json modes = json::array();
  for (std::size_t i = 0; i < kReportedModes.size(); ++i) {
    best[i] = best_of(d, kReportedModes[i]);
    now[i] = available(best[i]);
    modes.push_back(mode_json(kReportedModes[i], best[i]));
  }
  json pick = nullptr;
  if (!d.candidates.empty()) {
    const AbortCandidate& p = d.candidates[d.chosen];
    pick = {{"mode", api::to_string(p.config.mode)}, {"site_name", site_of(p)}};
  }
  u.frame = {{"type", "abort_modes"},
             {"t_s", t_s},
             {"failure", api::to_string(failure)},
             {"modes", std::move(modes)},
             {"pick", pick}};

  if (last_) {
    enum { kLs, kDr, kOrbit };
    const auto& was = *last_;
    auto event = [&](const char* kind, std::string detail) {
      u.events.push_back({t_s, kind, std::move(detail)});
    };
    if (was[kLs] && !now[kLs])
      event("negative_return", "negative return: a return to the launch site no longer succeeds (" +
                                   lost_text(best[kLs]) + ")");
    if (!was[kDr] && now[kDr])
      event("first_downrange", "first downrange: " + target_text(*best[kDr]) +
                                   " succeeds (margin " + margin_text(best[kDr]->margin) + ")");
    if (!was[kOrbit] && now[kOrbit])
      event("press_to_orbit", "press to orbit: an abort to orbit succeeds (margin " +
                                  margin_text(best[kOrbit]->margin) + ")");
    if (was[kDr] && !now[kDr])
      event("last_downrange",
            "last downrange: no downrange site succeeds any longer (" + lost_text(best[kDr]) + ")");
  }
  last_ = now;
  return u;
}

LiveAbortRegion::LiveAbortRegion(const AbortConfig& block, double realtime_factor)
    : block_(block),
      realtime_factor_(realtime_factor),
      next_t_s_(realtime_factor > 0 ? kArdIntervalS : std::numeric_limits<double>::infinity()) {}

LiveAbortRegion::~LiveAbortRegion() {
  if (running_.valid()) running_.wait();
}

std::optional<AbortRegion::Update> LiveAbortRegion::poll(const Simulation& sim,
                                                         bool orbiter_burning) {
  using Clock = std::chrono::steady_clock;
  std::optional<AbortRegion::Update> out;
  if (running_.valid() && running_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    const AbortDecision d = running_.get();  // rethrows what the evaluation threw
    const double cost_s = std::chrono::duration<double>(Clock::now() - running_since_).count();
    next_t_s_ = next_evaluation_t(running_t_s_, realtime_factor_, cost_s);
    // A late answer (a loaded machine) does not shift the grid: the next point of it ahead.
    while (next_t_s_ < sim.time_s() - kScheduleToleranceS) next_t_s_ += kArdIntervalS;
    if (!sim.abort_commanded()) out = region_.update(running_t_s_, running_failure_, d);
  }
  const double t = sim.time_s();
  if (!running_.valid() && t >= next_t_s_ - kScheduleToleranceS && sim.powered_flight() &&
      !sim.abort_commanded()) {
    const AbortConfig request = evaluation_request(block_, orbiter_burning);
    std::shared_ptr<const Simulation> fork = sim.fork(block_);  // the state now, a value
    running_t_s_ = t;
    running_failure_ = request.failure;
    running_since_ = Clock::now();
    running_ = std::async(std::launch::async,
                          [fork, request] { return fork->evaluate_abort_modes(request); });
  }
  return out;
}

}  // namespace lass::server
