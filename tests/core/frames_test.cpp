// Coordinate frames: TIP and omega_ep (INITIA 5.2.3-5.2.4), Euler angles and rates (EOM 5.4.1,
// 5.4.3), AUTOP1 body differences (5.7.2), plumbline (5.3.3), thrust plane (5.5.2), local vertical
// and wind axes (PBC 5.9.3), READO local frame (5.10.1), geodetic NED.

#include "core/frames.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/constants.h"
#include "core/earth.h"

namespace lass {
namespace {

constexpr double kW = 7.292115e-5;  // omega_e, rad/s

void expect_rotation(const Eigen::Matrix3d& m, double tol = 1e-13) {
  EXPECT_LT((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), tol);
  EXPECT_NEAR(m.determinant(), 1.0, tol);
}

void expect_vec(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-13) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " want " << b.transpose();
}

// Local unit vectors at geocentric latitude / longitude, in F (the test's own construction).
Eigen::Vector3d up_f(double lat, double lon) {
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}
Eigen::Vector3d east_f(double lon) {
  return {-std::sin(lon), std::cos(lon), 0};
}
Eigen::Vector3d north_f(double lat, double lon) {
  return {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
}

double angle_diff(double a, double b) {
  return std::abs(wrap_pi(a - b));
}

class Random {
 public:
  explicit Random(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  Eigen::Vector3d vector(double scale) {
    return scale * Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  }
  EulerAngles euler() { return {uniform(-kPi, kPi), uniform(-1.45, 1.45), uniform(-kPi, kPi)}; }

 private:
  std::mt19937 rng_;
};

TEST(Frames, EveryFrameIsARotationForRandomInputs) {
  Random r(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rp = r.vector(2.1e7), vp = r.vector(2.5e4), w = r.vector(1.0);
    expect_rotation(rot1(r.uniform(-7, 7)));
    expect_rotation(rot2(r.uniform(-7, 7)));
    expect_rotation(rot3(r.uniform(-7, 7)));
    expect_rotation(rot_axis(r.vector(1).normalized(), r.uniform(-7, 7)));
    expect_rotation(
        inertial_to_platform(r.uniform(-1.5, 1.5), r.uniform(-kPi, kPi), r.uniform(-kPi, 2 * kPi)));
    expect_rotation(earth_fixed_to_inertial(kW, r.uniform(0, 1e5)));
    expect_rotation(platform_to_body(r.euler()));
    expect_rotation(body_to_platform(r.euler()));
    expect_rotation(platform_to_plumbline(rp, w.normalized()));
    expect_rotation(platform_to_thrust_plane(rp, vp));
    expect_rotation(platform_to_local_vertical(rp, w));
    expect_rotation(platform_to_wind(vp, rp));
    expect_rotation(platform_to_readout_local(rp, vp));
    expect_rotation(ecef_to_ned(r.uniform(-1.5, 1.5), r.uniform(-kPi, kPi)));
    expect_rotation(local_to_body({r.uniform(-kPi, kPi), r.uniform(-1.5, 1.5), r.uniform(-3, 3)}));
  }
}

TEST(Frames, PassiveRotationsTurnTheFramePositively) {
  // A frame turned +90 deg about Z sees the old X axis at -Y.
  expect_vec(rot3(kPi / 2) * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY());
  expect_vec(rot1(kPi / 2) * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ());
  expect_vec(rot2(kPi / 2) * Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX());
  for (double a : {-2.0, 0.3, 1.7}) {
    EXPECT_LT((rot_axis(Eigen::Vector3d::UnitX(), a) - rot1(a)).norm(), 1e-15);
    EXPECT_LT((rot_axis(Eigen::Vector3d::UnitY(), a) - rot2(a)).norm(), 1e-15);
    EXPECT_LT((rot_axis(Eigen::Vector3d::UnitZ(), a) - rot3(a)).norm(), 1e-15);
  }
}

TEST(Tip, PadMapsToXpAndDownrangeToZp) {
  const double r = 2.0925e7;
  for (double lat_deg : {-60.0, 0.0, 28.5, 34.6, 80.0}) {
    for (double lon_deg : {-120.6, -80.6, 0.0, 45.0, 179.0}) {
      for (double az_deg : {0.0, 30.0, 90.0, 135.0, 180.0, 270.0, 350.0}) {
        const double lat = lat_deg * kDegToRad, lon = lon_deg * kDegToRad, az = az_deg * kDegToRad;
        const Eigen::Matrix3d tip = inertial_to_platform(lat, lon, az);
        expect_vec(tip * (r * up_f(lat, lon)), Eigen::Vector3d(r, 0, 0), 1e-6);
        const Eigen::Vector3d downrange =
            std::cos(az) * north_f(lat, lon) + std::sin(az) * east_f(lon);
        expect_vec(tip * downrange, Eigen::Vector3d::UnitZ());
        // Y_P = Z_P x X_P: to the right of the flight direction (downrange x up, looking down).
        expect_vec(tip.row(1).transpose(), downrange.cross(up_f(lat, lon)));
        // Round trip and the rotation-sequence form rot1(-A) rot2(-lat) rot3(lon).
        const Eigen::Vector3d v(1.0e7, -3.0e6, 4.0e6);
        expect_vec(tip.transpose() * (tip * v), v, 1e-8);
        EXPECT_LT((tip - rot1(-az) * rot2(-lat) * rot3(lon)).norm(), 1e-14);
      }
    }
  }
}

TEST(Tip, DueEastLaunchHasZpEastAndYpSouth) {
  const double lat = 28.5 * kDegToRad, lon = -80.6 * kDegToRad;
  const Eigen::Matrix3d tip = inertial_to_platform(lat, lon, kPi / 2);
  expect_vec(tip.row(2).transpose(), east_f(lon));
  expect_vec(tip.row(1).transpose(), -north_f(lat, lon));
  // Due north: Y_P east (right of a northward flight).
  const Eigen::Matrix3d tip_n = inertial_to_platform(lat, lon, 0.0);
  expect_vec(tip_n.row(1).transpose(), east_f(lon));
  expect_vec(tip_n.row(2).transpose(), north_f(lat, lon));
}

TEST(Tip, Figure5PrintedSignsDoNotPointZpDownrange) {
  // Documents the OCR question: rot1(+Az) of (up, east, north) — Figure 5 as printed — sends a
  // due east launch's Z_P west. The implemented TIP sends it east.
  const double lat = 0.5, lon = -1.4, az = kPi / 2;
  Eigen::Matrix3d prime;  // rows up, east, north
  prime.row(0) = up_f(lat, lon).transpose();
  prime.row(1) = east_f(lon).transpose();
  prime.row(2) = north_f(lat, lon).transpose();
  const Eigen::Matrix3d printed = rot1(az) * prime;
  expect_vec(printed.row(2).transpose(), -east_f(lon));
  expect_vec(inertial_to_platform(lat, lon, az).row(2).transpose(), east_f(lon));
}

TEST(EarthRate, FormulaEqualsTipOfOmegaZf) {
  Random r(2);
  for (int i = 0; i < 100; ++i) {
    const double lat = r.uniform(-1.5, 1.5), lon = r.uniform(-kPi, kPi), az = r.uniform(0, 2 * kPi);
    expect_vec(earth_rate_platform(kW, lat, az),
               inertial_to_platform(lat, lon, az) * Eigen::Vector3d(0, 0, kW), 1e-18);
  }
  // Cape Canaveral, due east: omega_ep = omega_e [sin 28.5, -cos 28.5, 0]; component 2 is
  // negative (the OCR's + sign would put north on the right of an eastward flight).
  const Eigen::Vector3d w = earth_rate_platform(kW, 28.5 * kDegToRad, kPi / 2);
  EXPECT_NEAR(w.x(), kW * 0.477159, kW * 1e-6);   // sin 28.5 deg = 0.477159
  EXPECT_NEAR(w.y(), -kW * 0.878817, kW * 1e-6);  // cos 28.5 deg = 0.878817
  EXPECT_NEAR(w.z(), 0.0, 1e-18);
  EXPECT_NEAR(w.norm(), kW, 1e-18);  // omega_ep(4)
}

TEST(EarthRate, EarthFixedToInertialTurnsEast) {
  // An earth-fixed point on the Greenwich meridian is at inertial longitude omega_e t.
  const double t = 3600.0;
  const Eigen::Vector3d r_f = earth_fixed_to_inertial(kW, t) * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(std::atan2(r_f.y(), r_f.x()), kW * t, 1e-15);
  GeocentricPosition site{0.3, -1.2, 2.09e7};
  const Eigen::Vector3d site_e = inertial_from_geocentric(site, kW, 0.0);
  expect_vec(earth_fixed_to_inertial(kW, t) * site_e, inertial_from_geocentric(site, kW, t), 1e-6);
}

TEST(Euler, ZeroIsPlatformAndSignsFollowSection541) {
  EXPECT_LT((platform_to_body({}) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // theta = -pi/2 (end of Table V, -1.56 rad): level flight downrange; body X = +Z_P, Y = +Y_P,
  // Z = -X_P (down).
  const Eigen::Matrix3d eb = body_to_platform({-kPi / 2, 0, 0});
  expect_vec(eb.col(0), Eigen::Vector3d::UnitZ());
  expect_vec(eb.col(1), Eigen::Vector3d::UnitY());
  expect_vec(eb.col(2), -Eigen::Vector3d::UnitX());
  // Table V's first pitch -0.02189 rad tips the nose from vertical toward downrange (+Z_P).
  const Eigen::Vector3d nose = body_to_platform({-0.02189, 0, 0}).col(0);
  EXPECT_NEAR(nose.z(), std::sin(0.02189), 1e-15);
  // Positive theta from level flight raises the nose (toward +X_P, up).
  EXPECT_GT(body_to_platform({-kPi / 2 + 0.1, 0, 0}).col(0).x(), 0.0);
  // Positive psi turns the nose right (+Y_P), from vertical and from level flight.
  EXPECT_GT(body_to_platform({0, 0.1, 0}).col(0).y(), 0.0);
  EXPECT_GT(body_to_platform({-kPi / 2, 0.1, 0}).col(0).y(), 0.0);
  // Positive phi from level flight puts the right wing down (body Y toward -X_P).
  EXPECT_LT(body_to_platform({-kPi / 2, 0, 0.1}).col(1).x(), 0.0);
  // EB is C_bp transposed.
  const EulerAngles e{0.4, -0.3, 2.0};
  EXPECT_LT((body_to_platform(e) - platform_to_body(e).transpose()).norm(), 1e-15);
}

TEST(Euler, ClosedFormIsTheRotationSequence) {
  // platform_to_body multiplies out rot1(phi) rot3(psi) rot2(theta) (5.4.1) by hand.
  for (const EulerAngles e :
       {EulerAngles{0.4, -0.3, 2.0}, EulerAngles{-1.56, 0.2, -3.0}, EulerAngles{2.9, 1.5, 0.7}})
    EXPECT_LT((platform_to_body(e) - rot1(e.phi_rad) * rot3(e.psi_rad) * rot2(e.theta_rad)).norm(),
              1e-15);
}

TEST(Euler, SharedTrigonometryGivesTheSameBits) {
  // environment() forms euler_trig once for C_bp and EOM's Euler rates: the results must be
  // those of the functions of the angles, to the last bit (the reference outputs depend on it).
  const EulerAngles angles[] = {{-1.2, 0.3, 2.9}, {0.7, -1.4, -0.2}, {-kPi / 2, 0, 0}, {}};
  const Eigen::Vector3d w(0.013, -0.071, 0.0042);
  for (const EulerAngles& e : angles) {
    const EulerTrig t = euler_trig(e);
    EXPECT_EQ(platform_to_body_from_trig(t), platform_to_body(e));
    const EulerRates a = euler_rates(t, w), b = euler_rates(e, w);
    EXPECT_EQ(a.theta_rad_s, b.theta_rad_s);
    EXPECT_EQ(a.psi_rad_s, b.psi_rad_s);
    EXPECT_EQ(a.phi_rad_s, b.phi_rad_s);
  }
  // The trigonometry given is really the one used.
  EXPECT_NE(euler_rates(EulerTrig{}, w).theta_rad_s, euler_rates(angles[0], w).theta_rad_s);
  EXPECT_NE(platform_to_body_from_trig(EulerTrig{}), platform_to_body(angles[0]));
}

TEST(Euler, PucExtractionFormulasOfSection593) {
  // sin psi = C(1,2), -tan theta = C(1,3)/C(1,1), -tan phi = C(3,2)/C(2,2), 1-based.
  const EulerAngles e{0.7, 0.4, -0.9};
  const Eigen::Matrix3d c = platform_to_body(e);
  EXPECT_NEAR(c(0, 1), std::sin(e.psi_rad), 1e-15);
  EXPECT_NEAR(-c(0, 2) / c(0, 0), std::tan(e.theta_rad), 1e-14);
  EXPECT_NEAR(-c(2, 1) / c(1, 1), std::tan(e.phi_rad), 1e-14);
}

TEST(Euler, RoundTripAcrossQuadrants) {
  const std::vector<double> full = {-3.1, -2.5, -1.6, -1.5, -0.7, 0.0, 0.3, 1.5, 1.6, 2.4, 3.1};
  const std::vector<double> psi = {-1.45, -1.0, -0.2, 0.0, 0.5, 1.2, 1.45};
  for (double th : full) {
    for (double ps : psi) {
      for (double ph : full) {
        const EulerAngles e{th, ps, ph};
        const EulerAngles b = euler_from_platform_to_body(platform_to_body(e));
        EXPECT_LT(angle_diff(b.theta_rad, th), 1e-13) << th << " " << ps << " " << ph;
        EXPECT_NEAR(b.psi_rad, ps, 1e-13);
        EXPECT_LT(angle_diff(b.phi_rad, ph), 1e-13);
        const EulerAngles c = euler_from_body_to_platform(body_to_platform(e));
        EXPECT_LT(angle_diff(c.theta_rad, th), 1e-13);
        EXPECT_NEAR(c.psi_rad, ps, 1e-13);
        EXPECT_LT(angle_diff(c.phi_rad, ph), 1e-13);
      }
    }
  }
  // Matrix -> angles -> matrix for arbitrary rotations (psi away from +-90 deg).
  Random r(4);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d m =
        Eigen::AngleAxisd(r.uniform(-kPi, kPi), r.vector(1).normalized()).toRotationMatrix();
    if (std::abs(m(0, 1)) > 0.99) continue;
    EXPECT_LT((platform_to_body(euler_from_platform_to_body(m)) - m).norm(), 1e-13);
  }
}

// Propagate C_bp exactly under constant body rates: the body frame turns by |w| dt about w.
Eigen::Matrix3d propagate(const Eigen::Matrix3d& c_bp, const Eigen::Vector3d& w, double dt) {
  return rot_axis(w.normalized(), w.norm() * dt) * c_bp;
}

TEST(Euler, RollRateIsTheSeedsTangentForm) {
  // 5.4.3 writes phi_dot = P - Q tan psi cos phi + R tan psi sin phi; euler_rates forms it as
  // P - sin psi theta_dot. The two agree to rounding, also near the singular psi = +-pi/2.
  const Eigen::Vector3d w(0.11, -0.23, 0.17);
  for (double psi : {-1.5, -0.7, -1e-3, 0.0, 0.2, 1.0, 1.5707}) {
    const EulerAngles e{0.4, psi, -2.1};
    const double p = w.x(), q = w.y(), r = w.z(), t = std::tan(psi);
    const double seed = p - q * t * std::cos(e.phi_rad) + r * t * std::sin(e.phi_rad);
    EXPECT_NEAR(euler_rates(e, w).phi_rad_s, seed, 1e-14 * (1 + std::abs(seed))) << psi;
  }
}

TEST(Euler, RatesMatchFiniteDifferenceOfPropagatedAttitude) {
  const Eigen::Vector3d w(0.11, -0.23, 0.17);  // P, Q, R rad/s
  for (const EulerAngles& e0 : {EulerAngles{0, 0, 0}, EulerAngles{-1.2, 0.3, 0.5},
                                EulerAngles{2.5, -0.9, -2.8}, EulerAngles{-0.02, 1.2, 3.0}}) {
    const Eigen::Matrix3d c0 = platform_to_body(e0);
    const double h = 1e-4;
    const EulerAngles ep = euler_from_platform_to_body(propagate(c0, w, h));
    const EulerAngles em = euler_from_platform_to_body(propagate(c0, w, -h));
    const EulerRates d = euler_rates(e0, w);
    EXPECT_NEAR(wrap_pi(ep.theta_rad - em.theta_rad) / (2 * h), d.theta_rad_s, 1e-8);
    EXPECT_NEAR(wrap_pi(ep.psi_rad - em.psi_rad) / (2 * h), d.psi_rad_s, 1e-8);
    EXPECT_NEAR(wrap_pi(ep.phi_rad - em.phi_rad) / (2 * h), d.phi_rad_s, 1e-8);
    expect_vec(body_rates(e0, d), w, 1e-14);
  }
}

TEST(Euler, IntegratedRatesTrackThePropagatedAttitude) {
  // RK4 on the 5.4.3 Euler rates for 5 s in 1000 steps, against the exact rotation.
  const Eigen::Vector3d w(0.05, -0.2, 0.1);
  EulerAngles e{-0.3, 0.2, 0.4};
  const Eigen::Matrix3d c0 = platform_to_body(e);
  const double dt = 0.005;
  auto f = [&](const Eigen::Vector3d& x) {
    const EulerRates d = euler_rates(EulerAngles{x[0], x[1], x[2]}, w);
    return Eigen::Vector3d(d.theta_rad_s, d.psi_rad_s, d.phi_rad_s);
  };
  Eigen::Vector3d x(e.theta_rad, e.psi_rad, e.phi_rad);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d k1 = f(x), k2 = f(x + dt / 2 * k1), k3 = f(x + dt / 2 * k2),
                          k4 = f(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Eigen::Matrix3d exact = propagate(c0, w, 5.0);
  EXPECT_LT((platform_to_body({x[0], x[1], x[2]}) - exact).norm(), 1e-10);
  EXPECT_GT((exact - c0).norm(), 0.5);  // the attitude did move
}

TEST(Autop1, BodyAngleErrorIsTheSmallRotationBetweenAttitudes) {
  // C(e + delta) = (I - [eps x]) C(e) to first order; eps is body-axis [roll, pitch, yaw].
  Random r(5);
  for (int i = 0; i < 50; ++i) {
    const EulerAngles e = r.euler();
    const EulerAngles d{r.uniform(-1e-6, 1e-6), r.uniform(-1e-6, 1e-6), r.uniform(-1e-6, 1e-6)};
    const Eigen::Matrix3d dc = platform_to_body({e.theta_rad + d.theta_rad, e.psi_rad + d.psi_rad,
                                                 e.phi_rad + d.phi_rad}) *
                               platform_to_body(e).transpose();
    const Eigen::Vector3d eps(dc(1, 2), dc(2, 0), dc(0, 1));  // -[eps x] off-diagonals
    const Eigen::Vector3d got = body_angle_error(e, d);
    EXPECT_LT((got - eps).norm(), 1e-11);
    // The printed AUTOP1 equations, term by term.
    const double sf = std::sin(e.phi_rad), cf = std::cos(e.phi_rad);
    const double sp = std::sin(e.psi_rad), cp = std::cos(e.psi_rad);
    EXPECT_NEAR(got.y(), d.theta_rad * cf * cp + d.psi_rad * sf, 1e-20);
    EXPECT_NEAR(got.z(), -d.theta_rad * sf * cp + d.psi_rad * cf, 1e-20);
    EXPECT_NEAR(got.x(), d.theta_rad * sp + d.phi_rad, 1e-20);
  }
}

TEST(Plumbline, AtLaunchAndOffPlane) {
  // 5.2.2: U_q = [-sin b sin di, cos di, cos b sin di]; at the pad R_P = |R| X_P.
  const double beta = -17 * kDegToRad, di = 3 * kDegToRad;
  const Eigen::Vector3d uq(-std::sin(beta) * std::sin(di), std::cos(di),
                           std::cos(beta) * std::sin(di));
  const Eigen::Vector3d rp(2.09e7, 0, 0);
  EXPECT_LT(
      (platform_to_plumbline(rp, Eigen::Vector3d::UnitY()) - Eigen::Matrix3d::Identity()).norm(),
      1e-15);  // orbit plane = launch plane: plumbline = platform at the pad
  const Eigen::Matrix3d g = platform_to_plumbline(rp, uq);
  expect_vec(g.row(0).transpose(), Eigen::Vector3d::UnitX());
  EXPECT_NEAR(g.row(2).dot(uq), 0.0, 1e-15);  // Z_G in the orbit plane, horizontal
  EXPECT_NEAR(g(2, 0), 0.0, 1e-15);
  EXPECT_GT(g(2, 2), 0.9);  // downrange
  // Y_G is the horizontal projection of U_q, so Y = U_q . R = 0 for a point in the orbit plane.
  const Eigen::Vector3d r_off = 2.1e7 * Eigen::Vector3d(0.9, 0.1, 0.3).normalized();
  const Eigen::Matrix3d g2 = platform_to_plumbline(r_off, uq);
  const Eigen::Vector3d rhat = r_off.normalized();
  expect_vec(g2.row(1).transpose(), (uq - uq.dot(rhat) * rhat).normalized());
  // E-guidance: [R_dot, y_dot, z_dot] = G V; R_dot is the radial rate.
  const Eigen::Vector3d v(500, 30, 7000);
  EXPECT_NEAR((g2 * v).x(), v.dot(rhat), 1e-10);
}

TEST(ThrustPlane, AxesAndFlightPathAngle) {
  const Eigen::Vector3d rp(2.09e7, 1.0e5, 2.0e5);
  const Eigen::Vector3d x = rp.normalized();
  const Eigen::Vector3d z0 = Eigen::Vector3d::UnitZ() - x.z() * x;  // horizontal, downrange
  const Eigen::Vector3d zh = z0.normalized();
  for (double gamma_deg : {-30.0, 0.0, 5.0, 60.0}) {
    const double gamma = gamma_deg * kDegToRad;
    const Eigen::Vector3d vp = 8000 * (std::cos(gamma) * zh + std::sin(gamma) * x);
    const Eigen::Matrix3d t = platform_to_thrust_plane(rp, vp);
    expect_vec(t.row(0).transpose(), x);
    expect_vec(t.row(2).transpose(), zh);                            // horizontal along V
    EXPECT_NEAR(t.row(1).dot(Eigen::Vector3d::UnitY()), 1.0, 1e-2);  // near +Y_P (right)
    const double h_dot = vp.dot(t.row(0)), z_dot = vp.dot(t.row(2));
    EXPECT_NEAR(std::atan2(h_dot, z_dot), gamma, 1e-14);  // gamma = atan(h_dot / z_dot)
  }
}

TEST(LocalVertical, IsGeocentricNorthEastDown) {
  Random r(6);
  for (int i = 0; i < 50; ++i) {
    const double lat = r.uniform(-1.4, 1.4), lon = r.uniform(-kPi, kPi), az = r.uniform(0, 6.28);
    const Eigen::Matrix3d tip = inertial_to_platform(lat, lon, az);
    const Eigen::Vector3d wep = earth_rate_platform(kW, lat, az);
    const double vlat = r.uniform(-1.4, 1.4), vlon = r.uniform(-kPi, kPi);
    const Eigen::Vector3d rp = tip * (2.1e7 * up_f(vlat, vlon));
    const Eigen::Matrix3d lv = platform_to_local_vertical(rp, wep);
    expect_vec(lv.row(0).transpose(), tip * north_f(vlat, vlon));
    expect_vec(lv.row(1).transpose(), tip * east_f(vlon));
    expect_vec(lv.row(2).transpose(), -tip * up_f(vlat, vlon));
    expect_vec(east_unit(wep, rp), tip * east_f(vlon));  // READO U_E
  }
}

TEST(Wind, AxesAlongAirspeedRightAndDown) {
  // Platform at the pad, launched north: X_P up, Y_P east, Z_P north.
  const Eigen::Vector3d rp(2.09e7, 0, 0);
  const Eigen::Matrix3d pu = platform_to_wind(Eigen::Vector3d(0, 0, 3000), rp);
  expect_vec(pu.row(0).transpose(), Eigen::Vector3d::UnitZ());
  expect_vec(pu.row(1).transpose(), Eigen::Vector3d::UnitY());   // right (east)
  expect_vec(pu.row(2).transpose(), -Eigen::Vector3d::UnitX());  // down
  // Climbing at 30 deg: wind Z tilts back, still below the horizon; Y stays horizontal.
  const Eigen::Matrix3d pc =
      platform_to_wind(Eigen::Vector3d(std::sin(0.5236), 0, std::cos(0.5236)) * 3000, rp);
  EXPECT_LT(pc(2, 0), 0.0);
  EXPECT_NEAR(pc(1, 0), 0.0, 1e-15);
  // The OCR's PU2 = PU1 x LV3 would point left (west) here: the reason for the consistent form.
  const Eigen::Vector3d printed = Eigen::Vector3d::UnitZ().cross(-Eigen::Vector3d::UnitX());
  expect_vec(printed, -Eigen::Vector3d::UnitY());
  // With alpha = bank = 0 the body is the wind frame: wings level means body Z down.
  EXPECT_LT((pu - platform_to_body({-kPi / 2, 0, 0})).norm(), 1e-15);
}

TEST(Readout, LocalFrameAndCompassHeading) {
  const double lat = 0.4, lon = -1.0;
  const Eigen::Matrix3d tip = inertial_to_platform(lat, lon, 1.2);
  const Eigen::Vector3d wep = earth_rate_platform(kW, lat, 1.2);
  const Eigen::Vector3d rp = tip * (2.09e7 * up_f(lat, lon));
  for (double heading_deg : {0.0, 30.0, 90.0, 200.0, 300.0}) {
    const double hd = heading_deg * kDegToRad;
    const Eigen::Vector3d horiz =
        tip * (std::cos(hd) * north_f(lat, lon) + std::sin(hd) * east_f(lon));
    const Eigen::Vector3d va = 2000 * horiz + 300 * rp.normalized();  // climbing
    const Eigen::Matrix3d l = platform_to_readout_local(rp, va);
    expect_vec(l.row(0).transpose(), rp.normalized());
    expect_vec(l.row(2).transpose(), horiz);                         // along the track
    expect_vec(l.row(1).transpose(), horiz.cross(rp.normalized()));  // right of it
    // 5.10.1: Q = V_A . U_E; heading = acos(L2 . U_E), or 2 pi minus it when Q < 0.
    const Eigen::Vector3d ue = east_unit(wep, rp);
    const double c = std::acos(std::clamp(l.row(1).dot(ue), -1.0, 1.0));
    const double heading = va.dot(ue) < 0 ? 2 * kPi - c : c;
    EXPECT_NEAR(heading, hd, 1e-7) << heading_deg;
  }
}

TEST(Ned, GeodeticNorthEastDown) {
  const Eigen::Matrix3d n0 = ecef_to_ned(0, 0);
  expect_vec(n0.row(0).transpose(), Eigen::Vector3d::UnitZ());
  expect_vec(n0.row(1).transpose(), Eigen::Vector3d::UnitY());
  expect_vec(n0.row(2).transpose(), -Eigen::Vector3d::UnitX());
  // Down is minus the ellipsoid normal and north the direction of increasing geodetic latitude:
  // finite differences of ecef_from_geodetic.
  const EarthModel e = EarthModel::wgs84();
  for (double lat_deg : {-70.0, 10.0, 45.0, 89.0}) {
    Geodetic g{lat_deg * kDegToRad, 2.1, 3000.0};
    const Eigen::Matrix3d ned = ecef_to_ned(g.latitude_rad, g.longitude_rad);
    Geodetic up = g, nor = g, ea = g;
    up.height_ft += 1.0;
    nor.latitude_rad += 1e-7;
    ea.longitude_rad += 1e-7;
    const Eigen::Vector3d x = ecef_from_geodetic(g, e);
    expect_vec((ecef_from_geodetic(up, e) - x).normalized(), -ned.row(2).transpose(), 1e-9);
    expect_vec((ecef_from_geodetic(nor, e) - x).normalized(), ned.row(0).transpose(), 1e-6);
    expect_vec((ecef_from_geodetic(ea, e) - x).normalized(), ned.row(1).transpose(), 1e-6);
  }
}

TEST(YawPitchRoll, RoundTripAndReadoAttitudes) {
  Random r(8);
  for (int i = 0; i < 100; ++i) {
    const YawPitchRoll a{r.uniform(-kPi, kPi), r.uniform(-1.5, 1.5), r.uniform(-kPi, kPi)};
    const Eigen::Matrix3d c = local_to_body(a);
    const YawPitchRoll b = yaw_pitch_roll_from_local_to_body(c);
    EXPECT_LT(angle_diff(b.yaw_rad, a.yaw_rad), 1e-12);
    EXPECT_NEAR(b.pitch_rad, a.pitch_rad, 1e-12);
    EXPECT_LT(angle_diff(b.roll_rad, a.roll_rad), 1e-12);
    // READO 5.10.1 with body axes X_b, Y_b and up = -D: theta = asin(X_b . up),
    // Phi = asin(-Y_b . up / cos theta), Psi = asin(X_b . east / cos theta).
    const Eigen::Vector3d xb = c.row(0).transpose(), yb = c.row(1).transpose();
    const Eigen::Vector3d up(0, 0, -1), east(0, 1, 0);
    EXPECT_NEAR(std::sin(a.pitch_rad), xb.dot(up), 1e-14);
    EXPECT_NEAR(std::sin(a.roll_rad), -yb.dot(up) / std::cos(a.pitch_rad), 1e-12);
    EXPECT_NEAR(std::sin(a.yaw_rad), xb.dot(east) / std::cos(a.pitch_rad), 1e-12);
  }
  // The launch attitude (body = platform, nose up) seen from the pad's local vertical: pitch +90.
  const double lat = 0.5, az = 1.4;
  const Eigen::Vector3d rp(2.09e7, 0, 0);
  const Eigen::Matrix3d lv = platform_to_local_vertical(rp, earth_rate_platform(kW, lat, az));
  const YawPitchRoll at_pad =
      yaw_pitch_roll_from_local_to_body(platform_to_body({-0.3, 0, 0}) * lv.transpose());
  EXPECT_NEAR(at_pad.pitch_rad, kPi / 2 - 0.3, 1e-12);  // nose 0.3 rad over toward downrange
  EXPECT_NEAR(at_pad.yaw_rad, az, 1e-12);               // ... along the launch azimuth
}

}  // namespace
}  // namespace lass
