// `proprio decode` end to end: runs the built binary on real captures and on bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "capture.hpp"

using proprio::test::hid_data;

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::filesystem::path binary() { return std::filesystem::path(PROPRIO_BIN_DIR) / "proprio"; }

CliRun run(const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto out_path = dir / ("proprio_decode_test_out_" + std::to_string(::getpid()));
  const auto err_path = dir / ("proprio_decode_test_err_" + std::to_string(::getpid()));
  const std::string cmd = binary().string() + " decode " + args + " >" + out_path.string() + " 2>" + err_path.string();
  CliRun r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = proprio::test::read_text(out_path);
  r.err = proprio::test::read_text(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    v.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return v;
}

#define REQUIRE_BINARY()                                                                      \
  if (!std::filesystem::exists(binary()))                                                      \
  GTEST_SKIP() << "SKIPPED: " << binary() << " is not built (build the 'proprio' target first)"

}  // namespace

TEST(DecodeCli, RealViveCaptureToCsv) {
  REQUIRE_BINARY();
  const auto cap = hid_data("valve-vive/vive-hmd-28de-2000-ep81-report-0x20-imu.hex");
  PROPRIO_REQUIRE_CAPTURE(cap);
  const CliRun r = run("--device vive-hmd --in " + cap.string() + " --config " +
                    hid_data("valve-vive/vive-hmd-28de-2000-config.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto rows = lines(r.out);
  ASSERT_GT(rows.size(), 301u);  // header + more unique samples than the 300 reports
  EXPECT_EQ(rows[0], "t_ns,seq,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z");
  EXPECT_EQ(rows[1].substr(0, 2), "0,");  // t_ns starts at 0
  EXPECT_NE(r.err.find("0 rejected"), std::string::npos) << r.err;
}

TEST(DecodeCli, BadLinesGetOneClearLineEachAndACount) {
  REQUIRE_BINARY();
  const auto cap = hid_data("valve-vive/vive-hmd-28de-2000-ep81-report-0x20-imu.hex");
  PROPRIO_REQUIRE_CAPTURE(cap);
  std::vector<std::string> good;
  for (const auto& l : lines(proprio::test::read_text(cap))) {
    if (!l.empty() && l[0] != '#') good.push_back(l);
  }
  ASSERT_GE(good.size(), 3u);
  const auto path = std::filesystem::temp_directory_path() / ("proprio_bad_" + std::to_string(::getpid()) + ".hex");
  {
    std::ofstream f(path);
    f << "# hand-made bad input around real reports\n"
      << good[0] << "\n" << good[1] << "\n"
      << "20 30 e4 2a 02 7e 0f bc 00 f0 ff f0\n"  // line 4: 12 bytes
      << "25 00 01\n"                            // line 5: lightcap id
      << "zz 00\n"                               // line 6: not hex
      << good[2] << "\n";
  }
  const CliRun r = run("--device vive-hmd --in " + path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 0) << "samples decoded, so success";
  const auto err = lines(r.err);
  ASSERT_GE(err.size(), 4u) << r.err;
  EXPECT_EQ(err[0], "line 4: report is shorter than its layout (12 < 52 bytes)");
  EXPECT_EQ(err[1], "line 5: report id is not one this device sends (0x25)");
  EXPECT_EQ(err[2], "line 6: 'zz' is not a hex byte (column 1)");
  EXPECT_NE(err[3].find("3 rejected"), std::string::npos) << err[3];
}

TEST(DecodeCli, NothingDecodedExitsOne) {
  REQUIRE_BINARY();
  const auto path = std::filesystem::temp_directory_path() / ("proprio_none_" + std::to_string(::getpid()) + ".hex");
  {
    std::ofstream f(path);
    f << "01 02 03\nnot hex at all\n";
  }
  const CliRun r = run("--device index-hmd --in " + path.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.out).at(0), "t_ns,seq,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z");
  EXPECT_NE(r.err.find("line 1: report id is not one this device sends (0x01)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 2: 'not' is not a hex byte"), std::string::npos) << r.err;
  const CliRun unknown = run("--device nope --in " + path.string());
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("unknown device 'nope'"), std::string::npos) << unknown.err;
  const CliRun missing = run("--device vive-hmd --in /nonexistent/x.hex");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("cannot open '/nonexistent/x.hex'"), std::string::npos) << missing.err;
  std::filesystem::remove(path);
}

TEST(DecodeCli, JoyconWithTheReal0x21CalibrationReply) {
  REQUIRE_BINARY();
  const auto cap = hid_data("nintendo-joycon/left-uart-input-0x30-imu.hex");
  PROPRIO_REQUIRE_CAPTURE(cap);
  const CliRun r = run("--device joycon-left --in " + cap.string() + " --feature " +
                    hid_data("nintendo-joycon/left-uart-input-0x21-subcommand-replies.hex").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto rows = lines(r.out);
  EXPECT_EQ(rows.size(), 1u + 3u * 316u);  // three frames per report
  EXPECT_EQ(rows.at(2).substr(0, 8), "5000000,");
}
