// COEF (5.5.3) and COEFO (5.5.4): body-axis aerodynamic coefficients from Tables X and XI.
#include <algorithm>
#include <cmath>

#include "core/aero.h"
#include "core/constants.h"
#include "core/remainder.h"
#include "core/small_angle_trig.h"

namespace lass {
namespace {

// Seed spacecraft rule (section 4.0 item 12): tables valid to 60 deg.
constexpr double kSpacecraftTableLimitDeg = 60.0;
constexpr double kSpacecraftZeroAboveDeg = 90.0;
constexpr double kMinAirspeedForRatesFps = 1.0;

// One coefficient at (alpha, Mach); Mach held at the table's end columns whatever extrapolation
// the table was built with (COEF's scale factor SF is taken between bracketing Mach entries).
// Tables sharing their break points (api's loader makes them with Table2D::with_values) take the
// point located in the first of them. The loader's AeroTables::lookup_set does the same for all
// eleven at once; this serves tables set by hand.
class CoefficientLookup {
 public:
  CoefficientLookup(double alpha_deg, double mach, Table2D::Hint& hint)
      : alpha_deg_(alpha_deg), mach_(mach), hint_(hint) {}
  double operator()(const Table2D& t) {
    if (t.values().empty()) return 0.0;                              // coefficient not supplied
    if (t.values().size() == 1) return t(alpha_deg_, mach_, hint_);  // a constant
    if (!located_ || !t.shares_axes(*located_)) {
      const auto& m = t.cols();
      point_ = t.locate(alpha_deg_, std::clamp(mach_, m.front(), m.back()), hint_);
      located_ = &t;
    }
    return t.at(point_);
  }

 private:
  double alpha_deg_, mach_;
  Table2D::Hint& hint_;
  const Table2D* located_ = nullptr;
  Table2D::Point point_;
};

// The eleven tables at (alpha, Mach), in AeroTables::Coefficient order.
CoefficientSet::Values table_values(const AeroTables& t, double alpha_deg, double mach,
                                    Table2D::Hint& hint) {
  CoefficientSet::Values v;
  if (t.lookup_set.bound()) {
    t.lookup_set.lookup(alpha_deg, mach, hint, v);
    return v;
  }
  CoefficientLookup lookup(alpha_deg, mach, hint);
  const CoefficientSet::Tables tables = t.coefficient_tables();
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = lookup(*tables[k]);
  return v;
}

// Smooth 0 -> 1 over x in [0, 1]: the blend into the large-alpha model, continuous in value and
// slope at both ends.
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Damping on the non-dimensional rates p b/2V, q c/2V, r b/2V; undefined at V -> 0.
void add_damping(const AeroTables& tables, const Eigen::Vector3d& body_rates_rad_s,
                 double airspeed_fps, AeroCoefficients& c) {
  if (airspeed_fps < kMinAirspeedForRatesFps) return;
  const AeroReference& ref = tables.reference;
  const double p_hat = body_rates_rad_s.x() * ref.span_ft / (2.0 * airspeed_fps);
  const double q_hat = body_rates_rad_s.y() * ref.chord_ft / (2.0 * airspeed_fps);
  const double r_hat = body_rates_rad_s.z() * ref.span_ft / (2.0 * airspeed_fps);
  c.cl_rate = c.clp * p_hat + c.clr * r_hat;
  c.cn_rate = c.cnp * p_hat + c.cnr * r_hat;
  c.cm_rate = c.cmq * q_hat;
  c.cl += c.clp * p_hat + c.clr * r_hat;
  c.cn += c.cnp * p_hat + c.cnr * r_hat;
  c.cm += c.cmq * q_hat;
}

// The looked-up derivatives into `c`; returns CX, CZ, Cm as tabulated.
struct Longitudinal {
  double cx, cz, cm;
};
Longitudinal take_values(const CoefficientSet::Values& v, AeroCoefficients& c) {
  using A = AeroTables;
  c.cy_beta = v[A::kCyBeta];
  c.cl_beta = v[A::kClBeta];
  c.cn_beta = v[A::kCnBeta];
  c.clp = v[A::kClp];
  c.clr = v[A::kClr];
  c.cnp = v[A::kCnp];
  c.cnr = v[A::kCnr];
  c.cmq = v[A::kCmq];
  return {v[A::kCx], v[A::kCz], v[A::kCm]};
}

// The envelope rules (docs/models/aerodynamics.md). Tables inside their range, sign-correct at
// negative alpha (COEFO: CZ and Cm odd about their alpha = 0 values, CX and the derivatives
// even; COEF's linear rows are so already); beyond LargeAlpha::blend_start_deg the held values
// blend into the Newtonian / flat-plate model; the longitudinal part scales with cos^2(beta), the
// crossflow share of q, and the lateral part with sin(beta), bounded.
void envelope_coefficients(const AeroTables& t, double alpha_deg, double beta_deg, double mach,
                           Table2D::Hint& hint, AeroCoefficients& c) {
  const LargeAlpha& L = t.large_alpha;
  double a = alpha_deg, b = beta_deg;
  if (std::abs(b) > 90.0) {  // the same air direction, |beta| <= 90
    a += 180.0;
    b = std::copysign(180.0, b) - b;
  }
  a = remainder_of(a, 360.0);
  const double mag = std::abs(a);
  const double sign = a < 0 ? -1.0 : 1.0;
  const double start = L.blend_start_deg;
  const bool linear = t.alpha_rule == AlphaRule::kLinearEnvelope;
  const double at = linear ? std::clamp(a, -start, start) : std::min(mag, start);
  c.lookup_alpha_deg = at;
  auto [cx, cz, cm] = take_values(table_values(t, at, mach, hint), c);
  if (!linear && sign < 0) {
    Table2D::Hint zero_hint = hint;  // this cycle's point stays the remembered one
    const CoefficientSet::Values zero = table_values(t, 0.0, mach, zero_hint);
    const double cz0 = zero[AeroTables::kCz], cm0 = zero[AeroTables::kCm];
    cz = cz0 - (cz - cz0);
    cm = cm0 - (cm - cm0);
  }
  if (mag > start) {
    c.extended = true;
    const double w = smoothstep((mag - start) / (L.blend_end_deg - start));
    const double ar = a * kDegToRad, sa = std::sin(ar), ca = std::cos(ar);
    const double cs = std::cos(start * kDegToRad);
    const auto& m90 = L.normal_force_90.x();
    const double cn90 = L.normal_force_90(std::clamp(mach, m90.front(), m90.back()));
    const auto& m180 = L.axial_force_tail_first.x();
    const double ca180 = L.axial_force_tail_first(std::clamp(mach, m180.front(), m180.back()));
    const double nz = -cn90 * sa * std::abs(sa);
    // The normal force at the centre of pressure, as a moment about the reference point.
    const double nm =
        -nz * (L.center_of_pressure_x_ft - t.reference.moment_ref_ft.x()) / t.reference.chord_ft;
    cx = ca >= 0 ? cx * ca * ca / (cs * cs) : ca180 * ca * ca;
    cz = (1.0 - w) * cz + w * nz;
    cm = (1.0 - w) * cm + w * nm;
  }
  const double br = b * kDegToRad;
  double sb, cb;
  small_angle_sin_cos(br, sb, cb);
  c.cx = cx * cb * cb;
  c.cz = cz * cb * cb;
  c.cm = cm * cb * cb;
  // cy_beta * beta_deg at small beta, bounded by |cy_beta| * 57.3 at 90 deg.
  const double sb_deg = sb * kRadToDeg;
  c.cy = c.cy_beta * sb_deg;
  c.cl = c.cl_beta * sb_deg;
  c.cn = c.cn_beta * sb_deg;
}

}  // namespace

AeroCoefficients aero_coefficients(const AeroTables& tables, double alpha_deg, double beta_deg,
                                   double mach, const Eigen::Vector3d& body_rates_rad_s,
                                   double airspeed_fps) {
  AeroCoefficients c;
  Table2D::Hint fresh;
  aero_coefficients(tables, alpha_deg, beta_deg, mach, body_rates_rad_s, airspeed_fps, fresh, c);
  return c;
}

void aero_coefficients(const AeroTables& tables, double alpha_deg, double beta_deg, double mach,
                       const Eigen::Vector3d& body_rates_rad_s, double airspeed_fps,
                       Table2D::Hint& hint, AeroCoefficients& c) {
  c = AeroCoefficients();
  if (is_envelope_rule(tables.alpha_rule)) {
    envelope_coefficients(tables, alpha_deg, beta_deg, mach, hint, c);
    add_damping(tables, body_rates_rad_s, airspeed_fps, c);
    return;
  }
  double a = alpha_deg;
  if (tables.alpha_rule == AlphaRule::kSeedSpacecraft) {
    // The seed's COEFO, 4.0 item 12, kept selectable (no longer the built-in data's rule):
    // alpha < 0 -> the tables are interrogated with |alpha| (no sign change of CZ or Cm: the
    // seed's rule, acceptable to it because large |alpha| flight is at low q); 60 < alpha <= 90
    // -> the 60 deg values; alpha > 90 -> every coefficient zero. Replaced because aborts fly at
    // negative and large alpha at high q, where it diverges or brakes at no aerodynamic cost.
    a = std::abs(alpha_deg);
    c.extended = a > kSpacecraftTableLimitDeg;
    if (a > kSpacecraftZeroAboveDeg) {
      c.lookup_alpha_deg = a;
      return;
    }
    a = std::min(a, kSpacecraftTableLimitDeg);
  }
  // AlphaRule::kLinear (COEF): alpha as is; the loader builds the rows with linear extrapolation,
  // the seed's "linear function of alpha about the trim value" (item 15).
  c.lookup_alpha_deg = a;
  const Longitudinal l = take_values(table_values(tables, a, mach, hint), c);
  c.cx = l.cx;
  c.cz = l.cz;
  c.cm = l.cm;

  // Lateral coefficients are linear in beta (items 13, 15): any |beta| extends linearly.
  c.cy = c.cy_beta * beta_deg;
  c.cl = c.cl_beta * beta_deg;
  c.cn = c.cn_beta * beta_deg;
  add_damping(tables, body_rates_rad_s, airspeed_fps, c);
}

}  // namespace lass
