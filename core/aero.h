#pragma once
// AERO (5.5.1, 5.5.2): flight-path angles, air-relative velocity, alpha, beta, Mach, q, body-axis
// aerodynamic force and moments about the CG, and stagnation heating; with the coefficient
// lookups COEF (5.5.3, mated vehicle) and COEFO (5.5.4, orbiter), selected by AeroTables::
// alpha_rule. The atmosphere comes in dimensional form (ATMOS3's ratios times the sea-level
// constants of 5.5.2), so AERO does not call the atmosphere model itself.
//
// No heap allocation on this path (EOM and AERO run five times per simulated second).

#include <Eigen/Core>
#include <cmath>

#include "core/vehicle.h"

namespace lass {

// The vehicle state AERO reads from EOM.
struct AeroInput {
  Eigen::Vector3d position_platform_ft = Eigen::Vector3d::Zero();       // R_P (from earth centre)
  Eigen::Vector3d velocity_platform_fps = Eigen::Vector3d::Zero();      // V_P, inertial
  Eigen::Matrix3d body_from_platform = Eigen::Matrix3d::Identity();     // C_bp: v_b = C_bp v_p
  Eigen::Vector3d earth_rate_platform_rad_s = Eigen::Vector3d::Zero();  // W_EP
  Eigen::Vector3d body_rates_rad_s = Eigen::Vector3d::Zero();           // p, q, r
  Eigen::Vector3d wind_platform_fps = Eigen::Vector3d::Zero();          // V_W (core/wind.h)
  // Altitude passed through to the output. The caller gives EOM's oblate-earth altitude H_V
  // (5.4.3); the seed's AERO used its own spherical h = |R_P| - K5 (5.5.2) for ATMOS3.
  double altitude_ft = 0;
  // The coefficient tables' remembered segments (updated; null: none). Any hint gives the same
  // values; the last minor cycle's rarely searches.
  Table2D::Hint* table_hint = nullptr;
};

// The atmosphere at the vehicle, dimensional (5.5.2: p = AN1 * 2116.22, rho = AN3 * 2.376885e-3,
// V_S = AN4 * 1116.45).
struct AtmosphereSample {
  double pressure_psf = 0;  // not used by AERO; passed through for the thrust model
  double density_slug_ft3 = 0;
  double speed_of_sound_fps = 0;
  double density_ratio = 0;  // AN3 = rho / rho_SL, for the heating rate
};

// Body-axis coefficients after the alpha rule, with the sideslip and damping terms included
// (CY = cy_beta * beta_deg, Cl = cl_beta * beta_deg + clp p b/2V + clr r b/2V, ...), and the
// looked-up derivatives themselves.
struct AeroCoefficients {
  double cx = 0, cy = 0, cz = 0;                       // forces
  double cl = 0, cm = 0, cn = 0;                       // roll, pitch, yaw moments
  double cy_beta = 0, cl_beta = 0, cn_beta = 0;        // per deg of sideslip
  double clp = 0, clr = 0, cnp = 0, cnr = 0, cmq = 0;  // per rad of p b/2V, r b/2V, q c/2V
  double cl_rate = 0, cm_rate = 0, cn_rate = 0;        // the damping parts of cl, cm, cn
  double lookup_alpha_deg = 0;  // alpha the tables were read at (after the alpha rule)
  // Outside the tabulated envelope: the seed's COEFO rule held or zeroed the coefficients
  // (|alpha| > 60 deg), or an envelope rule's large-alpha model contributes (model extension).
  bool extended = false;
};

// COEF / COEFO: coefficients at (alpha, beta, Mach) with body rates p, q, r and airspeed V.
// Mach is held at each table's end columns. Rate terms are zero when V < 1 ft/s. The envelope
// rules take any alpha, beta (deg; |beta| > 90 is mapped to the same air direction with
// |beta| <= 90) and never give zero force (docs/models/aerodynamics.md).
AeroCoefficients aero_coefficients(const AeroTables& tables, double alpha_deg, double beta_deg,
                                   double mach, const Eigen::Vector3d& body_rates_rad_s,
                                   double airspeed_fps);
// The same, written into `c` (every member), the table segments searched from `hint` (updated):
// any hint gives the same values; the last call's serves best.
void aero_coefficients(const AeroTables& tables, double alpha_deg, double beta_deg, double mach,
                       const Eigen::Vector3d& body_rates_rad_s, double airspeed_fps,
                       Table2D::Hint& hint, AeroCoefficients& c);

// Stagnation-point heating rate, BTU/ft^2/s (5.5.2): 17600 sqrt(rho/rho_SL) (V/26000)^3.15,
// zero below 10 ft/s.
double heating_rate_btu_ft2_s(double density_ratio, double airspeed_fps);
// An upper bound on it without the power: (V/26000)^3.15 <= x^3 max(1, x), x = V/26000 (and a
// 1e-9 margin over both forms' rounding). Where it is below what is watched, the rate is too.
double heating_rate_bound_btu_ft2_s(double density_ratio, double airspeed_fps);

// The thrust-plane frame of 5.5.2, U_XTP = UNIT(R_P), U_YTP = UNIT(V_P x R_P), U_ZTP = U_XTP x
// U_YTP, and the velocities along it.
struct ThrustPlaneRates {
  double altitude_fps = 0;       // h-dot = V_P . U_XTP
  double downrange_fps = 0;      // z-dot = V_P . U_ZTP (>= 0)
  double air_altitude_fps = 0;   // V_A . U_XTP
  double air_downrange_fps = 0;  // V_A . U_ZTP
  // gamma, inertial, and gamma_R, of the air-relative velocity.
  double flight_path_angle_rad() const { return std::atan2(altitude_fps, downrange_fps); }
  double flight_path_angle_rel_rad() const {
    return std::atan2(air_altitude_fps, air_downrange_fps);
  }
};

struct AeroOutput {
  double altitude_ft = 0;    // the caller's altitude, passed through
  double pressure_psf = 0;   // the atmosphere's pressure, passed through
  double density_ratio = 0;  // the atmosphere's rho / rho_SL, passed through
  Eigen::Vector3d position_platform_ft = Eigen::Vector3d::Zero();   // R_P, passed through
  Eigen::Vector3d velocity_platform_fps = Eigen::Vector3d::Zero();  // V_P, passed through
  // The thrust-plane rates and the heating rate are formed when read (guidance at 1 Hz, the
  // samples, PBC and the peaks when they could move): AERO runs every minor cycle.
  ThrustPlaneRates thrust_plane_rates() const;
  double altitude_rate_fps() const { return thrust_plane_rates().altitude_fps; }
  double flight_path_angle_rad() const { return thrust_plane_rates().flight_path_angle_rad(); }
  double flight_path_angle_rel_rad() const {
    return thrust_plane_rates().flight_path_angle_rel_rad();
  }
  double heating_btu_ft2_s() const { return heating_rate_btu_ft2_s(density_ratio, airspeed_fps); }
  Eigen::Vector3d air_velocity_platform_fps = Eigen::Vector3d::Zero();  // V_A
  Eigen::Vector3d air_velocity_body_fps = Eigen::Vector3d::Zero();      // V_AB = C_bp V_A
  double airspeed_fps = 0;                                              // V_AB4
  double alpha_rad = 0;                                                 // atan2(V_AB3, V_AB1)
  double beta_rad = 0;                                                  // asin(V_AB2 / V_AB4)
  double mach = 0;
  double q_psf = 0;
  Eigen::Vector3d force_body_lbf = Eigen::Vector3d::Zero();     // F_AB
  Eigen::Vector3d moment_body_ftlbf = Eigen::Vector3d::Zero();  // M_AB about the CG
  // M_AB without the rate-damping terms: the static moment the aerosurfaces trim.
  Eigen::Vector3d static_moment_body_ftlbf = Eigen::Vector3d::Zero();
  AeroCoefficients coefficients;
};

// AERO for one configuration's tables at centre of gravity `cg`.
AeroOutput aero(const AeroInput& in, const AtmosphereSample& atmosphere, const AeroTables& tables,
                const MassPoint& cg);
// The same, written into `o` (every member; the inputs must not lie inside it): the minor
// cycle's environment takes it without a copy.
void aero(const AeroInput& in, const AtmosphereSample& atmosphere, const AeroTables& tables,
          const MassPoint& cg, AeroOutput& o);

}  // namespace lass
