#pragma once
// FUN, the master simulation control (5.1): INITIA once, then each major cycle GUIDAN (1 Hz)
// followed by AERO, EOM and the autopilot five times (5 Hz); booster cut-off at propellant
// depletion (M_CO), separation KC11 later, orbiter ignition KC12 after that, the insertion
// cut-off on the velocity test of 5.1 timed inside the minor cycle, a post-insertion coast, and
// termination on ground impact, time limit or loss of control.
//
// A Simulation is stepped one major cycle at a time so that a server can stream it; run() steps
// it to the end. Deterministic: the same inputs give bit-identical results. It holds a
// FlightContext and a FlightState (core/flight_state.h); the loop is core/sequencer.cpp.

#include <functional>
#include <memory>
#include <string>

#include "core/scenario.h"
#include "core/simulation_result.h"
#include "core/vehicle.h"

namespace lass {

class Simulation {
 public:
  Simulation(const Vehicle& vehicle, const LaunchScenario& scenario);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Called for each sample and event as they are produced (optional).
  std::function<void(const Sample&)> on_sample;
  std::function<void(const Event&)> on_event;
  // false: samples go only to on_sample and result().samples stays empty, so a long run holds
  // no sample history (a server streams and stores them; a sweep needs none). Results are
  // otherwise identical. Set before the first step; a fork starts with true.
  bool keep_samples = true;

  bool done() const;
  double time_s() const;
  void step_major();  // one guidance cycle with its minor cycles
  const SimulationResult& result() const;
  SimulationResult run();  // to the end

  // A copy of this run at its present state (a copy of the flight state value) that flies on
  // with `abort` as the scenario's abort block (callbacks are not copied). Until its abort time a
  // run does not read the abort block, so forked before abort.time_s, and before any abort is
  // commanded, the copy ends exactly as a run of the scenario with that block flown from liftoff:
  // an abort sweep flies the shared part once (api/sweep.cpp).
  std::unique_ptr<Simulation> fork(const AbortConfig& abort) const;
  bool abort_commanded() const;

  // The abort-mode determinator (core/abort_modes.h) at the present state: every candidate block
  // of abort_candidates(request, here) flown to its end in fast time on a copy of the state, as
  // if commanded now, and the one choose_candidate picks. Leaves this run as it was. A mode
  // `auto` abort makes this decision itself when its time comes and flies the pick.
  AbortDecision evaluate_abort_modes(const AbortConfig& request) const;

  // Powered flight: from liftoff to the insertion (or abort) cut-off.
  bool powered_flight() const;
  // Commands `abort` now (at the next major cycle; mode auto decides then): an abort called
  // during the flight, not at a preselected time. Empty when accepted; otherwise why not (powered
  // flight has ended, an abort is already commanded, an orbiter engine cannot fail before the
  // orbiter's ignition), and nothing changed.
  std::string command_abort_now(AbortConfig abort);

 private:
  struct Impl;
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Convenience: one whole run.
SimulationResult simulate(const Vehicle& vehicle, const LaunchScenario& scenario);

}  // namespace lass
