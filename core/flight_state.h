#pragma once
// The flight of one LASS run split the way Drake splits a system from its context: FlightContext
// is what a run is flown with and never changes (vehicle, scenario, INITIA's solution), and
// FlightState is everything FUN changes, one copyable value. A copy of the state is a fork of the
// run: it flies on exactly as the original would (Simulation::fork, the abort sweep).

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cstdint>
#include <optional>
#include <span>

#include "core/abort_guidance.h"
#include "core/aero.h"
#include "core/atmosphere.h"
#include "core/autopilot_conventional.h"
#include "core/autopilot_ideal.h"
#include "core/eom.h"
#include "core/guidance.h"
#include "core/initia.h"
#include "core/monitors.h"
#include "core/scenario.h"
#include "core/sequencing_tolerances.h"
#include "core/simulation_result.h"
#include "core/vehicle.h"

namespace lass {

struct FlightContext {
  const Vehicle* vehicle = nullptr;
  LaunchScenario sc;
  InitiaResult init;
  GravityField gravity;
  Eigen::Vector3d pole_unit = Eigen::Vector3d::UnitZ();  // earth's axis, platform
  double launch_azimuth_rad = 0;
  int minor_per_major = 5;
};

// The environment and loads of one configuration at one state (ATMOS3 + AERO + FAT).
struct Environment {
  double altitude_ft = 0;
  AtmosphereSample atmosphere;
  AeroOutput aero;
  MassPoint mass;
  // EB = C_bp^T at `euler`, the attitude this environment was evaluated at (AERO's C_bp, reused
  // by EOM at the same state instead of being rebuilt).
  EulerAngles euler;
  EulerTrig euler_trig;  // of `euler`: also EOM's Euler rates at this state
  Eigen::Matrix3d body_to_platform = Eigen::Matrix3d::Identity();
  // Whether `e` is the attitude this was evaluated at, to the bit (then euler_trig and
  // body_to_platform are e's, exactly as built anew).
  bool evaluated_at(const EulerAngles& e) const {
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    return bits(e.theta_rad) == bits(euler.theta_rad) && bits(e.psi_rad) == bits(euler.psi_rad) &&
           bits(e.phi_rad) == bits(euler.phi_rad);
  }
  // The table segments of the last evaluation, where the next one's searches start (any value
  // gives the same results).
  Table2D::Hint aero_hint;
  std::size_t mass_hint = 0;
  std::size_t atmosphere_layer_hint = 0;  // ATMOS3's table (atmos3_tabulated)
  std::size_t surface_hint = 0;           // the aerosurfaces' Mach segment (core/aero_surfaces.h)
};

// The insertion cut-off test of 5.1 (sticky once the velocity is reached within a step).
struct InsertionTest {
  bool velocity_reached = false;  // a full-thrust step reached the target |V|
  double cutoff_fraction = 1.0;   // of that step's thrust that brings |V| to the target
};

struct FlightState {
  FlightState(LaunchGuidance g, IdealAutopilot i, ConventionalAutopilot c)
      : guidance(std::move(g)), ideal(std::move(i)), conventional(std::move(c)) {}

  double t = 0;
  RigidBodyState body;
  SeedIntegrator seed;

  // Configuration and propulsion.
  Phase phase = Phase::kBoost;
  const Configuration* cfg = nullptr;  // into the context's vehicle
  double z_cf_ft = 0;                  // mean engine Z of cfg
  bool engines_on = true;
  double mass_slug = 0;
  double propellant_slug = 0;  // of the burning stage
  double throttle = 1.0;
  // P_E(i) of 5.7.3.1 once an orbiter engine has failed (abort failure orbiter_engine_out); before
  // that every engine runs and the thrust sums take no factors (bit-identical to the seed's).
  bool engine_out = false;
  std::array<double, kMaxEngines> engine_factor{};
  // engine_groups(cfg->engines, engine_factors(*this)): formed when cfg or the factors change.
  EngineGroups engine_groups;
  double unlimited_thrust_accel_fps2 = 0;
  double thrust_accel_fps2 = 0;
  double accel_g = 0;
  Environment env;  // always the environment of the present state

  // Guidance and control.
  LaunchGuidance guidance;
  IdealAutopilot ideal;
  ConventionalAutopilot conventional;
  GuidanceOutput cmd;
  AutopilotOutput ap;
  std::optional<AbortGuidance> abort_guidance;  // from the abort command on
  AbortGuidanceOutput abort_cmd;

  // Sequencing.
  double cutoff_t = 0, separation_t = 0;
  std::optional<double> insertion_t;
  std::optional<double> abort_cutoff_at_s;  // ABGUID's scheduled cut-off (T_GO < 1 s)
  InsertionTest insertion;
  bool thrust_limit_seen = false, eguidance_seen = false, closed_loop_seen = false;
  bool abort_commanded = false;
  // The determinator's decision (mode auto), made just before the abort is commanded; moved into
  // the abort summary by the command.
  std::optional<AbortDecision> abort_decision;
  bool dump_started = false, dump_ended = false;  // the propellant dump after an abort cut-off
  bool energy_before_glide_seen = false;          // the terminal energy reached outside a glide
  double settle_until_s = 0;                      // attitude-error peaks count as settled from here
  double next_sample_t = 0;
  LossOfControlMonitor loss_of_control;
  bool finished = false;

  SimulationResult result;
};

// The engine factors to hand the thrust sums: the data set's thrust factors (empty: all 1) while
// every engine runs.
inline std::span<const double> engine_factors(const FlightState& s) {
  if (!s.engine_out) return s.cfg->engines.thrust_factor;
  return {s.engine_factor.data(), static_cast<std::size_t>(s.cfg->engines.count())};
}

}  // namespace lass
