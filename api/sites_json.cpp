#include "api/sites_json.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "api/errors.h"
#include "api/install_paths.h"
#include "api/json_reader.h"
#include "core/constants.h"
#include "core/earth.h"

namespace lass::api {

using nlohmann::json;

std::string builtin_sites_path() {
  return data_dir() + "/sites/landing-sites.json";
}

namespace {

std::vector<AbortSite> read_sites(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ValidationError(path, {{"", "cannot open the file for reading"}});
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw ValidationError(path, {{"", std::string("malformed JSON: ") + e.what()}});
  }
  std::vector<FieldError> errors;
  JsonReader root(doc, "", errors);
  root.one_of("schema", {"lass-sites/1"});
  // The guidance's site latitude is geocentric on the LASS earth (TLAT): tan(lat_c) =
  // (1 - f)^2 tan(lat_g) for a point on the ellipsoid.
  const double k = std::pow(1.0 - EarthModel::lass_default().flattening, 2);
  std::vector<AbortSite> sites;
  for (JsonReader& r : root.array_of("sites")) {
    AbortSite s;
    s.name = r.string("name");
    const double lat_g = r.in_range("lat_deg", -90, 90);
    s.lat_deg = std::atan(k * std::tan(lat_g * kDegToRad)) * kRadToDeg;
    s.lon_deg = r.in_range("lon_deg", -180, 180);
    sites.push_back(s);  // the other members (ICAO, runway, role, sources) are for readers
  }
  if (!errors.empty()) throw ValidationError(path, errors);
  return sites;
}

}  // namespace

const std::vector<AbortSite>& builtin_sites() {
  static std::once_flag once;
  static std::vector<AbortSite> sites;
  std::call_once(once, [] { sites = read_sites(builtin_sites_path()); });
  return sites;
}

}  // namespace lass::api
