#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "proprio/drivers/hexfile.hpp"

namespace pd = proprio::drivers;

TEST(HexFile, CommentsBlankLinesAndReports) {
  const auto f = pd::parse_hex("# source: somewhere\n\n20 30 e4\n  # indented comment\n01 FF 0a\r\n");
  ASSERT_TRUE(f.errors.empty());
  ASSERT_EQ(f.reports.size(), 2u);
  EXPECT_EQ(f.reports[0].line, 3u);
  EXPECT_EQ(f.reports[0].bytes, (std::vector<std::uint8_t>{0x20, 0x30, 0xe4}));
  EXPECT_EQ(f.reports[1].line, 5u);
  EXPECT_EQ(f.reports[1].bytes, (std::vector<std::uint8_t>{0x01, 0xff, 0x0a}));
  ASSERT_EQ(f.comments.size(), 2u);
  EXPECT_EQ(f.comments[0], "source: somewhere");
}

TEST(HexFile, BadLinesReportedWithLineNumberAndRestStillRead) {
  const auto f = pd::parse_hex("20 30\n20 zz 01\n20 3\n20 300\n21 22");
  ASSERT_EQ(f.reports.size(), 2u);
  EXPECT_EQ(f.reports[1].line, 5u);
  ASSERT_EQ(f.errors.size(), 3u);
  EXPECT_EQ(f.errors[0].line, 2u);
  EXPECT_EQ(pd::to_string(f.errors[0]), "line 2: 'zz' is not a hex byte (column 4)");
  EXPECT_EQ(f.errors[1].line, 3u);
  EXPECT_EQ(f.errors[2].line, 4u);
}

TEST(HexFile, BinaryGarbageIsAnErrorNotACrash) {
  std::string text("\x01\x02\xff\x00zz\n", 7);
  const auto f = pd::parse_hex(text);
  EXPECT_TRUE(f.reports.empty());
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_NE(f.errors[0].message.find("not a hex byte"), std::string::npos);
}

TEST(HexFile, MissingFileIsAClearError) {
  pd::HexFile f;
  std::string error;
  EXPECT_FALSE(pd::read_hex_file("/nonexistent/dir/x.hex", f, error));
  EXPECT_NE(error.find("cannot open '/nonexistent/dir/x.hex'"), std::string::npos);
}

TEST(HexFile, ReadsARealCapture) {
  const std::filesystem::path path = std::filesystem::path(PROPRIO_SHARED_DIR) /
                                     "data/hid/valve-index/index-hmd-28de-2300-ep81-report-0x20-imu.hex";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "SKIPPED: real capture not found at " << path << " (shared data absent)";
  }
  pd::HexFile f;
  std::string error;
  ASSERT_TRUE(pd::read_hex_file(path.string(), f, error)) << error;
  EXPECT_TRUE(f.errors.empty());
  EXPECT_EQ(f.reports.size(), 300u);  // the file header says 300 reports
  for (const auto& r : f.reports) {
    ASSERT_EQ(r.bytes.size(), 52u) << "line " << r.line;
    EXPECT_EQ(r.bytes[0], 0x20);
  }
}
