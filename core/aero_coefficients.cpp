// COEF (5.5.3) and COEFO (5.5.4): body-axis aerodynamic coefficients from Tables X and XI.
#include <algorithm>
#include <cmath>

#include "core/aero.h"

namespace lass {
namespace {

// Seed spacecraft rule (section 4.0 item 12): tables valid to 60 deg.
constexpr double kSpacecraftTableLimitDeg = 60.0;
constexpr double kSpacecraftZeroAboveDeg = 90.0;
constexpr double kMinAirspeedForRatesFps = 1.0;

// One coefficient at (alpha, Mach); Mach held at the table's end columns whatever extrapolation
// the table was built with (COEF's scale factor SF is taken between bracketing Mach entries).
// The coefficients of one configuration share their break points (api's loader makes them with
// Table2D::with_values): the point located in the first serves the others, with the same values
// each table's own lookup gives. Tables on other break points locate their own.
class CoefficientLookup {
 public:
  CoefficientLookup(double alpha_deg, double mach) : alpha_deg_(alpha_deg), mach_(mach) {}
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
  Table2D::Hint hint_;
  const Table2D* located_ = nullptr;
  Table2D::Point point_;
};

}  // namespace

AeroCoefficients aero_coefficients(const AeroTables& tables, double alpha_deg, double beta_deg,
                                   double mach, const Eigen::Vector3d& body_rates_rad_s,
                                   double airspeed_fps) {
  AeroCoefficients c;
  double a = alpha_deg;
  if (tables.alpha_rule == AlphaRule::kSeedSpacecraft) {
    // COEFO, 4.0 item 12: alpha < 0 -> the tables are interrogated with |alpha| (no sign change
    // of CZ or Cm: the seed's rule, acceptable because large |alpha| flight is at low q);
    // 60 < alpha <= 90 -> the 60 deg values; alpha > 90 -> every coefficient zero.
    a = std::abs(alpha_deg);
    if (a > kSpacecraftZeroAboveDeg) {
      c.lookup_alpha_deg = a;
      c.zeroed = true;
      return c;
    }
    a = std::min(a, kSpacecraftTableLimitDeg);
  }
  // AlphaRule::kLinear (COEF): alpha as is; the loader builds the rows with linear extrapolation,
  // the seed's "linear function of alpha about the trim value" (item 15).
  c.lookup_alpha_deg = a;
  CoefficientLookup lookup(a, mach);
  c.cx = lookup(tables.cx);
  c.cz = lookup(tables.cz);
  c.cm = lookup(tables.cm);
  c.cy_beta = lookup(tables.cy_beta);
  c.cl_beta = lookup(tables.cl_beta);
  c.cn_beta = lookup(tables.cn_beta);
  c.clp = lookup(tables.clp);
  c.clr = lookup(tables.clr);
  c.cnp = lookup(tables.cnp);
  c.cnr = lookup(tables.cnr);
  c.cmq = lookup(tables.cmq);

  // Lateral coefficients are linear in beta (items 13, 15): any |beta| extends linearly.
  c.cy = c.cy_beta * beta_deg;
  c.cl = c.cl_beta * beta_deg;
  c.cn = c.cn_beta * beta_deg;

  // Damping on the non-dimensional rates p b/2V, q c/2V, r b/2V; undefined at V -> 0.
  if (airspeed_fps >= kMinAirspeedForRatesFps) {
    const AeroReference& ref = tables.reference;
    const double p_hat = body_rates_rad_s.x() * ref.span_ft / (2.0 * airspeed_fps);
    const double q_hat = body_rates_rad_s.y() * ref.chord_ft / (2.0 * airspeed_fps);
    const double r_hat = body_rates_rad_s.z() * ref.span_ft / (2.0 * airspeed_fps);
    c.cl += c.clp * p_hat + c.clr * r_hat;
    c.cn += c.cnp * p_hat + c.cnr * r_hat;
    c.cm += c.cmq * q_hat;
  }
  return c;
}

}  // namespace lass
