// Every way a LASS run ends, end to end through the sequencer: the nominal scenario changed just
// enough to reach each termination reason, with the status and the events it must give.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "api/scenario_json.h"
#include "core/constants.h"
#include "core/post_burnout.h"
#include "core/sequencer.h"

namespace lass {
namespace {

api::LoadedScenario builtin(const char* name = "nominal") {
  return api::scenario_from_json(api::builtin_scenario(name), name);
}

SimulationResult fly(const api::LoadedScenario& sc) {
  return simulate(sc.vehicle, sc.scenario);
}

bool has_event(const SimulationResult& r, const std::string& kind) {
  for (const Event& e : r.events)
    if (e.kind == kind) return true;
  return false;
}

// The run ended as `reason` says, and said so last.
void expect_end(const SimulationResult& r, TerminationReason reason, RunStatus status) {
  EXPECT_EQ(r.termination_reason, reason) << to_string(r.termination_reason);
  EXPECT_EQ(r.status, status);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().kind, "end");
  EXPECT_EQ(r.events.back().detail, to_string(reason));
  EXPECT_EQ(r.events.back().t_s, r.end_t_s);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_EQ(r.samples.back().t_s, r.end_t_s);  // the final state is sampled
}

TEST(Termination, CoastComplete) {
  const api::LoadedScenario sc = builtin();
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kCoastComplete, RunStatus::kCompleted);
  ASSERT_TRUE(r.insertion);
  // The coast runs its length from the step that held the cut-off (the event is back-dated to
  // the cut-off inside that step).
  const double step_end =
      std::ceil(r.insertion->t_s / sc.scenario.minor_step_s - 1e-6) * sc.scenario.minor_step_s;
  EXPECT_NEAR(r.end_t_s, step_end + sc.scenario.post_insertion_coast_s, 1e-6);
}

TEST(Termination, TimeLimit) {
  api::LoadedScenario sc = builtin();
  sc.scenario.max_time_s = 100.0;
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kTimeLimit, RunStatus::kFailed);
  EXPECT_DOUBLE_EQ(r.end_t_s, 100.0);
  EXPECT_FALSE(r.insertion);
}

TEST(Termination, PropellantDepletedBeforeInsertion) {
  api::LoadedScenario sc = builtin();
  sc.vehicle.orbiter_propellant_weight_lb *= 0.2;
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kPropellantDepleted, RunStatus::kFailed);
  EXPECT_TRUE(has_event(r, "orbiter_depletion"));
  EXPECT_TRUE(has_event(r, "orbiter_ignition"));
  EXPECT_FALSE(r.insertion);
  EXPECT_EQ(r.samples.back().fuel_remaining_lb, 0.0);
}

TEST(Termination, GroundImpact) {
  // The booster burns a few seconds, and the orbiter does not ignite before the stack is down.
  api::LoadedScenario sc = builtin();
  sc.vehicle.booster_propellant_weight_lb *= 0.01;
  sc.scenario.ignition_delay_s = 1000.0;
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kGroundImpact, RunStatus::kFailed);
  EXPECT_TRUE(has_event(r, "booster_cutoff"));
  EXPECT_FALSE(has_event(r, "orbiter_ignition"));
  EXPECT_LT(r.samples.back().altitude_ft, 0.0);
  EXPECT_GT(r.end_t_s, 5.0);
}

TEST(Termination, LossOfControl) {
  // A limit no autopilot holds: the pitch-over's error stays beyond it without closing.
  api::LoadedScenario sc = builtin();
  sc.scenario.loss_of_control_error_rad = 1e-4 * kDegToRad;
  sc.scenario.loss_of_control_persist_s = 1.0;
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kLossOfControl, RunStatus::kFailed);
  EXPECT_LT(r.end_t_s, 100.0);
}

TEST(Termination, NonFiniteState) {
  // A gravitational parameter that is not a number poisons the first step.
  api::LoadedScenario sc = builtin();
  sc.scenario.max_time_s = 50.0;
  sc.vehicle.orbiter_dry_weight_lb = std::numeric_limits<double>::quiet_NaN();
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kNonFiniteState, RunStatus::kFailed);
}

// An abort with a glide window that admits any attitude: the seed's energy test alone decides,
// as before the glide rule.
api::LoadedScenario with_any_glide(const char* name) {
  api::LoadedScenario sc = builtin(name);
  OrbiterLimits& open = sc.vehicle.orbiter_limits;
  open.min_glide_alpha_deg = open.min_glide_flight_path_deg = -180;
  open.max_glide_alpha_deg = open.max_glide_flight_path_deg = 180;
  return sc;
}

TEST(Termination, TerminalEnergyStateOfAnAbort) {
  // The downrange abort: with the aerodynamics over the whole attitude envelope the default
  // return to the launch site departs while held tail-first at q ~150 psf before its cut-off.
  const SimulationResult r = fly(with_any_glide("abort-downrange"));
  expect_end(r, TerminationReason::kTerminalEnergyState, RunStatus::kCompleted);
  ASSERT_TRUE(r.abort && r.abort->cutoff_t_s);
  EXPECT_TRUE(r.abort->terminal_reached);
  EXPECT_GE(r.abort->terminal_t_s, *r.abort->cutoff_t_s);
  EXPECT_NE(r.abort->outcome, AbortOutcome::kPending);
}

// With the vehicle's glide window the state where the energy test alone ends the downrange abort
// counts only if it is a glide; if not (tail-first, climbing), PBC flies on from there (one
// terminal_energy_outside_glide event at that time) and a later terminal state is a glide.
TEST(Termination, TheTerminalStateIsFlownAsAGlide) {
  const SimulationResult seed_rule = fly(with_any_glide("abort-downrange"));
  ASSERT_TRUE(seed_rule.abort && seed_rule.abort->terminal_reached);
  const api::LoadedScenario sc = builtin("abort-downrange");
  const OrbiterLimits& lim = sc.vehicle.orbiter_limits;
  const SimulationResult r = fly(sc);
  ASSERT_TRUE(r.abort && r.abort->cutoff_t_s);
  int outside = 0;
  for (const Event& e : r.events)
    if (e.kind == "terminal_energy_outside_glide") {
      ++outside;
      EXPECT_EQ(e.t_s, seed_rule.abort->terminal_t_s);  // where the energy test alone ended it
    }
  if (in_glide(lim, seed_rule.abort->terminal_alpha_rad,
               seed_rule.abort->terminal_relative_flight_path_rad)) {
    EXPECT_EQ(outside, 0);
    EXPECT_EQ(r.abort->terminal_t_s, seed_rule.abort->terminal_t_s);
  } else {
    EXPECT_EQ(outside, 1);
    EXPECT_GT(r.end_t_s, seed_rule.end_t_s);  // PBC flew on
    EXPECT_FALSE(r.abort->terminal_reached &&
                 r.abort->terminal_t_s == seed_rule.abort->terminal_t_s);
  }
  if (r.abort->terminal_reached) {
    EXPECT_TRUE(
        in_glide(lim, r.abort->terminal_alpha_rad, r.abort->terminal_relative_flight_path_rad));
  }
}

TEST(Termination, AnAbortRunCompletesWhateverEndedIt) {
  api::LoadedScenario sc = builtin("abort-launch-site");
  sc.scenario.max_time_s = sc.scenario.abort.time_s + 20.0;
  const SimulationResult r = fly(sc);
  expect_end(r, TerminationReason::kTimeLimit, RunStatus::kCompleted);
  ASSERT_TRUE(r.abort);
  EXPECT_EQ(r.abort->outcome, AbortOutcome::kLoss);
  EXPECT_EQ(r.abort->outcome_reason, "no terminal state within the time limit");
}

// A fuel cut-off burns the orbiter's propellant to depletion inside its step: none is left, and
// nothing is dumped (the step's rounding once left a few 1e-12 slug, which started and ended a
// "0.0 lb" dump in the same cycle).
TEST(AbortDump, AFuelCutoffLeavesNothingToDump) {
  const SimulationResult r = fly(builtin("abort-launch-site"));
  ASSERT_TRUE(r.abort && r.abort->cutoff_t_s);
  ASSERT_EQ(r.abort->cutoff_reason, CutoffReason::kFuel);
  for (const Event& e : r.events) {
    EXPECT_NE(e.kind, "propellant_dump_start") << e.t_s << " " << e.detail;
    EXPECT_NE(e.kind, "propellant_dump_end") << e.t_s;
  }
  for (const Sample& s : r.samples) {
    if (s.t_s > *r.abort->cutoff_t_s) {
      EXPECT_EQ(s.fuel_remaining_lb, 0.0) << s.t_s;
    }
  }
}

// After a T_GO cut-off with propellant aboard the orbiter dumps it at the vehicle's rate: the
// weight falls by the rate between the coast samples, stops at the dry weight when none is left,
// and mass and propellant fall together (FAT reads the lighter orbiter's CG and inertias).
TEST(AbortDump, PropellantIsDumpedAtTheRateAfterTheCutoff) {
  api::LoadedScenario sc = builtin("abort-downrange");
  const SimulationResult r = fly(sc);
  ASSERT_TRUE(r.abort && r.abort->cutoff_t_s);
  ASSERT_EQ(r.abort->cutoff_reason, CutoffReason::kTgo);
  const double rate = sc.vehicle.orbiter_limits.dump_rate_lb_s;
  const double dry = sc.vehicle.orbiter_dry_weight_lb;
  double start = -1, end = -1;
  for (const Event& e : r.events) {
    if (e.kind == "propellant_dump_start") start = e.t_s;
    if (e.kind == "propellant_dump_end") end = e.t_s;
  }
  EXPECT_NEAR(start, *r.abort->cutoff_t_s, sc.scenario.minor_step_s + 1e-9);
  const Sample* prev = nullptr;
  int falling = 0, emptied = 0;
  for (const Sample& s : r.samples) {
    if (s.phase != Phase::kAbortCoast || s.t_s <= start) continue;
    EXPECT_NEAR(s.weight_lb, dry + s.fuel_remaining_lb, 1e-6 * dry) << s.t_s;
    if (prev && prev->fuel_remaining_lb > 0 && s.fuel_remaining_lb > 0) {
      EXPECT_NEAR(prev->weight_lb - s.weight_lb, rate * (s.t_s - prev->t_s), 1e-3) << s.t_s;
      ++falling;
    }
    if (prev && prev->fuel_remaining_lb == 0) {
      EXPECT_EQ(s.weight_lb, prev->weight_lb) << "nothing left to dump at " << s.t_s;
      ++emptied;
    }
    prev = &s;
  }
  EXPECT_GT(falling, 10);
  ASSERT_GE(end, start) << "the dump ends before the run does";
  EXPECT_GT(emptied, 0);
}

TEST(Termination, InitiaFailure) {
  // An inclination below the pad's latitude has no launch azimuth; INITIA reports it.
  api::LoadedScenario sc = builtin();
  sc.scenario.inclination_rad = 5.0 * kDegToRad;
  sc.scenario.launch_azimuth_rad.reset();
  Simulation sim(sc.vehicle, sc.scenario);
  EXPECT_TRUE(sim.done());
  const SimulationResult& r = sim.result();
  EXPECT_EQ(r.termination_reason, TerminationReason::kInitiaFailed);
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_FALSE(r.initia_error.empty());
  EXPECT_TRUE(r.events.empty());
}

}  // namespace
}  // namespace lass
