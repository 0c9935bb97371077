// The built-in folders' lookup (api/install_paths.h): the environment variable first, then
// share/lass/<name> beside the executable (here the test binary's), then the source tree's.
#include "api/install_paths.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace lass::api {
namespace {

namespace fs = std::filesystem;

TEST(InstallPaths, EnvironmentThenBesideTheExecutableThenTheSourceTree) {
  const std::string name = "install-paths-test-" + std::to_string(::getpid());
  const char* var = "LASS_INSTALL_PATHS_TEST_DIR";
  ::unsetenv(var);
  EXPECT_EQ(resource_dir(var, name, "/source/tree/x"), "/source/tree/x");  // nothing installed

  const fs::path installed =
      fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "share" / "lass" / name;
  fs::create_directories(installed);
  EXPECT_EQ(resource_dir(var, name, "/source/tree/x"), installed.string());

  ::setenv(var, "/from/the/environment", 1);
  EXPECT_EQ(resource_dir(var, name, "/source/tree/x"), "/from/the/environment");
  ::setenv(var, "", 1);  // empty: as if unset
  EXPECT_EQ(resource_dir(var, name, "/source/tree/x"), installed.string());
  ::unsetenv(var);
  std::error_code ec;  // share/lass and share go too when nothing else is in them
  fs::remove(installed, ec);
  fs::remove(installed.parent_path(), ec);                // share/lass
  fs::remove(installed.parent_path().parent_path(), ec);  // share
  EXPECT_EQ(resource_dir(var, name, "/source/tree/x"), "/source/tree/x");
}

TEST(InstallPaths, TheSourceTreeBuildFindsItsOwnDataAndDashboard) {
  if (std::getenv("LASS_DATA_DIR") || std::getenv("LASS_WEB_DIR")) GTEST_SKIP();
  EXPECT_EQ(fs::canonical(data_dir()), fs::canonical(fs::path(LASS_SOURCE_DIR) / "data"));
  EXPECT_EQ(fs::canonical(web_dir()), fs::canonical(fs::path(LASS_SOURCE_DIR) / "web"));
}

}  // namespace
}  // namespace lass::api
