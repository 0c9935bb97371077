#pragma once
// Where the built-in files are, one rule for every folder: the environment variable when set
// (not empty); else the installed layout beside the executable, <exe>/../share/lass/<name>
// (/usr/bin/lass reads /usr/share/lass/data), when that folder exists; else the source tree's
// folder compiled in (build/lass reads the tree it was built from).

#include <string>

namespace lass::api {

std::string resource_dir(const char* env_name, const std::string& installed_name,
                         const std::string& source_dir);

std::string data_dir();  // LASS_DATA_DIR, share/lass/data, <source>/data
std::string web_dir();   // LASS_WEB_DIR, share/lass/web, <source>/web (the dashboard)

}  // namespace lass::api
