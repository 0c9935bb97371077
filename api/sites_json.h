#pragma once
// The built-in landing sites of the abort-mode determinator (data/sites/landing-sites.json,
// schema "lass-sites/1", provenance in data/sites/PROVENANCE.md): WGS84 geodetic reference
// points, turned into the geocentric TLAT the abort guidance flies to (5.9.2).

#include <string>
#include <vector>

#include "core/scenario.h"

namespace lass::api {

// Path of the built-in list, in api::data_dir() (api/install_paths.h).
std::string builtin_sites_path();

// The built-in list, read once (a missing or malformed file is a ValidationError naming it).
const std::vector<AbortSite>& builtin_sites();

}  // namespace lass::api
