#pragma once
// The `dispersions` block of a scenario (docs/montecarlo.md) and the `vehicle_overrides` a case
// scenario carries: JSON pointers into the scenario ("/scenario/...") or into the vehicle
// document it flies ("/vehicle/..."), each of which must exist and hold a number (Basilisk
// shipped dispersions on nested attributes that were silently never applied: here a path that
// does not resolve is refused, naming it).
//
// Random streams: parameter p of case k draws from a counter-based generator keyed by
// (seed, k, p) and a draw counter alone (SplitMix64 finaliser over the key), so a case's values
// do not depend on the thread or process count or the order the cases are flown in (RocketPy's
// users found serial and parallel results differ with per-worker seeds), and adding a parameter
// leaves the others' draws alone.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/errors.h"

namespace lass::api {

struct DispersedParameter {
  enum class Distribution { kNormal, kUniform, kChoice };
  std::string path;  // "/scenario/..." or "/vehicle/..."
  Distribution distribution = Distribution::kNormal;
  double nominal = 0;           // the value at `path` in the undispersed documents
  double sigma = 0;             // normal: absolute (sigma, or sigma_fraction x |nominal|)
  double truncate_sigma = 0;    // normal: redrawn beyond this many sigma (0: not truncated)
  double low = 0, high = 0;     // uniform on [low, high)
  std::vector<double> choices;  // choice: one of these, equally likely
};

struct Dispersions {
  std::uint64_t seed = 1;
  std::size_t cases = 100;
  std::vector<DispersedParameter> parameters;
};

// The number a JSON pointer names in `scenario` (the complete document) or `vehicle`; nullptr
// when the path does not resolve to a number (or names neither document).
const nlohmann::json* dispersed_value(const std::string& path, const nlohmann::json& scenario,
                                      const nlohmann::json& vehicle);

// Reads the block (`block` is its complete JSON object) against the documents it disperses;
// errors under /dispersions/... are appended.
Dispersions read_dispersions(const nlohmann::json& block, const nlohmann::json& scenario,
                             const nlohmann::json& vehicle, std::vector<FieldError>& errors);

// Parameter p's value in case k.
double draw(const Dispersions& d, std::size_t k, std::size_t p);

// The uniform double in [0, 1) of counter `n` of stream (seed, case, parameter).
double stream_uniform(std::uint64_t seed, std::uint64_t case_index, std::uint64_t parameter,
                      std::uint64_t n);

// Applies `vehicle_overrides` ([{path, value}], pointers into the vehicle document) to
// `vehicle`; a path that does not resolve to a number is an error under /vehicle_overrides/i.
void apply_vehicle_overrides(const nlohmann::json& overrides, nlohmann::json& vehicle,
                             std::vector<FieldError>& errors);

}  // namespace lass::api
