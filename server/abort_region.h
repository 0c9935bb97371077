#pragma once
// The live Abort Region Determinator of a paced run (docs/api.md, "Live abort modes"): while
// powered flight lasts and no abort is commanded, the worker asks the core's determinator
// (Simulation::evaluate_abort_modes) which abort modes would succeed if an abort were commanded
// now, and streams the answer as an `abort_modes` frame: each mode's best candidate and the pick.
// When a mode's availability changes between two frames, a run event marks the boundary, as the
// Shuttle's abort-region calls did (negative return, press to orbit, ...). These events are the
// service's, not the flight's: they go to the store and the stream, never into the result.
//
// An evaluation flies 9 to 29 candidates (0.02 to 0.15 s of CPU): it runs on a fork of the run
// (a copy of its state) in a thread of its own, so the worker keeps its pace and streams no burst
// of frames afterwards; the worker publishes the answer between two major cycles.

#include <array>
#include <chrono>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/scenario.h"
#include "core/sequencer.h"
#include "core/simulation_result.h"

namespace lass::server {

// Simulated seconds between two evaluations of a paced run (the least; see next_evaluation_t).
inline constexpr double kArdIntervalS = 4.0;

// The request of one evaluation: the run's abort block (its settings and candidate sites) with
// mode auto and the failure of the present phase — booster shutdown until the orbiter burns,
// then an orbiter engine out.
AbortConfig evaluation_request(const AbortConfig& block, bool orbiter_burning);

// When the next evaluation is due after one at `t_s` that took `cost_s` of wall time in a run
// paced at `realtime_factor` (> 0): kArdIntervalS later, or the next multiple of it that keeps
// the evaluations within half the pace's wall time (a run at 50x real time cannot afford one
// every 4 s when one costs 0.15 s: it would keep a core busy).
double next_evaluation_t(double t_s, double realtime_factor, double cost_s);

// The modes a frame reports, in its order.
inline constexpr std::array<AbortMode, 3> kReportedModes = {
    AbortMode::kLaunchSite, AbortMode::kDownrange, AbortMode::kOrbit};

class AbortRegion {
 public:
  struct Update {
    nlohmann::json frame;       // {type: abort_modes, t_s, failure, modes, pick}
    std::vector<Event> events;  // availability changes since the previous frame
  };
  // The frame of one decision at `t_s` and the events its availability causes.
  Update update(double t_s, AbortFailure failure, const AbortDecision& d);

 private:
  std::optional<std::array<bool, kReportedModes.size()>> last_;  // the previous frame's
};

// The determinator of one paced run, polled by its worker between major cycles.
class LiveAbortRegion {
 public:
  // realtime_factor 0 (unpaced): never evaluates.
  LiveAbortRegion(const AbortConfig& block, double realtime_factor);
  ~LiveAbortRegion();  // waits for an evaluation in flight (a fraction of a second)
  // Starts an evaluation of the present state when one is due (powered flight, no abort
  // commanded) and none is in flight; returns the update of one that has finished, unless an
  // abort was commanded meanwhile (its advice is stale then).
  std::optional<AbortRegion::Update> poll(const Simulation& sim, bool orbiter_burning);

 private:
  AbortConfig block_;
  double realtime_factor_;
  double next_t_s_;
  AbortRegion region_;
  std::future<AbortDecision> running_;  // the evaluation in flight, if valid()
  double running_t_s_ = 0;
  AbortFailure running_failure_ = AbortFailure::kBoosterShutdown;
  std::chrono::steady_clock::time_point running_since_;
};

}  // namespace lass::server
