#pragma once
// ATMOS3 (seed 5.5.5, Table XII): the U.S. Standard Atmosphere 1962 from -5 km to 700 km geometric
// altitude, as ratios AN(I) to the sea-level values, plus AERO's step (5.5.2) that multiplies the
// ratios by the sea-level constants of core/constants.h. Model, sources and edge rules:
// docs/models/atmosphere.md.

#include <cstddef>

namespace lass {

// LASS edge rules of 5.5.5. With lass_limits off the 1962 model itself is evaluated to 700 km.
struct Atmos3Options {
  bool lass_limits = true;
};

// AN(I) of Table XII, each a ratio to its sea-level value.
struct AtmosphereRatios {
  double pressure;
  double density;
  double temperature;            // kinetic temperature T = TM * M / M0
  double molecular_temperature;  // molecular-scale temperature TM
  double speed_of_sound;
  double gravity;
  double molecular_weight;
  double viscosity;  // Sutherland's law on the kinetic temperature
};

// Altitudes (geometric, m) a model accepts; outside them it returns all-NaN ratios.
struct AltitudeRange {
  double min_m;
  double max_m;  // +infinity where every altitude above min_m has defined outputs
};

inline constexpr double kAtmos3MinAltitudeM = -5000.0;             // bottom of the 1962 tables
inline constexpr double kAtmos3MaxAltitudeM = 700000.0;            // top of the 1962 tables
inline constexpr double kAtmos3LassCeilingM = 500000.0;            // 5.5.5: all outputs zero above
inline constexpr double kAtmos3SoundHoldAltitudeM = 90000.0;       // 5.5.5: sound ratio held above
inline constexpr double kAtmos3SoundRatioAbove90km = 0.791785926;  // 5.5.5, as printed

// [-5 km, +inf) with the LASS limits (zero outputs above 500 km); [-5 km, 700 km] without.
AltitudeRange atmos3_range(const Atmos3Options& options = {});

// ATMOS3. Hot path: no allocation, no exceptions. Outside atmos3_range (or NaN altitude) every
// field is NaN: the caller (api/cli) validates first; NaN makes a skipped check visible downstream.
AtmosphereRatios atmos3(double geometric_altitude_m, const Atmos3Options& options = {}) noexcept;

// The ratios in LASS units, as AERO forms them (5.5.2): ratio times sea-level value.
struct AtmosphereProperties {
  double pressure_psf;
  double density_slug_ft3;
  double temperature_K;
  double molecular_temperature_K;
  double speed_of_sound_fps;
};
AtmosphereProperties dimensional(const AtmosphereRatios& ratios);

// The three ratios AERO reads each minor cycle (5.5.2): pressure (for the engines' back
// pressure), density and speed of sound.
struct AeroAtmosphereRatios {
  double pressure;
  double density;
  double speed_of_sound;
};

// The tabulated ATMOS3's relative error where its cubics err most (each layer's count is the
// fewest that keep within it).
inline constexpr double kAtmos3TableTolerance = 5e-10;

// ATMOS3 (LASS limits) as the seed itself used it, from a table (5.5.5: Table XII): within each
// layer of the 1962 model, equal cubics in geometric altitude through four points of atmos3 each
// (its ends, just inside the layer, and thirds), as few as keep kAtmos3TableTolerance; built
// once (1,285 cubics, 123 KB: small enough to stay in cache). Against atmos3 every ratio is
// within 1e-9 relative (tests/core/atmosphere_test.cpp); the layers' kinks are knots, and the
// edge rules are atmos3's (NaN below -5 km and for NaN, zero above 500 km, the sound ratio held
// above 90 km). No power, exponential or logarithm: AERO's hot path. `layer_hint`:
// segment_index's hint over the layers (any value gives the same ratios).
AeroAtmosphereRatios atmos3_tabulated(double geometric_altitude_m,
                                      std::size_t& layer_hint) noexcept;

}  // namespace lass
