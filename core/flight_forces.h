#pragma once
// FUN's pure steps over the flight state: the environment and forces of the present
// configuration (ATMOS3, AERO, propulsion, FAT) and one EOM step under given thrust loads.

#include "core/flight_state.h"
#include "core/propulsion.h"

namespace lass {

// ATMOS3 + AERO + FAT of the state's configuration and mass at the rigid-body state `x`.
Environment environment(const FlightContext& c, const FlightState& s, const RigidBodyState& x);
// The same, written into `en` (every member), which may be s.env itself: the minor cycle's own
// environment without a copy of the whole struct.
void environment(const FlightContext& c, const FlightState& s, const RigidBodyState& x,
                 Environment& en);

// Unlimited thrust of the state's configuration with its present gimbals, at `en`'s pressure.
ThrustSum unlimited_thrust(const FlightState& s, const Environment& en);

// One integration step of `x` (with the seed integrator's history `integ`) under `thrust_loads`
// plus the aerodynamic loads of `en` (RK4 re-evaluates the environment at its trial states).
void integrate(const FlightContext& c, const FlightState& s, RigidBodyState& x,
               SeedIntegrator& integ, const BodyLoads& thrust_loads, const Environment& en,
               double dt);

// The propulsion of one minor cycle: the thrust that flies it and whether the engines go out
// inside it, and why.
enum class CutoffCause { kNone, kDepletion, kInsertion, kAbortTgo };
struct ThrustStep {
  BodyLoads thrust;
  double mass_flow_slug_s = 0;
  double throttle = 0;                     // EPT times the cut-off fraction
  double unlimited_thrust_accel_fps2 = 0;  // for guidance's next cycle
  bool limited = false;                    // the acceleration limit throttled the engines
  CutoffCause cutoff = CutoffCause::kNone;
  double fraction = 1.0;  // of the step flown with thrust
  // The insertion test's full-thrust step of this very state, flown already: the step itself
  // when the thrust is not cut (fraction 1), not integrated twice.
  std::optional<RigidBodyState> full_step;
  std::optional<SeedIntegrator> full_step_seed;
};
// `insertion` is updated by the velocity test of 5.1 while the orbiter burns to insertion.
ThrustStep thrust_step(const FlightContext& c, const FlightState& s, InsertionTest& insertion);

}  // namespace lass
