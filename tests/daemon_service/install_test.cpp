// `cmake --install` of this build puts every piece where the issue says it belongs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "proprio_test/process.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::test {
namespace {

namespace fs = std::filesystem;

TEST(Install, EveryPieceLandsInItsPlace) {
  const fs::path build = fs::path(PROPRIO_BIN_DIR).parent_path();
  if (!fs::exists(fs::path(PROPRIO_BIN_DIR) / "propriod") || !fs::exists(fs::path(PROPRIO_BIN_DIR) / "proprio")) {
    GTEST_SKIP() << "propriod/proprio are not built in " << PROPRIO_BIN_DIR << ": install NOT tested";
  }
  TempDir dest;
  std::string out;
  ASSERT_EQ(run_command("DESTDIR='" + dest.path() + "' cmake --install '" + build.string() + "'", out), 0) << out;
  // The install prefix is the build's; find it from where propriod landed.
  fs::path prefix;
  for (const auto& entry : fs::recursive_directory_iterator(dest.path())) {
    if (entry.path().filename() == "propriod" && entry.path().parent_path().filename() == "bin") {
      prefix = entry.path().parent_path().parent_path();
    }
  }
  ASSERT_FALSE(prefix.empty()) << out;
  for (const char* file : {"bin/proprio", "lib/systemd/system/propriod.service", "lib/systemd/user/propriod.service",
                           "include/proprio/shm.h"}) {
    EXPECT_TRUE(fs::exists(prefix / file)) << file << "\n" << out;
  }
  bool pc = false, cmake_config = false, library = false, config = false;
  for (const auto& entry : fs::recursive_directory_iterator(dest.path())) {
    const std::string name = entry.path().filename().string();
    pc |= name == "proprio-shm.pc";
    cmake_config |= name == "proprio_shmConfig.cmake";
    library |= name == "libproprio_shm.so";
    config |= name == "propriod.toml" && entry.path().parent_path().filename() == "proprio";
  }
  EXPECT_TRUE(pc);
  EXPECT_TRUE(cmake_config);
  EXPECT_TRUE(library);
  EXPECT_TRUE(config);
  if (fs::exists(fs::path(PROPRIO_SOURCE_DIR) / "udev/70-proprio.rules")) {
    EXPECT_TRUE(fs::exists(prefix / "lib/udev/rules.d/70-proprio.rules"));
  }
  // The installed unit starts the installed binary.
  std::ifstream unit(prefix / "lib/systemd/system/propriod.service");
  std::stringstream text;
  text << unit.rdbuf();
  EXPECT_NE(text.str().find("ExecStart=" + (fs::path("/") / fs::relative(prefix, dest.path()) / "bin/propriod").string()),
            std::string::npos)
      << text.str();
}

}  // namespace
}  // namespace proprio::test
