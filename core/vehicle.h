#pragma once
// The vehicle data set: the two configurations of the seed (section 3.0, 4.0): the mated
// 12-engine booster + orbiter, and the 2-engine "161C" delta-wing orbiter alone after separation.
// Tables X, XI (aerodynamics), XIII (mass properties) and the engine locations EL(12,3),
// ELO(2,3) of the data block (5.2.1, Table III) are not reproduced in the seed; the built-in data
// set (data/vehicles/lass-161c.json, docs/vehicle-data.md) supplies them and a user may load
// another file through api/vehicle_json.h.
//
// Vehicle coordinates: axes parallel to the body axes of 5.4.1 (X forward out of the nose,
// Y right, Z down), origin on the configuration's engine gimbal plane at its thrust centre line,
// so that X_CG is the "distance from the engine mounting plane to the vehicle centre of gravity"
// of 5.7.3.4. All lengths ft, masses slug, inertias slug*ft^2, forces lbf, angles rad.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/coefficient_set.h"
#include "core/table.h"

namespace lass {

// FAT (5.6): centre of gravity and inertias interpolated over mass break points.
struct MassPoint {
  Eigen::Vector3d cg_ft = Eigen::Vector3d::Zero();  // XCG, YCG, ZCG
  double ixx = 0, iyy = 0, izz = 0, ixz = 0;        // slug*ft^2 (EMXX, EMYY, EMZZ, EMXZ)
};

class MassProperties {
 public:
  MassProperties() = default;
  // Break points in slug (strictly increasing); inertias already in slug*ft^2 (the data file
  // tabulates them in millions of slug*ft^2, as the seed's tables do).
  MassProperties(std::vector<double> mass_slug, std::vector<double> xcg_ft,
                 std::vector<double> ycg_ft, std::vector<double> zcg_ft, std::vector<double> ixx,
                 std::vector<double> iyy, std::vector<double> izz, std::vector<double> ixz);
  // FAT: the seed's two-point formula on the segment holding `mass_slug`; linear extension of
  // the end segment outside the tabulated range (validation makes the range cover the flight).
  MassPoint at(double mass_slug) const;
  // The same, the mass segment searched from `hint` (updated; any hint gives the same point).
  MassPoint at(double mass_slug, std::size_t& hint) const;
  bool empty() const { return xcg_.empty(); }
  double min_mass_slug() const { return xcg_.x().front(); }
  double max_mass_slug() const { return xcg_.x().back(); }
  // A shift of every tabulated CG (0 in the data set; a Monte Carlo study disperses it).
  Eigen::Vector3d cg_offset_ft = Eigen::Vector3d::Zero();

 private:
  Table1D xcg_, ycg_, zcg_, ixx_, iyy_, izz_, ixz_;
};

// Angle-of-attack rules, applied before the table lookup. The two seed rules (section 4.0
// item 12) stay selectable for reproducing the seed; the built-in data uses the envelope rules,
// which cover every attitude (docs/models/aerodynamics.md).
enum class AlphaRule {
  kLinear,             // seed COEF (mated): tables linear in alpha about trim, extended linearly
  kSeedSpacecraft,     // seed COEFO (orbiter): |alpha| for alpha < 0, hold 60 to 90 deg, zero above
  kLinearEnvelope,     // COEF: linear about trim to LargeAlpha::blend_start, then the large-alpha
                       // model
  kSpacecraftEnvelope  // COEFO: tables odd (CZ, Cm) / even (CX) in alpha, large-alpha model beyond
};

inline bool is_envelope_rule(AlphaRule r) {
  return r == AlphaRule::kLinearEnvelope || r == AlphaRule::kSpacecraftEnvelope;
}

// AERO reference geometry of one configuration (S(K), c(K), b(K), X/Y/ZREF(K) of 5.5.2).
struct AeroReference {
  double area_ft2 = 0, chord_ft = 0, span_ft = 0;
  Eigen::Vector3d moment_ref_ft = Eigen::Vector3d::Zero();
};

// The large-alpha and tail-first model of the envelope rules (modified Newtonian / flat plate):
// C_N = normal_force_90 sin(a)|sin(a)|, C_X = +axial_force_tail_first cos^2(a) when the air comes
// from behind (|a| > 90 deg), the normal force acting at center_of_pressure_x_ft. Between
// blend_start_deg and blend_end_deg (<= 90) the tabulated values held at blend_start_deg blend into
// it (smoothstep); nose-first C_X follows the held value times cos^2(a) / cos^2(blend_start).
struct LargeAlpha {
  double blend_start_deg = 60, blend_end_deg = 90;
  Table1D normal_force_90;             // over Mach, held at the ends
  Table1D axial_force_tail_first;      // over Mach, held at the ends
  double center_of_pressure_x_ft = 0;  // vehicle X of the large-alpha normal force
};

// Body-axis aerodynamic coefficients (Tables X and XI). Longitudinal coefficients are tables over
// (alpha deg, Mach); lateral ones are derivatives per degree of sideslip over (alpha deg, Mach), so
// that Cy = cy_beta * beta extends linearly in beta (item 13; the envelope rules use the bounded
// cy_beta * sin(beta) in rad-to-deg units). Signs are body-axis: CX < 0 is drag-like, CZ < 0 is
// lift-like at positive alpha. Damping derivatives are per radian of the non-dimensional rates
// p b / 2V, q c / 2V, r b / 2V.
struct AeroTables {
  AeroReference reference;
  AlphaRule alpha_rule = AlphaRule::kLinear;
  Table2D cx, cz, cm;                 // axial, normal force; pitching moment
  Table2D cy_beta, cl_beta, cn_beta;  // side force, rolling, yawing moment per deg beta
  Table2D clp, clr, cnp, cnr, cmq;    // damping derivatives (COEFO's Clp, Clr, Cnp, Cnr; Cmq)
  LargeAlpha large_alpha;             // envelope rules only
  // Multipliers of the axial and normal force coefficients (1 in the data set; a Monte Carlo
  // study disperses them).
  double axial_force_scale = 1.0, normal_force_scale = 1.0;
  // The eleven tables in CoefficientSet order (the Coefficient indices below).
  enum Coefficient : std::size_t {
    kCx,
    kCz,
    kCm,
    kCyBeta,
    kClBeta,
    kCnBeta,
    kClp,
    kClr,
    kCnp,
    kCnr,
    kCmq
  };
  CoefficientSet::Tables coefficient_tables() const {
    return {&cx, &cz, &cm, &cy_beta, &cl_beta, &cn_beta, &clp, &clr, &cnp, &cnr, &cmq};
  }
  // The tables above looked up together, bound by the loader once they are set (unbound: AERO
  // looks each table up alone, with the same values). The set holds its own copy of the values:
  // code that changes a table afterwards must bind again (or reset lookup_set), else AERO keeps
  // reading the old values.
  CoefficientSet lookup_set;
  void bind_lookup_set() { lookup_set = CoefficientSet::bind(coefficient_tables()); }
};

// Aerosurface authority (elevons with body flap, elevons differentially, rudder): the largest
// moment coefficient increments the surfaces give about the CG, per Mach (held at the ends);
// magnitudes, >= 0. Moment = q S c dCm (pitch), q S b dCl, q S b dCn. Empty: no surfaces.
struct Aerosurfaces {
  Table1D pitch_up_dcm, pitch_down_dcm, roll_dcl, yaw_dcn;
  bool empty() const { return pitch_up_dcm.empty(); }
};

// One engine type and its installation (5.4.2, 5.7.3.1).
struct EngineSet {
  std::vector<Eigen::Vector3d> positions_ft;  // EL(12,3) or ELO(2,3): gimbal points
  double thrust_vac_lbf = 0;                  // per engine, vacuum
  double isp_vac_s = 0;                       // vacuum specific impulse
  double exit_area_ft2 = 0;                   // A_e, nozzle exit area per engine (EAEB, EAEO)
  double gimbal_limit_rad = 0;                // software gimbal stop
  double min_throttle = 0;                    // lowest fractional throttle EPT the engine can hold
  // Each engine's thrust (and flow: same Isp) as a fraction of thrust_vac_lbf, P_E(i) of
  // 5.7.3.1 while it runs; empty: all 1 (a Monte Carlo study disperses them per engine).
  std::vector<double> thrust_factor;

  int count() const { return static_cast<int>(positions_ft.size()); }
  // T_SL = T_vac - A_e * P_SL, the sea-level thrust of 5.4.2 (ETSLB, ETSLO).
  double thrust_sea_level_lbf() const;
  // Propellant mass flow per engine at full throttle, slug/s (W-dot of 5.7.3.1).
  double mass_flow_slug_s() const;
  // Exhaust velocity V_e = g0 * Isp_vac, ft/s (GEGVEL).
  double exhaust_velocity_fps() const;
};

// One flying configuration: what AERO, FAT, EOM and the autopilot need.
struct Configuration {
  std::string name;
  MassProperties mass;
  AeroTables aero;
  EngineSet engines;
  double acceleration_limit_g = 0;      // GCD(2) A_LB = 2.5 (mated), GCD(3) A_LO = 3.0 (orbiter)
  double max_angular_accel_rad_s2 = 0;  // ACC limit (10 deg/s^2 in the seed)
  double rcs_torque_limit_ftlbf = 0;    // pseudo-RCS torque available when engines are off
  // Structural q x total angle of attack while the configuration flies under thrust, psf deg
  // (0: none); a launch that exceeds it is lost (q_alpha_over_limit).
  double max_q_alpha_psf_deg = 0;
  Aerosurfaces surfaces;  // trim authority; none for the mated stack
};

// The orbiter's limits for an abort (docs/vehicle-data.md gives each one's basis): the entry
// limits held from the abort command to the end, the powered-flight q-alpha, the glide the
// terminal state must be flown in, the landing weight and the propellant dump that reaches it.
struct OrbiterLimits {
  double max_q_psf = 0;                   // dynamic pressure
  double max_heating_rate_btu_ft2_s = 0;  // 1 ft reference stagnation heating (AERO)
  double max_normal_load_g = 0;           // aerodynamic normal load, -F_z / (m g0)
  double max_q_alpha_psf_deg = 0;         // q times total angle of attack, engines burning
  double max_landing_weight_lb = 0;       // at the terminal state
  double min_glide_alpha_deg = 0, max_glide_alpha_deg = 0;              // the glide's alpha window
  double min_glide_flight_path_deg = 0, max_glide_flight_path_deg = 0;  // its gamma_R window
  double dump_rate_lb_s = 0;  // propellant dumped after an abort cut-off
};

struct Vehicle {
  std::string name;
  std::string description;
  double booster_dry_weight_lb = 0;         // booster empty, with residuals
  double booster_propellant_weight_lb = 0;  // usable booster propellant
  double orbiter_dry_weight_lb = 0;         // orbiter empty, with payload and reserves
  double orbiter_propellant_weight_lb = 0;  // usable orbiter ascent propellant
  OrbiterLimits orbiter_limits;
  Configuration mated;    // K = 1 (booster/orbiter)
  Configuration orbiter;  // K = 2 (orbiter only)

  double orbiter_gross_weight_lb() const {
    return orbiter_dry_weight_lb + orbiter_propellant_weight_lb;
  }
  double gross_weight_lb() const {
    return booster_dry_weight_lb + booster_propellant_weight_lb + orbiter_gross_weight_lb();
  }
  double booster_burnout_weight_lb() const {
    return gross_weight_lb() - booster_propellant_weight_lb;
  }
};

}  // namespace lass
