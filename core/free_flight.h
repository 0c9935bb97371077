#pragma once
// Free flight of one rigid body: no engines, no guidance, constant aerodynamic coefficients and
// damping derivatives (the NASA NESC check cases, NASA/TM-2015-218675, DAVE-ML brick and sphere
// models). Not a seed model: it flies the rigid-body equations and integrators of EOM (5.4.3,
// core/eom.h) with these loads in place of the vehicle's, in a platform frame built as INITIA's
// (5.2.3) at the initial point with azimuth 0 (X_P up, Y_P east, Z_P north at t = 0), which for
// latitude 0, longitude 0 is the earth-centred inertial frame aligned with ECEF at t = 0.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/earth.h"
#include "core/frames.h"
#include "core/wind.h"

namespace lass {

enum class FreeFlightEarth { kWgs84J2, kRoundRotating, kRoundFixed };
enum class FreeFlightAtmosphere { kUs1976, kUs1962 };
// kRk4: RK4 with quaternion attitude (singularity-free). kRk4Euler: RK4 on the seed's 2-3-1
// Euler angles. kSeed: the seed's own multi-step scheme on its Euler angles (SeedIntegrator).
enum class FreeFlightIntegrator { kRk4, kRk4Euler, kSeed };

// The planets of the check cases (NESC README): WGS-84 with GM 1.407644311e16 ft^3/s^2,
// J2 0.00108262982 and rotation 0.004178073 deg/s; the round earth of radius 20,902,255.199 ft
// with point-mass gravity, rotating at the WGS-84 rate or not at all.
EarthModel free_flight_earth(FreeFlightEarth kind);

struct FreeFlightBody {
  double mass_slug = 1.0;
  // Moments and products (positive integrals, as the seed's I_XZ), slug ft^2.
  double ixx = 1, iyy = 1, izz = 1, ixy = 0, ixz = 0, iyz = 0;
  double area_ft2 = 0, span_ft = 0, chord_ft = 0;
  // CD along -V_air, CL normal to V_air in the body X-Z plane (unit(Y_b x V_air), up for level
  // flight), CY along body Y; damping per radian of p b/2V, q c/2V, r b/2V.
  double cd = 0, cl = 0, cy = 0, clp = 0, cmq = 0, cnr = 0;
};

struct FreeFlightInitial {
  double lat_rad = 0;  // geodetic
  double lon_rad = 0;
  double altitude_ft = 0;                               // above the ellipsoid
  Eigen::Vector3d v_ned_fps = Eigen::Vector3d::Zero();  // earth-relative, local NED
  YawPitchRoll attitude;                                // 3-2-1 from local NED
  Eigen::Vector3d pqr_rad_s = Eigen::Vector3d::Zero();  // relative to inertial space
};

struct FreeFlightScenario {
  std::string name = "free_flight";
  FreeFlightEarth earth_kind = FreeFlightEarth::kWgs84J2;
  EarthModel earth = free_flight_earth(FreeFlightEarth::kWgs84J2);
  FreeFlightAtmosphere atmosphere = FreeFlightAtmosphere::kUs1976;
  FreeFlightBody body;
  FreeFlightInitial initial;
  // Winds over geodetic height (core/wind.h; NESC cases 7 and 8), horizontal in the local
  // geocentric frame (the NED frame of the cases at the equator). Calm by default.
  WindProfile wind;
  double duration_s = 30.0;
  FreeFlightIntegrator integrator = FreeFlightIntegrator::kRk4;
  double step_s = 0.01;
  double sample_interval_s = 0.1;  // a whole number of steps
};

struct FreeFlightSample {
  double t_s = 0;
  double altitude_msl_ft = 0;  // geodetic height above the ellipsoid
  double lat_deg = 0, lon_deg = 0;
  double v_north_fps = 0, v_east_fps = 0, v_down_fps = 0;  // earth-relative
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;         // 3-2-1 from local NED
  double p_deg_s = 0, q_deg_s = 0, r_deg_s = 0;            // relative to inertial space
  double mach = 0, q_psf = 0;
  double density_slug_ft3 = 0, pressure_psf = 0, temperature_R = 0, speed_of_sound_fps = 0;
  double gravity_fps2 = 0;  // magnitude of the gravitational acceleration (no centrifugal term)
};

struct FreeFlightEvent {
  double t_s = 0;
  std::string kind;
  std::string detail;
};

struct FreeFlightResult {
  std::string status = "completed";  // completed | failed
  std::string termination_reason;    // duration, ground_impact, non_finite_state
  double end_t_s = 0;
  std::vector<FreeFlightEvent> events;
  std::vector<FreeFlightSample> samples;
};

// Runs the scenario. Stops early on ground impact (geodetic altitude below 0 while descending) or
// a non-finite state. Above the atmosphere model's top the air is a vacuum (no aerodynamic loads;
// temperature and speed of sound held at the top value).
FreeFlightResult simulate_free_flight(const FreeFlightScenario& scenario);

}  // namespace lass
