// Free flight of one rigid body through EOM's equations (core/eom.h) with the aerodynamic brick of
// the NESC check cases (DAVE-ML brick_aero.dml / cannonball_aero.dml) as its only loads.
#include "core/free_flight.h"

#include <algorithm>
#include <cmath>

#include "core/atmosphere.h"
#include "core/atmosphere_1976.h"
#include "core/constants.h"
#include "core/eom.h"

namespace lass {
namespace {

constexpr double kRankinePerKelvin = 1.8;
// DAVE-ML brick_aero.dml: trueAirspeed minValue 0.5 ft/s bounds the non-dimensional rates at rest.
constexpr double kMinAirspeedFps = 0.5;

struct Air {
  double density_slug_ft3 = 0;
  double pressure_psf = 0;
  double temperature_K = 0;
  double speed_of_sound_fps = 0;
};

Air air_at(FreeFlightAtmosphere model, double height_ft) {
  const bool is_1976 = model == FreeFlightAtmosphere::kUs1976;
  const AltitudeRange range = is_1976 ? us1976_range() : atmos3_range({false});
  const double z = std::clamp(height_ft * kMPerFt, range.min_m, range.max_m);
  Air a;
  if (is_1976) {
    // The 1976 standard's own sea-level values (Table I) in the NESC README's conversions
    // (1 ft = 0.3048 m, 1 slug = 14.5939 kg, 1 lbf = 4.4482216 N): rho0 = 0.00237689 slug/ft^3,
    // where AERO's 5.5.2 constant (2.376885e-3, used for us1962) is 3.3e-6 lower, enough to move
    // case 9's 30 s altitude by 0.015 ft.
    const AtmosphereRatios r = us1976(z);
    constexpr double kSlugFt3PerKgM3 = kMPerFt * kMPerFt * kMPerFt / 14.5939;
    constexpr double kPsfPerPa = kMPerFt * kMPerFt / 4.4482216152605;
    a = {r.density * 1.225 * kSlugFt3PerKgM3, r.pressure * 101325.0 * kPsfPerPa,
         r.temperature * 288.15, r.speed_of_sound * 340.294 * kFtPerM};
  } else {
    const AtmosphereProperties p = dimensional(atmos3(z, {false}));  // ATMOS3 as AERO forms it
    a = {p.density_slug_ft3, p.pressure_psf, p.temperature_K, p.speed_of_sound_fps};
  }
  if (height_ft * kMPerFt > range.max_m) a.density_slug_ft3 = a.pressure_psf = 0.0;  // vacuum
  return a;
}

// The environment and loads of one scenario, in platform coordinates.
class Model {
 public:
  explicit Model(const FreeFlightScenario& sc)
      : sc_(sc),
        inertia_(inertia_tensor(sc.body.ixx, sc.body.iyy, sc.body.izz, sc.body.ixy, sc.body.ixz,
                                sc.body.iyz)) {
    const EarthModel& e = sc.earth;
    const Eigen::Vector3d r0_e =
        ecef_from_geodetic({sc.initial.lat_rad, sc.initial.lon_rad, sc.initial.altitude_ft}, e);
    tip_ = inertial_to_platform(geocentric_latitude(r0_e, Eigen::Vector3d::UnitZ()),
                                std::atan2(r0_e.y(), r0_e.x()), 0.0);
    omega_p_ = tip_ * (e.rotation_rad_s * Eigen::Vector3d::UnitZ());
    gravity_.earth = e;
    gravity_.pole_unit = tip_ * Eigen::Vector3d::UnitZ();
  }

  const Eigen::Matrix3d& inertia() const { return inertia_; }
  const GravityField& gravity() const { return gravity_; }
  double mass() const { return sc_.body.mass_slug; }

  // Earth-fixed to platform at time t: r_P = TIP * M(t) * r_E.
  Eigen::Matrix3d earth_fixed_to_platform(double t) const {
    return tip_ * earth_fixed_to_inertial(sc_.earth.rotation_rad_s, t);
  }

  double height_ft(const Eigen::Vector3d& r_p) const {
    // The ellipsoid is symmetric about the pole: the height needs no earth-fixed longitude.
    return geodetic_from_ecef(tip_.transpose() * r_p, sc_.earth).height_ft;
  }

  // Earth-relative velocity: the inertial velocity less the earth's rotation at r.
  Eigen::Vector3d earth_velocity(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p) const {
    return v_p - omega_p_.cross(r_p);
  }
  // Air-relative velocity at geodetic height h: the earth-relative velocity less the wind (NESC
  // cases 7 and 8; a calm profile subtracts an exact zero, so the no-wind flight is unchanged).
  Eigen::Vector3d air_velocity(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p,
                               double height_ft) const {
    return earth_velocity(r_p, v_p) -
           wind_platform_fps(sc_.wind, height_ft, r_p, gravity_.pole_unit);
  }

  // Aerodynamic loads in body axes; eb = body -> platform, w = body rates (inertial; the earth
  // rate, 7e-5 rad/s, is below the damping models' precision).
  BodyLoads loads(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p, const Eigen::Matrix3d& eb,
                  const Eigen::Vector3d& w) const {
    BodyLoads out;
    const FreeFlightBody& b = sc_.body;
    const double h = height_ft(r_p);
    const Eigen::Vector3d va_b = eb.transpose() * air_velocity(r_p, v_p, h);
    const double v = va_b.norm();
    if (v == 0.0) return out;
    const Air air = air_at(sc_.atmosphere, h);
    const double qs = 0.5 * air.density_slug_ft3 * v * v * b.area_ft2;
    const Eigen::Vector3d u = va_b / v;
    Eigen::Vector3d lift_dir = Eigen::Vector3d::UnitY().cross(u);
    const double ln = lift_dir.norm();
    lift_dir = ln > 0 ? Eigen::Vector3d(lift_dir / ln) : Eigen::Vector3d::Zero();
    out.force_lbf = qs * (-b.cd * u + b.cl * lift_dir + b.cy * Eigen::Vector3d::UnitY());
    const double vr = std::max(v, kMinAirspeedFps);
    out.moment_ftlbf = qs * Eigen::Vector3d(b.span_ft * b.clp * w.x() * b.span_ft / (2 * vr),
                                            b.chord_ft * b.cmq * w.y() * b.chord_ft / (2 * vr),
                                            b.span_ft * b.cnr * w.z() * b.span_ft / (2 * vr));
    return out;
  }

  FreeFlightSample sample(double t, const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p,
                          const Eigen::Matrix3d& eb, const Eigen::Vector3d& w) const {
    FreeFlightSample s;
    const Eigen::Matrix3d ep = earth_fixed_to_platform(t);  // r_P = ep r_E
    const Eigen::Vector3d r_e = ep.transpose() * r_p;
    const Geodetic g = geodetic_from_ecef(r_e, sc_.earth);
    const Eigen::Vector3d v_air_p = air_velocity(r_p, v_p, g.height_ft);
    const Eigen::Matrix3d c_en = ecef_to_ned(g.latitude_rad, g.longitude_rad);
    const Eigen::Vector3d v_ned = c_en * ep.transpose() * earth_velocity(r_p, v_p);
    // local NED -> body = (platform -> body)(earth-fixed -> platform)(NED -> earth-fixed).
    const YawPitchRoll a =
        yaw_pitch_roll_from_local_to_body(eb.transpose() * ep * c_en.transpose());
    const Air air = air_at(sc_.atmosphere, g.height_ft);
    const double v = v_air_p.norm();
    s.t_s = t;
    s.altitude_msl_ft = g.height_ft;
    s.lat_deg = g.latitude_rad * kRadToDeg;
    s.lon_deg = g.longitude_rad * kRadToDeg;
    s.v_north_fps = v_ned.x();
    s.v_east_fps = v_ned.y();
    s.v_down_fps = v_ned.z();
    s.yaw_deg = a.yaw_rad * kRadToDeg;
    s.pitch_deg = a.pitch_rad * kRadToDeg;
    s.roll_deg = a.roll_rad * kRadToDeg;
    s.p_deg_s = w.x() * kRadToDeg;
    s.q_deg_s = w.y() * kRadToDeg;
    s.r_deg_s = w.z() * kRadToDeg;
    s.speed_of_sound_fps = air.speed_of_sound_fps;
    s.mach = v / air.speed_of_sound_fps;
    s.q_psf = 0.5 * air.density_slug_ft3 * v * v;
    s.density_slug_ft3 = air.density_slug_ft3;
    s.pressure_psf = air.pressure_psf;
    s.temperature_R = air.temperature_K * kRankinePerKelvin;
    s.gravity_fps2 = gravity_.at(r_p).norm();
    return s;
  }

  // Initial platform state: position, inertial velocity, body -> platform, from the scenario.
  void initial(Eigen::Vector3d& r_p, Eigen::Vector3d& v_p, Eigen::Matrix3d& eb) const {
    const FreeFlightInitial& in = sc_.initial;
    const Eigen::Vector3d r_e =
        ecef_from_geodetic({in.lat_rad, in.lon_rad, in.altitude_ft}, sc_.earth);
    const Eigen::Matrix3d c_en = ecef_to_ned(in.lat_rad, in.lon_rad);
    const Eigen::Matrix3d ep = earth_fixed_to_platform(0.0);
    r_p = ep * r_e;
    v_p = ep * c_en.transpose() * in.v_ned_fps + omega_p_.cross(r_p);
    eb = (local_to_body(in.attitude) * c_en * ep.transpose()).transpose();
  }

 private:
  const FreeFlightScenario& sc_;
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d tip_;
  Eigen::Vector3d omega_p_;
  GravityField gravity_;
};

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

// The stepping loop shared by every integrator. view(state) -> {r_p, v_p, eb, w}; step(state, dt).
template <class State, class View, class Step>
FreeFlightResult fly(const FreeFlightScenario& sc, const Model& model, State state,
                     const View& view, const Step& step) {
  FreeFlightResult res;
  res.events.push_back({0.0, "start", sc.name});
  const double dt = sc.step_s;
  const long n_steps = std::max(1L, std::lround(sc.duration_s / dt));
  const long per_sample = std::max(1L, std::lround(sc.sample_interval_s / dt));
  res.termination_reason = "duration";
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    Eigen::Vector3d r, v, w;
    Eigen::Matrix3d eb;
    view(state, r, v, eb, w);
    res.end_t_s = t;
    if (!finite(r) || !finite(v) || !finite(w) || !eb.allFinite()) {
      res.status = "failed";
      res.termination_reason = "non_finite_state";
      break;
    }
    const bool last = k == n_steps;
    const double h = model.height_ft(r);
    const bool impact = k > 0 && h < 0.0 && model.earth_velocity(r, v).dot(r) < 0.0;
    if (k % per_sample == 0 || last || impact) res.samples.push_back(model.sample(t, r, v, eb, w));
    if (impact) {
      res.termination_reason = "ground_impact";
      break;
    }
    if (last) break;
    step(state, dt);
  }
  res.events.push_back({res.end_t_s, "end", res.termination_reason});
  return res;
}

}  // namespace

EarthModel free_flight_earth(FreeFlightEarth kind) {
  EarthModel e;
  e.mu_ft3_s2 = 1.407644311e16;
  e.rotation_rad_s = 0.004178073 * kDegToRad;
  if (kind == FreeFlightEarth::kWgs84J2) {
    e.equatorial_radius_ft = 6378137.0 * kFtPerM;
    e.mean_radius_ft = e.equatorial_radius_ft;
    e.flattening = 1.0 / 298.257223563;
    e.j2 = 0.00108262982;
  } else {
    e.equatorial_radius_ft = 20902255.199;
    e.mean_radius_ft = e.equatorial_radius_ft;
    if (kind == FreeFlightEarth::kRoundFixed) e.rotation_rad_s = 0.0;
  }
  return e;
}

FreeFlightResult simulate_free_flight(const FreeFlightScenario& sc) {
  const Model model(sc);
  Eigen::Vector3d r0, v0;
  Eigen::Matrix3d eb0;
  model.initial(r0, v0, eb0);
  const double m = model.mass();

  if (sc.integrator == FreeFlightIntegrator::kRk4) {
    QuaternionBodyState s;
    s.position_ft = r0;
    s.velocity_fps = v0;
    s.body_rates_rad_s = sc.initial.pqr_rad_s;
    s.attitude = Eigen::Quaterniond(eb0).normalized();
    auto loads_of = [&](const QuaternionBodyState& x) {
      return model.loads(x.position_ft, x.velocity_fps, x.attitude.toRotationMatrix(),
                         x.body_rates_rad_s);
    };
    return fly(
        sc, model, s,
        [](const QuaternionBodyState& x, Eigen::Vector3d& r, Eigen::Vector3d& v,
           Eigen::Matrix3d& eb, Eigen::Vector3d& w) {
          r = x.position_ft;
          v = x.velocity_fps;
          eb = x.attitude.toRotationMatrix();
          w = x.body_rates_rad_s;
        },
        [&](QuaternionBodyState& x, double dt) {
          rk4_step(x, dt, m, model.inertia(), model.gravity(), loads_of);
        });
  }

  RigidBodyState s;
  s.position_ft = r0;
  s.velocity_fps = v0;
  s.body_rates_rad_s = sc.initial.pqr_rad_s;
  s.euler = euler_from_body_to_platform(eb0);
  auto loads_of = [&](const RigidBodyState& x) {
    return model.loads(x.position_ft, x.velocity_fps, body_to_platform(x.euler),
                       x.body_rates_rad_s);
  };
  auto view = [](const RigidBodyState& x, Eigen::Vector3d& r, Eigen::Vector3d& v,
                 Eigen::Matrix3d& eb, Eigen::Vector3d& w) {
    r = x.position_ft;
    v = x.velocity_fps;
    eb = body_to_platform(x.euler);
    w = x.body_rates_rad_s;
  };
  if (sc.integrator == FreeFlightIntegrator::kRk4Euler)
    return fly(sc, model, s, view, [&](RigidBodyState& x, double dt) {
      rk4_step(x, dt, m, model.inertia(), model.gravity(), loads_of);
    });
  SeedIntegrator seed;  // kSeed: one load evaluation per step, as the seed's minor cycle
  return fly(sc, model, s, view, [&](RigidBodyState& x, double dt) {
    const RigidBodyDerivative d =
        rigid_body_derivative(x, loads_of(x), m, model.inertia(), model.gravity());
    seed.step(x, d, dt);
  });
}

}  // namespace lass
