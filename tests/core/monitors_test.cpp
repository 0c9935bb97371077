// FUN's termination monitors one by one, on constructed states: each fires on its condition and
// not short of it.
#include "core/monitors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/abort_outcome.h"
#include "core/constants.h"

namespace lass {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RigidBodyState state_at(double altitude_ft) {
  RigidBodyState s;
  s.position_ft = Eigen::Vector3d(20.9e6 + altitude_ft, 0, 0);
  s.velocity_fps = Eigen::Vector3d(0, 1000, 0);
  return s;
}

TEST(Monitors, NonFiniteStateOnAnyNaNOrInfinity) {
  EXPECT_FALSE(non_finite_state(state_at(1000), 1000));
  RigidBodyState s = state_at(1000);
  s.position_ft.y() = kNaN;
  EXPECT_TRUE(non_finite_state(s, 1000));
  s = state_at(1000);
  s.velocity_fps.z() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(non_finite_state(s, 1000));
  s = state_at(1000);
  s.body_rates_rad_s.x() = kNaN;
  EXPECT_TRUE(non_finite_state(s, 1000));
  EXPECT_TRUE(non_finite_state(state_at(1000), kNaN));
}

TEST(Monitors, GroundImpactBelowZeroAfterTheLiftoffClearance) {
  EXPECT_TRUE(ground_impact(6.0, -1.0));
  EXPECT_FALSE(ground_impact(6.0, 0.0));
  EXPECT_FALSE(ground_impact(6.0, 10.0));
  // On the pad (which may sit below the ellipsoid) the test waits for the clearance time.
  EXPECT_FALSE(ground_impact(kLiftoffClearanceS, -50.0));
  EXPECT_FALSE(ground_impact(1.0, -50.0));
  EXPECT_FALSE(ground_impact(6.0, kNaN));  // the non-finite monitor's case
}

TEST(Monitors, CoastCompleteOnlyAfterInsertionAndTheCoast) {
  EXPECT_FALSE(coast_complete(500.0, std::nullopt, 60.0));
  EXPECT_FALSE(coast_complete(559.8, 500.0, 60.0));
  EXPECT_TRUE(coast_complete(560.0, 500.0, 60.0));
  EXPECT_TRUE(coast_complete(560.0 - 1e-10, 500.0, 60.0));  // within the schedule tolerance
  EXPECT_TRUE(coast_complete(500.0, 500.0, 0.0));
}

TEST(Monitors, TimeLimitAtMaxTime) {
  EXPECT_FALSE(time_limit(1499.8, 1500.0));
  EXPECT_TRUE(time_limit(1500.0, 1500.0));
  EXPECT_TRUE(time_limit(1500.0 - 1e-10, 1500.0));
  EXPECT_TRUE(time_limit(1600.0, 1500.0));
}

TEST(Monitors, PropellantDepletedIsAnOrbiterCutOffShortOfTheInsertionVelocity) {
  EXPECT_TRUE(propellant_depleted(Phase::kOrbiterBurn, true, false));
  EXPECT_FALSE(propellant_depleted(Phase::kOrbiterBurn, true, true));    // insertion cut-off
  EXPECT_FALSE(propellant_depleted(Phase::kOrbiterBurn, false, false));  // still burning
  EXPECT_FALSE(propellant_depleted(Phase::kBoost, true, false));         // booster's M_CO
  EXPECT_FALSE(propellant_depleted(Phase::kAbortBurn, true, false));     // the abort's fuel cut
}

// The attitude error monitor driven at the minor cycle with a given error history.
struct ErrorRun {
  LossOfControlMonitor m;
  LossOfControlLimits limits{30.0 * kDegToRad, 20.0};
  double t = 0;
  // Steps at 0.2 s for `duration_s` with the error from err(t); true at the first loss.
  template <class F>
  std::optional<double> fly(double duration_s, F err_deg) {
    for (const double end = t + duration_s; t < end - 1e-9;) {
      t += 0.2;
      const Eigen::Vector3d e(0, err_deg(t) * kDegToRad, 0);
      if (m.update(t, Eigen::Vector3d::Zero(), e, limits)) return t;
    }
    return std::nullopt;
  }
};

TEST(Monitors, LossOfControlWhenTheErrorPersistsBeyondTheLimitWithoutClosing) {
  ErrorRun run;
  const auto lost = run.fly(40, [](double) { return 45.0; });  // stuck at 45 deg
  ASSERT_TRUE(lost);
  // First cycle beyond at 0.2 s: lost on the first cycle more than the persistence (20 s) later.
  EXPECT_GT(*lost - 0.2, 20.0);
  EXPECT_LT(*lost - 0.2, 20.0 + 0.2 + 1e-6);
}

TEST(Monitors, AnErrorBeyondTheLimitForLessThanThePersistenceIsNotALoss) {
  ErrorRun run;
  EXPECT_FALSE(run.fly(19.0, [](double) { return 45.0; }));
  EXPECT_FALSE(run.fly(30.0, [](double) { return 5.0; }));  // back within: the window restarts
  EXPECT_FALSE(run.fly(19.0, [](double) { return 45.0; }));
}

TEST(Monitors, AClosingManoeuvreIsNotALossOfControl) {
  // A 180 deg roll at the autopilot's 3 deg/s rate limit: a minute beyond 30 deg, always closing.
  ErrorRun run;
  EXPECT_FALSE(run.fly(70, [](double t) { return std::max(0.0, 180.0 - 3.0 * t); }));
  // The same error held instead of closing is lost.
  ErrorRun held;
  EXPECT_TRUE(held.fly(70, [](double t) { return std::max(150.0, 180.0 - 3.0 * t); }));
}

TEST(Monitors, ATumbleIsALossOfControlAfterItsPersistence) {
  LossOfControlMonitor m;
  const LossOfControlLimits limits{30.0 * kDegToRad, 20.0};
  const Eigen::Vector3d spin(0, 0, 2.0 * LossOfControlMonitor::kTumbleRateRadS);
  const Eigen::Vector3d no_error = Eigen::Vector3d::Zero();
  double t = 0;
  bool lost = false;
  while (!lost && t < 10) lost = m.update(t += 0.2, spin, no_error, limits);
  EXPECT_TRUE(lost);
  EXPECT_NEAR(t, 0.2 + LossOfControlMonitor::kTumblePersistS + 0.2, 1e-9);
  LossOfControlMonitor calm;
  t = 0;
  lost = false;
  while (!lost && t < 10) lost = calm.update(t += 0.2, spin * 0.4, no_error, limits);
  EXPECT_FALSE(lost);
}

TEST(Monitors, FirstTerminationInTheSequencersOrder) {
  LossOfControlMonitor m;
  RigidBodyState s = state_at(-10.0);
  MonitorInput in;
  in.t_s = 1500.0;
  in.body = &s;
  in.altitude_ft = -10.0;
  in.max_time_s = 1500.0;
  in.insertion_t_s = 1000.0;
  in.post_insertion_coast_s = 60.0;
  EXPECT_EQ(first_termination(in, m), TerminationReason::kGroundImpact);
  in.altitude_ft = kNaN;
  EXPECT_EQ(first_termination(in, m), TerminationReason::kNonFiniteState);
  in.altitude_ft = 1e5;
  s = state_at(1e5);
  EXPECT_EQ(first_termination(in, m), TerminationReason::kCoastComplete);
  in.insertion_t_s.reset();
  EXPECT_EQ(first_termination(in, m), TerminationReason::kTimeLimit);
  in.t_s = 100.0;
  EXPECT_EQ(first_termination(in, m), std::nullopt);
}

TEST(Monitors, StatusOfAReason) {
  EXPECT_EQ(status_of(TerminationReason::kCoastComplete, false), RunStatus::kCompleted);
  EXPECT_EQ(status_of(TerminationReason::kTerminalEnergyState, true), RunStatus::kCompleted);
  for (TerminationReason r : {TerminationReason::kGroundImpact, TerminationReason::kTimeLimit,
                              TerminationReason::kLossOfControl, TerminationReason::kNonFiniteState,
                              TerminationReason::kPropellantDepleted}) {
    EXPECT_EQ(status_of(r, false), RunStatus::kFailed) << to_string(r);
    EXPECT_EQ(status_of(r, true), RunStatus::kCompleted) << to_string(r);  // an abort run ended
  }
}

// Limits of the orbiter for the judging tests (round numbers, not the built-in set's).
OrbiterLimits test_limits() {
  OrbiterLimits l;
  l.max_q_psf = 500;
  l.max_heating_rate_btu_ft2_s = 70;
  l.max_normal_load_g = 2.5;
  l.max_q_alpha_psf_deg = 3000;
  l.max_landing_weight_lb = 310000;
  l.min_glide_alpha_deg = 17;
  l.max_glide_alpha_deg = 55;
  l.min_glide_flight_path_deg = -20;
  l.max_glide_flight_path_deg = 5;
  l.dump_rate_lb_s = 1000;
  return l;
}

TEST(AbortOutcome, JudgedOnTheTerminalStateAndTheCriteria) {
  const OrbiterLimits lim = test_limits();
  AbortConfig c;
  c.load_limit_g = 3;
  c.max_range_nmi = 50;
  c.min_altitude_ft = 100000;
  c.max_altitude_ft = 150000;
  AbortSummary a;
  judge_abort(a, c, lim, TerminationReason::kGroundImpact);
  EXPECT_EQ(a.outcome, AbortOutcome::kLoss);
  EXPECT_EQ(a.outcome_reason, "ground impact before the terminal state");
  judge_abort(a, c, lim, TerminationReason::kCoastComplete);
  EXPECT_EQ(a.outcome_reason, "coast_complete");
  a.terminal_reached = true;
  a.terminal_range_to_site_nmi = 20;
  a.terminal_altitude_ft = 120000;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kSuccess);
  a.terminal_range_to_site_nmi = 60;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kMiss);
  EXPECT_EQ(a.outcome_reason, "terminal state 60.0 nmi from the site");
  a.terminal_range_to_site_nmi = 20;
  a.terminal_altitude_ft = 90000;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kMiss);
  a.max_normal_load_g = 3.5;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kLoss);
  EXPECT_EQ(a.outcome_reason, "normal load factor 3.5 g above the limit");
}

// Each entry limit is broken just above its value and held at it; the order is q, heating,
// normal load (either sign), q-alpha only under power.
TEST(EntryLimits, EachLimitIsBrokenAboveItsValue) {
  const OrbiterLimits lim = test_limits();
  EntryLimitInput in;
  in.t_s = 312;
  in.q_psf = 500;
  in.heating_btu_ft2_s = 70;
  in.normal_load_g = -2.5;
  in.total_alpha_rad = 5.9999 * kDegToRad;  // just under 3000 psf deg at q 500
  in.powered = true;
  EXPECT_FALSE(entry_limit_breach(lim, in)) << "every value at (or just under) its limit holds";
  auto broken = [&](EntryLimitInput x) {
    const auto b = entry_limit_breach(lim, x);
    return b ? b->limit : std::string("none");
  };
  EntryLimitInput x = in;
  x.q_psf = 797;
  EXPECT_EQ(broken(x), "max_q_psf");  // first in the order even though q-alpha breaks too
  x = in;
  x.heating_btu_ft2_s = 131;
  EXPECT_EQ(broken(x), "max_heating_rate_btu_ft2_s");
  x = in;
  x.normal_load_g = -2.6;
  EXPECT_EQ(broken(x), "max_normal_load_g");
  x.normal_load_g = 2.6;
  EXPECT_EQ(broken(x), "max_normal_load_g");
  x = in;
  x.total_alpha_rad = 139.0 * kDegToRad;
  x.q_psf = 100;
  EXPECT_EQ(broken(x), "max_q_alpha_psf_deg");
  x.powered = false;  // q-alpha is a powered-flight limit: the glide flies at 40 deg
  EXPECT_EQ(broken(x), "none");
  x = in;
  x.q_psf = 797;
  const LimitBreach b = *entry_limit_breach(lim, x);
  EXPECT_DOUBLE_EQ(b.value, 797);
  EXPECT_DOUBLE_EQ(b.limit_value, 500);
  EXPECT_DOUBLE_EQ(b.t_s, 312);
  EXPECT_EQ(limit_breach_text(b),
            "dynamic pressure 797.0 psf above the limit 500.0 psf at 312.0 s");
}

// From the body air velocity: acos(cos alpha cos beta) of AERO's alpha and beta, at any attitude,
// and 0 at rest.
TEST(EntryLimits, TotalAngleOfAttackFromAirVelocityMatchesAlphaAndBeta) {
  const std::vector<Eigen::Vector3d> vs = {{3000, 0, 0},        {3000, 150, -80},  {-500, 20, 900},
                                           {1e-3, 4e-3, -2e-3}, {0, 0, -250},      {12, -7000, 40},
                                           {-2500, -300, -10},  {5000, 1e-9, 1e-7}};
  for (const Eigen::Vector3d& v : vs) {
    const double alpha = std::atan2(v.z(), v.x());
    const double beta = std::atan2(v.y(), std::hypot(v.x(), v.z()));
    EXPECT_NEAR(total_angle_of_attack(v), std::acos(std::cos(alpha) * std::cos(beta)), 2e-8)
        << v.transpose();
  }
  EXPECT_EQ(total_angle_of_attack(Eigen::Vector3d::Zero()), 0.0);
  EXPECT_NEAR(total_angle_of_attack(Eigen::Vector3d(1000, 0, 1000)), kPi / 4, 1e-15);
  EXPECT_NEAR(total_angle_of_attack(Eigen::Vector3d(-1000, 0, 0)), kPi, 1e-15);
  EXPECT_NEAR(total_angle_of_attack(Eigen::Vector3d(3000, 0, 3000 * std::tan(0.5))), 0.5, 1e-15);
}

// An AERO output's angle keeps AERO's beta rule: with beta zero the side velocity is left out.
TEST(EntryLimits, TotalAngleOfAnAeroOutputKeepsItsBetaRule) {
  AeroOutput a;
  a.air_velocity_body_fps = {1000, 1000, 0};
  a.beta_rad = 0.0;
  EXPECT_EQ(total_angle_of_attack(a), 0.0);
  a.beta_rad = kPi / 4;
  EXPECT_NEAR(total_angle_of_attack(a), kPi / 4, 1e-15);
}

// The bound that spares the arc cosine is never below q times the angle, also where it is
// tight (the air from behind, alpha = pi), and stays within pi / 2 of it for small angles.
TEST(EntryLimits, QAlphaBoundIsNeverBelowQAlpha) {
  AeroOutput a;
  a.q_psf = 650.0;
  a.beta_rad = 0.1;  // the side velocity counts
  for (int i = 0; i <= 3600; ++i) {
    const double t = kPi * i / 3600;  // the angle of the air velocity from body X
    for (double side : {0.0, 0.3, 1.0}) {
      a.air_velocity_body_fps =
          Eigen::Vector3d(std::cos(t), side * std::sin(t), std::sin(t)) * (1000.0 + i);
      const double q_alpha = a.q_psf * total_angle_of_attack(a) * kRadToDeg;
      ASSERT_GE(q_alpha_bound_psf_deg(a), q_alpha) << t << " " << side;
      if (t > 0 && t < 0.2) {
        ASSERT_LT(q_alpha_bound_psf_deg(a), 1.5709 * q_alpha);
      }
    }
  }
  a.air_velocity_body_fps = {-2000, 0, 0};
  EXPECT_GE(q_alpha_bound_psf_deg(a), a.q_psf * 180.0);
  a.air_velocity_body_fps = Eigen::Vector3d::Zero();
  EXPECT_EQ(q_alpha_bound_psf_deg(a), 0.0);
}

// A limit broken on the way is a loss even when the terminal state is met, and it outranks
// how the run ended; the terminal weight above the landing weight is a loss too.
TEST(AbortOutcome, LimitsAndLandingWeightDecideBeforeTheWindow) {
  const OrbiterLimits lim = test_limits();
  AbortConfig c;
  AbortSummary a;
  a.terminal_reached = true;
  a.terminal_range_to_site_nmi = 20;
  a.terminal_altitude_ft = 120000;
  a.terminal_weight_lb = 300000;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kSuccess) << a.outcome_reason;
  a.terminal_weight_lb = 744000;
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kLoss);
  EXPECT_EQ(a.outcome_reason,
            "weight 744000.0 lb at the terminal state above the maximum landing weight "
            "310000.0 lb");
  a.terminal_weight_lb = 300000;
  a.limit_broken = LimitBreach{"max_heating_rate_btu_ft2_s", 131, 70, 480};
  judge_abort(a, c, lim, TerminationReason::kTerminalEnergyState);
  EXPECT_EQ(a.outcome, AbortOutcome::kLoss);
  EXPECT_EQ(a.outcome_reason,
            "heating rate 131.0 BTU/ft^2/s above the limit 70.0 BTU/ft^2/s at 480.0 s");
  a.terminal_reached = false;
  judge_abort(a, c, lim, TerminationReason::kGroundImpact);
  EXPECT_EQ(a.outcome_reason,
            "heating rate 131.0 BTU/ft^2/s above the limit 70.0 BTU/ft^2/s at 480.0 s");
}

}  // namespace
}  // namespace lass
