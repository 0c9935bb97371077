#pragma once
// The live Abort Region Determinator of a paced run (docs/api.md, "Live abort modes"): while
// powered flight lasts and no abort is commanded, the worker asks the core's determinator
// (Simulation::evaluate_abort_modes) which abort modes would succeed if an abort were commanded
// now, and streams the answer as an `abort_modes` frame: each mode's best candidate and the pick.
// When a mode's availability changes between two frames, a run event marks the boundary, as the
// Shuttle's abort-region calls did (negative return, press to orbit, ...). These events are the
// service's, not the flight's: they go to the store and the stream, never into the result.
//
// Pure functions and one small state (the last frame's availability); the worker owns the
// Simulation and calls them.

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/scenario.h"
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
// every 4 s when one costs 0.15 s; it would fall behind its pace).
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

}  // namespace lass::server
