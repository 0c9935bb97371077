// ATMOS3 (seed 5.5.5): U.S. Standard Atmosphere 1962 (seed reference 1.6), -5 km to 700 km.
// The seed's data block (Appendix A, Figure A-III) is not in the OCR; the tables below carry the
// 1962 standard's defining values under the seed's names:
//   HB(10)  geopotential layer bases, m'        -> kHB
//   ZB(14)  geometric layer bases, m            -> kZB
//   TMB(24) molecular-scale temperature at the bases: TMB(1..10) at HB -> kTMB_H,
//           TMB(11..24) at ZB -> kTMB_Z
//   ALP(24) dTM/dH (K/m') of the HB layers -> kALP_H, dTM/dZ (K/m) of the ZB layers -> kALP_Z
//   XGB(14) molecular weight at ZB, linear in Z between them -> kXGB
#include "core/atmosphere.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/atmosphere_layers.h"
#include "core/constants.h"

namespace lass {
namespace {

using atmos::kM0;

// HB(10): -5 km' (bottom of the tables; same lapse rate as the first layer) to 88.743 km' (90 km
// geometric), where TM becomes linear in geometric altitude.
constexpr std::array<double, 10> kHB = {-5000.0, 0.0,     11000.0, 20000.0, 32000.0,
                                        47000.0, 52000.0, 61000.0, 79000.0, 88743.0};
constexpr std::array<double, 10> kTMB_H = {320.65, 288.15, 216.65, 216.65, 228.65,
                                           270.65, 270.65, 252.65, 180.65, 180.65};
constexpr std::array<double, 10> kALP_H = {-6.5e-3, -6.5e-3, 0.0,     1.0e-3, 2.8e-3,
                                           0.0,     -2.0e-3, -4.0e-3, 0.0,    0.0};
constexpr std::size_t kSeaLevelIndex = 1;

// ZB(14): 90 km to 700 km geometric; the 700 km entry closes the last layer.
constexpr std::array<double, 14> kZB = {90e3,  100e3, 110e3, 120e3, 150e3, 160e3, 170e3,
                                        190e3, 230e3, 300e3, 400e3, 500e3, 600e3, 700e3};
constexpr std::array<double, 14> kTMB_Z = {180.65,  210.65,  260.65,  360.65,  960.65,
                                           1110.65, 1210.65, 1350.65, 1550.65, 1830.65,
                                           2160.65, 2420.65, 2590.65, 2700.65};
constexpr std::array<double, 14> kALP_Z = {3.0e-3,  5.0e-3, 10.0e-3, 20.0e-3, 15.0e-3,
                                           10.0e-3, 7.0e-3, 5.0e-3,  4.0e-3,  3.3e-3,
                                           2.6e-3,  1.7e-3, 1.1e-3,  0.0};
// XGB(14), kg/kmol. The 1962 tables give M at these bases to four figures; 170 km and 230 km are
// 26.45 and 24.69, the values that reproduce the tabulated kinetic temperatures there (some
// ATMOS62-style codes carry 26.40 and 24.70).
constexpr std::array<double, 14> kXGB = {28.9644, 28.88, 28.56, 28.07, 26.92, 26.66, 26.45,
                                         25.85,   24.69, 22.66, 19.94, 17.94, 16.84, 16.17};

static_assert(atmos::gradients_match_temperatures(kHB, kTMB_H, kALP_H), "HB/TMB/ALP disagree");
static_assert(atmos::gradients_match_temperatures(kZB, kTMB_Z, kALP_Z), "ZB/TMB/ALP disagree");
static_assert(kTMB_Z[0] == kTMB_H[9], "TM continuous at 90 km");

struct Tables {
  atmos::GeopotentialProfile<10> lower;
  std::array<double, 14> pz_Pa;  // pressure at ZB
};

Tables build_tables() {
  Tables t{atmos::make_profile(kHB, kTMB_H, kALP_H, kSeaLevelIndex), {}};
  t.pz_Pa[0] = atmos::evaluate(t.lower, atmos::geopotential_m(kZB[0])).p_Pa;
  for (std::size_t i = 1; i < kZB.size(); ++i)
    t.pz_Pa[i] = t.pz_Pa[i - 1] *
                 atmos::pressure_factor_geometric(kTMB_Z[i - 1], kALP_Z[i - 1], kZB[i - 1], kZB[i]);
  return t;
}

const Tables& tables() {
  static const Tables t = build_tables();  // once; no allocation
  return t;
}

// The 1962 model itself, z in [-5 km, 700 km].
AtmosphereRatios us1962(double z) {
  const Tables& t = tables();
  if (z <= kZB[0]) {
    const atmos::MolecularState s = atmos::evaluate(t.lower, atmos::geopotential_m(z));
    return atmos::ratios_from_state(s.tm_K, s.p_Pa, kM0, z);
  }
  const std::size_t i = segment_index(std::span<const double>(kZB), z);
  const double f = (z - kZB[i]) / (kZB[i + 1] - kZB[i]);
  const double tm = kTMB_Z[i] + kALP_Z[i] * (z - kZB[i]);
  const double p = t.pz_Pa[i] * atmos::pressure_factor_geometric(kTMB_Z[i], kALP_Z[i], kZB[i], z);
  const double m = kXGB[i] + f * (kXGB[i + 1] - kXGB[i]);
  return atmos::ratios_from_state(tm, p, m, z);
}

// atmos3_tabulated's table: per layer of the model (geometric bases, -5 km to the 500 km
// ceiling), `count` equal cubics from `first` on, each in t = (z - its start) / its width.
struct Cubic {
  std::array<double, 4> c;  // value = ((c3 t + c2) t + c1) t + c0
  double at(double t) const { return ((c[3] * t + c[2]) * t + c[1]) * t + c[0]; }
};
struct CubicSegment {
  Cubic pressure, density, sound;
};
struct RatioTable {
  std::vector<double> base_m;  // layer bases, the ceiling last
  std::vector<double> per_m;   // cubics per metre in each layer
  std::vector<std::size_t> first, count;
  std::vector<CubicSegment> cubic;
};

// The cubic through v(0), v(1/3), v(2/3), v(1): Newton's forward differences in monomial form.
Cubic through(double v0, double v1, double v2, double v3) {
  const double d1 = v1 - v0, d2 = v2 - 2 * v1 + v0, d3 = v3 - 3 * v2 + 3 * v1 - v0;
  return {{v0, 3 * d1 - 1.5 * d2 + d3, 4.5 * (d2 - d3), 4.5 * d3}};
}

// A layer's n equal cubics, [z0, z1] (its ends taken just inside it: atmos3 at a base is one
// side's, and the sound ratio steps at 90 km).
std::vector<CubicSegment> layer_cubics(double z0, double z1, std::size_t n) {
  std::vector<CubicSegment> out;
  const double width = (z1 - z0) / static_cast<double>(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double a = z0 + static_cast<double>(j) * width;
    const double a_in = j == 0 ? std::nextafter(z0, z1) : a;
    const double b_in = j + 1 == n ? std::nextafter(z1, z0) : a + width;
    const AtmosphereRatios r[4] = {atmos3(a_in), atmos3(a + width / 3), atmos3(a + 2 * width / 3),
                                   atmos3(b_in)};
    auto fit = [&](double AtmosphereRatios::*v) {
      return through(r[0].*v, r[1].*v, r[2].*v, r[3].*v);
    };
    out.push_back({fit(&AtmosphereRatios::pressure), fit(&AtmosphereRatios::density),
                   fit(&AtmosphereRatios::speed_of_sound)});
  }
  return out;
}

// The largest relative error of those cubics, at the two points of each where a cubic through
// its ends and thirds errs most: t = 0.1208 and 0.8792, the outer extremes of the product
// t (t - 1/3) (t - 2/3) (t - 1).
double layer_error(double z0, double z1, const std::vector<CubicSegment>& cubics) {
  const double width = (z1 - z0) / static_cast<double>(cubics.size());
  double worst = 0;
  for (std::size_t j = 0; j < cubics.size(); ++j)
    for (double u : {0.1208, 0.8792}) {
      const AtmosphereRatios r = atmos3(z0 + (static_cast<double>(j) + u) * width);
      const CubicSegment& c = cubics[j];
      worst = std::max({worst, std::abs(c.pressure.at(u) / r.pressure - 1),
                        std::abs(c.density.at(u) / r.density - 1),
                        std::abs(c.sound.at(u) / r.speed_of_sound - 1)});
    }
  return worst;
}

RatioTable build_ratio_table() {
  RatioTable t;
  for (std::size_t i = 0; i + 1 < kHB.size(); ++i)  // HB(10) = 88.743 km' is ZB(1) = 90 km
    t.base_m.push_back(atmos::kEarthRadiusM * kHB[i] / (atmos::kEarthRadiusM - kHB[i]));
  for (double z : kZB)
    if (z <= kAtmos3LassCeilingM) t.base_m.push_back(z);
  t.base_m.front() = kAtmos3MinAltitudeM;  // -5 km' is lower than -5 km: start at the range
  for (std::size_t i = 0; i + 1 < t.base_m.size(); ++i) {
    const double z0 = t.base_m[i], z1 = t.base_m[i + 1];
    // The fewest cubics within the tolerance: the error falls as the fourth power of their
    // length, so each try scales the count by that rule (with 10 % to spare) until one holds.
    std::size_t n = static_cast<std::size_t>(std::ceil((z1 - z0) / 2000.0));
    std::vector<CubicSegment> cubics = layer_cubics(z0, z1, n);
    for (double e = layer_error(z0, z1, cubics); e > kAtmos3TableTolerance;
         e = layer_error(z0, z1, cubics)) {
      const double grow = 1.1 * std::pow(e / kAtmos3TableTolerance, 0.25);
      n = std::max(n + 1, static_cast<std::size_t>(std::ceil(static_cast<double>(n) * grow)));
      cubics = layer_cubics(z0, z1, n);
    }
    t.first.push_back(t.cubic.size());
    t.count.push_back(n);
    t.per_m.push_back(static_cast<double>(n) / (z1 - z0));
    t.cubic.insert(t.cubic.end(), cubics.begin(), cubics.end());
  }
  return t;
}

}  // namespace

AeroAtmosphereRatios atmos3_tabulated(double z, std::size_t& layer_hint) noexcept {
  static const RatioTable t = build_ratio_table();  // once
  if (!(z >= kAtmos3MinAltitudeM)) {
    const double n = std::numeric_limits<double>::quiet_NaN();
    return {n, n, n};
  }
  if (z > kAtmos3LassCeilingM) return {0.0, 0.0, kAtmos3SoundRatioAbove90km};
  const std::size_t layer = segment_index(t.base_m, z, layer_hint);
  const double x = (z - t.base_m[layer]) * t.per_m[layer];
  const std::size_t j = std::min(static_cast<std::size_t>(x), t.count[layer] - 1);
  const CubicSegment& s = t.cubic[t.first[layer] + j];
  const double u = x - static_cast<double>(j);
  return {s.pressure.at(u), s.density.at(u), s.sound.at(u)};
}

AltitudeRange atmos3_range(const Atmos3Options& options) {
  return {kAtmos3MinAltitudeM,
          options.lass_limits ? std::numeric_limits<double>::infinity() : kAtmos3MaxAltitudeM};
}

AtmosphereRatios atmos3(double z, const Atmos3Options& options) noexcept {
  const AltitudeRange range = atmos3_range(options);
  if (!(z >= range.min_m && z <= range.max_m)) return atmos::nan_ratios();  // NaN fails both
  if (!options.lass_limits) return us1962(z);
  // 5.5.5: "All outputs are set to zero above 500,000 meters, except for the speed of sound ratio
  // which is set to 0.791785926 above 90,000 meters" - so the held sound ratio survives above
  // 500 km too (it keeps AERO's Mach number finite).
  if (z > kAtmos3LassCeilingM) {
    AtmosphereRatios r{};
    r.speed_of_sound = kAtmos3SoundRatioAbove90km;
    return r;
  }
  AtmosphereRatios r = us1962(z);
  if (z > kAtmos3SoundHoldAltitudeM) r.speed_of_sound = kAtmos3SoundRatioAbove90km;
  return r;
}

AtmosphereProperties dimensional(const AtmosphereRatios& r) {
  return {r.pressure * kSeaLevelPressurePsf, r.density * kSeaLevelDensitySlugFt3,
          r.temperature * kSeaLevelTemperatureK, r.molecular_temperature * kSeaLevelTemperatureK,
          r.speed_of_sound * kSeaLevelSpeedOfSoundFps};
}

}  // namespace lass
