// Malformed Valve reports: rejected with the right reason, never a crash, and a rejected report
// leaves the parser exactly where it was.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "capture.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"

namespace pd = proprio::drivers;
using proprio::test::hid_data;

namespace {

std::unique_ptr<pd::ImuParser> make(const char* name) {
  std::string error;
  auto p = pd::make_parser(name, {}, error);
  EXPECT_NE(p, nullptr) << error;
  return p;
}

const std::filesystem::path kViveImu = hid_data("valve-vive/vive-hmd-28de-2000-ep81-report-0x20-imu.hex");

std::vector<std::vector<std::uint8_t>> real_reports(std::size_t n) {
  pd::HexFile f;
  std::string error;
  EXPECT_TRUE(pd::read_hex_file(kViveImu.string(), f, error)) << error;
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t i = 0; i < f.reports.size() && i < n; ++i) out.push_back(f.reports[i].bytes);
  return out;
}

}  // namespace

TEST(ValveMalformed, ShortLongWrongIdEmpty) {
  auto p = make("vive-hmd");
  pd::ParsedReport out;
  std::vector<std::uint8_t> r(52, 0);
  r[0] = 0x20;
  EXPECT_EQ(p->parse(std::span<const std::uint8_t>(r.data(), 12), out), pd::ParseError::too_short);
  r.push_back(0);
  EXPECT_EQ(p->parse(r, out), pd::ParseError::too_long);
  r.pop_back();
  r[0] = 0x25;  // a lightcap report on the wrong endpoint
  EXPECT_EQ(p->parse(r, out), pd::ParseError::wrong_report_id);
  EXPECT_EQ(p->parse({}, out), pd::ParseError::too_short);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(p->stats().rejected, 4u);
  EXPECT_EQ(p->stats().reports, 0u);
}

TEST(ValveMalformed, RejectedReportDoesNotDisturbTheStream) {
  PROPRIO_REQUIRE_CAPTURE(kViveImu);
  const auto reports = real_reports(40);
  ASSERT_EQ(reports.size(), 40u) << "the capture is there but has fewer reports: " << kViveImu;
  auto clean = make("vive-hmd");
  auto noisy = make("vive-hmd");
  pd::ParsedReport a, b;
  std::vector<std::uint8_t> garbage(reports[0].begin(), reports[0].begin() + 30);
  for (const auto& r : reports) {
    ASSERT_EQ(clean->parse(r, a), pd::ParseError::none);
    EXPECT_EQ(noisy->parse(garbage, b), pd::ParseError::too_short);
    ASSERT_EQ(noisy->parse(r, b), pd::ParseError::none);
    ASSERT_EQ(a.count, b.count);
    for (std::size_t i = 0; i < a.count; ++i) {
      EXPECT_EQ(a.samples[i].t_ns, b.samples[i].t_ns);
      EXPECT_EQ(a.samples[i].seq, b.samples[i].seq);
    }
  }
  EXPECT_EQ(clean->stats().samples, noisy->stats().samples);
}

TEST(ValveMalformed, RepeatedReportGivesNoNewSamples) {
  PROPRIO_REQUIRE_CAPTURE(kViveImu);
  const auto reports = real_reports(3);
  ASSERT_EQ(reports.size(), 3u) << "the capture is there but has fewer reports: " << kViveImu;
  auto p = make("vive-hmd");
  pd::ParsedReport out;
  p->parse(reports[0], out);
  p->parse(reports[1], out);
  EXPECT_GT(out.count, 0u);
  const auto duplicates_before = p->stats().duplicates;
  ASSERT_EQ(p->parse(reports[1], out), pd::ParseError::none);
  EXPECT_EQ(out.count, 0u);
  // All three samples of the repeated report are counted as duplicates, no more, no fewer.
  EXPECT_EQ(p->stats().duplicates, duplicates_before + 3u);
}

TEST(ValveMalformed, ResetStartsANewStream) {
  PROPRIO_REQUIRE_CAPTURE(kViveImu);
  const auto reports = real_reports(3);
  ASSERT_EQ(reports.size(), 3u) << "the capture is there but has fewer reports: " << kViveImu;
  auto p = make("index-hmd");
  pd::ParsedReport out;
  p->parse(reports[0], out);
  p->parse(reports[1], out);
  p->reset();
  EXPECT_EQ(p->stats().samples, 0u);
  p->parse(reports[2], out);
  EXPECT_EQ(out.count, 0u);  // stale again after a reset (re-open)
  EXPECT_EQ(p->stats().stale, 3u);
}

TEST(ValveMalformed, AllZeroAndAllFfReportsDoNotCrash) {
  auto p = make("index-controller");
  pd::ParsedReport out;
  for (std::uint8_t fill : {std::uint8_t{0x00}, std::uint8_t{0xff}}) {
    std::vector<std::uint8_t> r(52, fill);
    r[0] = 0x20;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(p->parse(r, out), pd::ParseError::none);
    EXPECT_LE(out.count, 3u);
  }
}
