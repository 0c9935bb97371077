#include "api/dispersions.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "api/document_fields.h"
#include "api/json_reader.h"
#include "core/constants.h"

namespace lass::api {

using nlohmann::json;

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

const json* pointed(const json& doc, const std::string& pointer) {
  try {
    const json::json_pointer p(pointer);
    if (!doc.contains(p)) return nullptr;
    return &doc.at(p);
  } catch (const json::exception&) {  // not a JSON pointer, or an array index that is not one
    return nullptr;
  }
}

// Box-Muller on two draws of the stream (the cosine branch): deterministic, no state.
double standard_normal(std::uint64_t seed, std::uint64_t k, std::uint64_t p, std::uint64_t n) {
  const double u1 = 1.0 - stream_uniform(seed, k, p, 2 * n);  // (0, 1]
  const double u2 = stream_uniform(seed, k, p, 2 * n + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

// A number held to its table row, or the error at `at`.
std::optional<double> checked(const json& v, const std::string& row_path, const std::string& at,
                              std::vector<FieldError>& errors) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    errors.push_back({at, short_value(v) + ": must be a finite number"});
    return std::nullopt;
  }
  const FieldSpec& f = launch_scenario_field(row_path);
  if (!in_range(f, v.get<double>())) {
    errors.push_back({at, short_value(v) + ": " + range_message(f)});
    return std::nullopt;
  }
  return v.get<double>();
}

// A member of a parameter object: a number within its row's range, or absent.
std::optional<double> member_number(const json& param, const char* key, const std::string& at,
                                    std::vector<FieldError>& errors) {
  if (!param.contains(key) || param[key].is_null()) return std::nullopt;
  return checked(param[key], std::string("dispersions/parameters/") + key, at + "/" + key, errors);
}

}  // namespace

double stream_uniform(std::uint64_t seed, std::uint64_t case_index, std::uint64_t parameter,
                      std::uint64_t n) {
  std::uint64_t x = splitmix64(seed);
  x = splitmix64(x ^ case_index);
  x = splitmix64(x ^ parameter);
  x = splitmix64(x ^ n);
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

const json* dispersed_value(const std::string& path, const json& scenario, const json& vehicle) {
  const json* v = nullptr;
  if (path.rfind("/scenario/", 0) == 0)
    v = pointed(scenario, path.substr(9));
  else if (path.rfind("/vehicle/", 0) == 0)
    v = pointed(vehicle, path.substr(8));
  return v && v->is_number() ? v : nullptr;
}

Dispersions read_dispersions(const json& block, const json& scenario, const json& vehicle,
                             std::vector<FieldError>& errors) {
  Dispersions d;
  if (!block.is_object()) {
    errors.push_back({"/dispersions", short_value(block) + ": must be an object"});
    return d;
  }
  for (const auto& [key, value] : block.items())
    if (key != "seed" && key != "cases" && key != "parameters")
      errors.push_back({"/dispersions/" + key, short_value(value) + ": unknown field"});
  const json& seed = block.at("seed");
  if (!seed.is_number_integer() || seed.get<double>() < 0)
    errors.push_back({"/dispersions/seed", short_value(seed) + ": must be a whole number >= 0"});
  else
    d.seed = seed.get<std::uint64_t>();
  const json& cases = block.at("cases");
  if (!cases.is_number_integer() || cases.get<double>() < 1 || cases.get<double>() > 100000)
    errors.push_back(
        {"/dispersions/cases", short_value(cases) + ": must be a whole number in [1, 100000]"});
  else
    d.cases = cases.get<std::size_t>();
  const json& params = block.at("parameters");
  if (!params.is_array()) {
    errors.push_back({"/dispersions/parameters", short_value(params) + ": must be an array"});
    return d;
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string at = "/dispersions/parameters/" + std::to_string(i);
    const json& p = params[i];
    if (!p.is_object()) {
      errors.push_back({at, short_value(p) + ": must be an object"});
      continue;
    }
    for (const auto& [key, value] : p.items())
      if (key != "path" && key != "distribution" && key != "sigma" && key != "sigma_fraction" &&
          key != "truncate_sigma" && key != "low" && key != "high" && key != "values")
        errors.push_back({at + "/" + key, short_value(value) + ": unknown field"});
    DispersedParameter x;
    if (!p.contains("path") || !p["path"].is_string()) {
      errors.push_back({at + "/path", "required: a JSON pointer /scenario/... or /vehicle/..."});
      continue;
    }
    x.path = p["path"].get<std::string>();
    if (x.path.rfind("/scenario/dispersions", 0) == 0 ||
        x.path.rfind("/scenario/vehicle_overrides", 0) == 0) {
      errors.push_back(
          {at + "/path", "\"" + x.path + "\": the study's own blocks are not dispersed"});
      continue;
    }
    const json* nominal = dispersed_value(x.path, scenario, vehicle);
    if (!nominal) {
      errors.push_back({at + "/path", "\"" + x.path +
                                          "\": must name a number in the scenario (/scenario/...) "
                                          "or in its vehicle document (/vehicle/...)"});
      continue;
    }
    x.nominal = nominal->get<double>();
    const std::string dist = p.value("distribution", std::string());
    const auto sigma = member_number(p, "sigma", at, errors);
    const auto fraction = member_number(p, "sigma_fraction", at, errors);
    const auto truncate = member_number(p, "truncate_sigma", at, errors);
    const auto low = member_number(p, "low", at, errors);
    const auto high = member_number(p, "high", at, errors);
    if (dist == "normal") {
      x.distribution = DispersedParameter::Distribution::kNormal;
      if (sigma.has_value() == fraction.has_value())
        errors.push_back({at + "/sigma",
                          "a normal distribution needs exactly one of sigma and "
                          "sigma_fraction"});
      else if (!(sigma.value_or(*fraction) >= 0))
        errors.push_back({at + (sigma ? "/sigma" : "/sigma_fraction"),
                          short_value(sigma.value_or(*fraction)) + ": must not be negative"});
      else
        x.sigma = sigma ? *sigma : *fraction * std::abs(x.nominal);
      if (truncate && !(*truncate >= 1))
        errors.push_back({at + "/truncate_sigma",
                          short_value(*truncate) + ": must be at least 1 (or absent: none)"});
      else
        x.truncate_sigma = truncate.value_or(0.0);
    } else if (dist == "uniform") {
      x.distribution = DispersedParameter::Distribution::kUniform;
      if (!low || !high || !(*high > *low))
        errors.push_back({at + "/high", "a uniform distribution needs low and high, high > low"});
      else {
        x.low = *low;
        x.high = *high;
      }
    } else if (dist == "choice") {
      x.distribution = DispersedParameter::Distribution::kChoice;
      const json values = p.value("values", json::array());
      const std::size_t before = errors.size();
      if (!values.is_array() || values.empty())
        errors.push_back({at + "/values", "a choice needs a non-empty array of numbers"});
      else
        for (std::size_t i = 0; i < values.size(); ++i)
          if (const auto v = checked(values[i], "dispersions/parameters/values",
                                     at + "/values/" + std::to_string(i), errors))
            x.choices.push_back(*v);
      if (errors.size() != before) x.choices.clear();
    } else {
      errors.push_back({at + "/distribution", short_value(p.value("distribution", json())) +
                                                  ": must be one of normal, uniform, choice"});
    }
    d.parameters.push_back(x);
  }
  return d;
}

double draw(const Dispersions& d, std::size_t k, std::size_t p) {
  const DispersedParameter& x = d.parameters[p];
  switch (x.distribution) {
    case DispersedParameter::Distribution::kNormal:
      for (std::uint64_t n = 0;; ++n) {  // truncation by redrawing: P(redraw) <= 32 % at 1 sigma
        const double z = standard_normal(d.seed, k, p, n);
        if (x.truncate_sigma == 0 || std::abs(z) <= x.truncate_sigma || n == 1000)
          return x.nominal + x.sigma * z;
      }
    case DispersedParameter::Distribution::kUniform:
      return x.low + (x.high - x.low) * stream_uniform(d.seed, k, p, 0);
    case DispersedParameter::Distribution::kChoice: {
      const auto i = static_cast<std::size_t>(stream_uniform(d.seed, k, p, 0) *
                                              static_cast<double>(x.choices.size()));
      return x.choices[std::min(i, x.choices.size() - 1)];
    }
  }
  return x.nominal;
}

void apply_vehicle_overrides(const json& overrides, json& vehicle,
                             std::vector<FieldError>& errors) {
  if (!overrides.is_array()) return;  // the scenario reader reports the type
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string at = "/vehicle_overrides/" + std::to_string(i);
    const json& o = overrides[i];
    if (!o.is_object() || !o.contains("path") || !o["path"].is_string() || !o.contains("value")) {
      errors.push_back({at, short_value(o) + ": must be {\"path\": pointer, \"value\": number}"});
      continue;
    }
    for (const auto& [key, value] : o.items())
      if (key != "path" && key != "value")
        errors.push_back({at + "/" + key, short_value(value) + ": unknown field"});
    const auto value = checked(o["value"], "vehicle_overrides/value", at + "/value", errors);
    if (!value) continue;
    const std::string path = o["path"].get<std::string>();
    const json* v = dispersed_value("/vehicle" + path, json::object(), vehicle);
    if (!v) {
      errors.push_back(
          {at + "/path", "\"" + path + "\": must name a number in the vehicle document"});
      continue;
    }
    vehicle[json::json_pointer(path)] = *value;
  }
}

}  // namespace lass::api
