#include "api/install_paths.h"

#include <cstdlib>
#include <filesystem>

namespace lass::api {

namespace fs = std::filesystem;

std::string resource_dir(const char* env_name, const std::string& installed_name,
                         const std::string& source_dir) {
  if (const char* env = std::getenv(env_name); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "lass" / installed_name;
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return source_dir;
}

std::string data_dir() {
  return resource_dir("LASS_DATA_DIR", "data", LASS_SOURCE_DATA_DIR);
}

std::string web_dir() {
  return resource_dir("LASS_WEB_DIR", "web", LASS_SOURCE_WEB_DIR);
}

}  // namespace lass::api
