// The shipped unit files: systemd accepts them, they say what the service needs, and the
// system unit's hardening stays at or below an exposure of 2.0.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "proprio_test/process.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::test {
namespace {

const std::string kUnits = std::string(PROPRIO_SOURCE_DIR) + "/systemd/";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have_systemd_analyze() {
  std::string out;
  return run_command("command -v systemd-analyze", out) == 0;
}

// verify checks that ExecStart= exists; point it at a binary that does (syntax is what we test).
std::string with_existing_binary(const TempDir& dir, const std::string& unit) {
  const std::string text = std::regex_replace(read(kUnits + unit), std::regex("/usr/bin/propriod"), "/bin/true");
  return dir.write(unit, text);
}

TEST(SystemUnit, HasWhatTheServiceNeeds) {
  const std::string unit = read(kUnits + "propriod.service");
  ASSERT_FALSE(unit.empty());
  for (const char* line : {"Type=notify", "WatchdogSec=", "Restart=on-failure", "RuntimeDirectory=proprio",
                           "StateDirectory=proprio", "DeviceAllow=char-hidraw rw", "DeviceAllow=char-usb_device rw",
                           "ExecReload=/bin/kill -HUP $MAINPID"}) {
    EXPECT_NE(unit.find(std::string("\n") + line), std::string::npos) << line;
  }
  // /dev/hidraw* and the ring in /dev/shm must stay visible.
  EXPECT_EQ(unit.find("\nPrivateDevices=yes"), std::string::npos);
  EXPECT_EQ(unit.find("\nPrivateIPC=yes"), std::string::npos);
  EXPECT_EQ(unit.find("\nRemoveIPC=yes"), std::string::npos);
}

TEST(SystemUnit, SecurityExposureIsAtMostTwo) {
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze is not installed: unit hardening NOT checked";
  std::string out;
  const int rc = run_command("systemd-analyze security --offline=true '" + kUnits + "propriod.service'", out);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("Overall exposure level for propriod.service: ([0-9.]+)")))
      << "rc=" << rc << "\n" << out;
  const double exposure = std::stod(m[1].str());
  RecordProperty("exposure", m[1].str());
  EXPECT_LE(exposure, 2.0) << out;
}

TEST(SystemUnit, SystemdAcceptsIt) {
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze is not installed: unit NOT verified";
  TempDir dir;
  std::string out;
  const int rc = run_command("systemd-analyze verify '" + with_existing_binary(dir, "propriod.service") + "'", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out, "") << out;
}

TEST(UserUnit, SystemdAcceptsIt) {
  // The file's own lines need no systemd-analyze: checked before the skip, not lost with it.
  const std::string unit = read(kUnits + "propriod-user.service");
  ASSERT_FALSE(unit.empty());
  EXPECT_NE(unit.find("\nType=notify"), std::string::npos);
  EXPECT_NE(unit.find("\nRuntimeDirectory=proprio"), std::string::npos);
  EXPECT_NE(unit.find("\nWantedBy=default.target"), std::string::npos);
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze is not installed: unit NOT verified";
  TempDir dir;
  TempDir runtime;  // a user manager needs $XDG_RUNTIME_DIR even offline
  std::string out;
  const int rc = run_command("XDG_RUNTIME_DIR='" + runtime.path() + "' systemd-analyze verify --user '" +
                                 with_existing_binary(dir, "propriod-user.service") + "'",
                             out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out, "") << out;
}

}  // namespace
}  // namespace proprio::test
