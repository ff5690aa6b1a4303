// Joy-Con parser against the real left Joy-Con UART capture (dekuNukem
// Nintendo_Switch_Reverse_Engineering packet_parse/j2c.txt, see shared/data/hid/README.md).
// There is no real right Joy-Con capture: the right parser is checked by mirroring left bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "capture.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/nintendo/joycon.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"

namespace pd = proprio::drivers;
namespace pn = proprio::drivers::nintendo;
using proprio::test::hid_data;

namespace {

const char* const kImu = "nintendo-joycon/left-uart-input-0x30-imu.hex";
const char* const kReplies = "nintendo-joycon/left-uart-input-0x21-subcommand-replies.hex";

std::vector<std::vector<std::uint8_t>> reports(const char* relative) {
  pd::HexFile f;
  std::string error;
  EXPECT_TRUE(pd::read_hex_file(hid_data(relative).string(), f, error)) << error;
  EXPECT_TRUE(f.errors.empty());
  std::vector<std::vector<std::uint8_t>> out;
  for (auto& r : f.reports) out.push_back(r.bytes);
  return out;
}

std::unique_ptr<pd::ImuParser> make(const char* name, bool with_cal) {
  pd::ParserConfig cfg;
  if (with_cal) cfg.feature_reports = reports(kReplies);  // the whole reply log: the 0x6020 read is picked
  std::string error;
  auto p = pd::make_parser(name, cfg, error);
  EXPECT_NE(p, nullptr) << error;
  return p;
}

}  // namespace

TEST(JoyconCalibration, DecodedFromTheReal0x21Reply) {
  PROPRIO_REQUIRE_CAPTURE(hid_data(kReplies));
  const auto replies = reports(kReplies);
  int found = 0;
  pn::ImuFactoryCal cal;
  for (const auto& r : replies) {
    if (pn::decode_imu_cal_reply(r, cal) == pd::ParseError::none) ++found;
  }
  ASSERT_EQ(found, 1);
  // The field split in left-spi-0x6020-imu-factory-calibration.txt.
  EXPECT_EQ(cal.acc_origin, (std::array<std::int16_t, 3>{-186, -257, 206}));
  EXPECT_EQ(cal.acc_coeff, (std::array<std::int16_t, 3>{16384, 16384, 16384}));
  EXPECT_EQ(cal.gyro_origin, (std::array<std::int16_t, 3>{2, -34, -37}));
  EXPECT_EQ(cal.gyro_coeff, (std::array<std::int16_t, 3>{13371, 13371, 13371}));
}

TEST(JoyconCalibration, RawBytesAndBadInput) {
  const std::vector<std::uint8_t> raw{0x46, 0xff, 0xff, 0xfe, 0xce, 0x00, 0x00, 0x40, 0x00, 0x40, 0x00, 0x40,
                                      0x02, 0x00, 0xde, 0xff, 0xdb, 0xff, 0x3b, 0x34, 0x3b, 0x34, 0x3b, 0x34};
  pn::ImuFactoryCal cal;
  ASSERT_EQ(pn::decode_imu_cal(raw, cal), pd::ParseError::none);
  EXPECT_EQ(cal.gyro_origin[1], -34);
  EXPECT_EQ(pn::decode_imu_cal(std::span(raw).first(23), cal), pd::ParseError::too_short);
  std::vector<std::uint8_t> degenerate(24, 0);  // coefficient == origin would divide by zero
  EXPECT_EQ(pn::decode_imu_cal(degenerate, cal), pd::ParseError::bad_value);
  pd::ParserConfig cfg;
  cfg.feature_reports = {{0x30, 0x01}};
  std::string error;
  EXPECT_EQ(pd::make_parser("joycon-left", cfg, error), nullptr);
  EXPECT_NE(error.find("calibration report 1"), std::string::npos) << error;
}

TEST(JoyconCapture, GravityFiveMsFramesAndLostReports) {
  PROPRIO_REQUIRE_CAPTURE(hid_data(kImu));
  auto p = make("joycon-left", true);
  const auto input = reports(kImu);
  ASSERT_EQ(input.size(), 316u);
  std::vector<pd::ImuSample> samples;
  pd::ParsedReport out;
  for (const auto& r : input) {
    ASSERT_EQ(p->parse(r, out), pd::ParseError::none);
    EXPECT_EQ(out.count, 3u);
    EXPECT_TRUE(out.input.valid);
    for (std::size_t i = 0; i < out.count; ++i) samples.push_back(out.samples[i]);
  }
  ASSERT_EQ(samples.size(), 3 * input.size());
  // Frames inside a report are 5 ms apart; across reports time only moves forward in 5 ms steps.
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const auto dt = samples[i].t_ns - samples[i - 1].t_ns;
    ASSERT_GT(dt, 0);
    EXPECT_EQ(dt % pn::kFramePeriodNs, 0) << "sample " << i;
    if (i % 3 != 0) {
      EXPECT_EQ(dt, pn::kFramePeriodNs) << "sample " << i;
    }
  }
  // 12 timer steps of 6 in the capture = 12 lost reports = 36 frames.
  EXPECT_EQ(p->stats().lost, 36u);
  EXPECT_EQ(static_cast<std::uint64_t>(samples.back().seq - samples.front().seq + 1), samples.size() + p->stats().lost);
  // The calibration note: |acc| mean 1.01 g, range 0.83..1.15 g (pad handled lightly).
  double sum = 0.0, lo = 1e9, hi = 0.0;
  for (const auto& s : samples) {
    const double g = glm::length(glm::dvec3(s.acc_mps2)) / 9.80665;
    sum += g;
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  EXPECT_NEAR(sum / static_cast<double>(samples.size()), 1.01, 0.01);
  EXPECT_NEAR(lo, 0.83, 0.01);
  EXPECT_NEAR(hi, 1.15, 0.01);
}

TEST(JoyconCapture, RightJoyconMirrorsYAndZ) {
  PROPRIO_REQUIRE_CAPTURE(hid_data(kImu));
  auto left = make("joycon-left", false);
  auto right = make("joycon-right", false);
  pd::ParsedReport a, b;
  std::size_t compared = 0;
  for (const auto& r : reports(kImu)) {
    ASSERT_EQ(left->parse(r, a), pd::ParseError::none);
    ASSERT_EQ(right->parse(r, b), pd::ParseError::none);
    ASSERT_EQ(a.count, 3u);  // else the loop below compares stale (zero) samples
    ASSERT_EQ(b.count, 3u);
    ++compared;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_FLOAT_EQ(b.samples[i].acc_mps2.x, a.samples[i].acc_mps2.x);
      EXPECT_FLOAT_EQ(b.samples[i].acc_mps2.y, -a.samples[i].acc_mps2.y);
      EXPECT_FLOAT_EQ(b.samples[i].acc_mps2.z, -a.samples[i].acc_mps2.z);
      EXPECT_FLOAT_EQ(b.samples[i].gyr_radps.x, a.samples[i].gyr_radps.x);
      EXPECT_FLOAT_EQ(b.samples[i].gyr_radps.y, -a.samples[i].gyr_radps.y);
      EXPECT_FLOAT_EQ(b.samples[i].gyr_radps.z, -a.samples[i].gyr_radps.z);
    }
  }
  EXPECT_EQ(compared, 316u);  // every report of the capture
}

TEST(JoyconParser, ExactConversionOnAHandBuiltReport) {
  pn::ImuFactoryCal cal;
  cal.acc_origin = {-186, 0, 0};
  cal.gyro_origin = {2, 0, 0};
  pn::JoyconParser p(pn::Side::left, cal);
  std::vector<std::uint8_t> r(pn::kFullReportSize, 0);
  r[0] = pn::kFullReportId;
  r[1] = 0x10;
  auto put = [&](std::size_t at, std::int16_t v) {
    r[at] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) & 0xff);
    r[at + 1] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8);
  };
  put(13, 4142);   // acc x
  put(19, 1002);   // gyro x
  pd::ParsedReport out;
  ASSERT_EQ(p.parse(r, out), pd::ParseError::none);
  EXPECT_NEAR(out.samples[0].acc_mps2.x, 4142.0 * 4.0 / (16384.0 + 186.0) * 9.80665, 1e-4);
  EXPECT_NEAR(out.samples[0].gyr_radps.x, 1000.0 * 936.0 / (13371.0 - 2.0) * 3.14159265 / 180.0, 1e-5);
  EXPECT_EQ(out.samples[0].t_ns, 3 * 0x10 * pn::kFramePeriodNs);
  // Same timer again: a repeated report, nothing new.
  ASSERT_EQ(p.parse(r, out), pd::ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(p.stats().duplicates, 3u);
}

TEST(JoyconParser, MalformedReports) {
  auto p = make("joycon-right", false);
  pd::ParsedReport out;
  std::vector<std::uint8_t> r(49, 0);
  r[0] = 0x30;
  EXPECT_EQ(p->parse(std::span(r).first(48), out), pd::ParseError::too_short);
  std::vector<std::uint8_t> big(65, 0);
  big[0] = 0x30;
  EXPECT_EQ(p->parse(big, out), pd::ParseError::too_long);
  r[0] = 0x21;  // a subcommand reply is not an IMU report
  EXPECT_EQ(p->parse(r, out), pd::ParseError::wrong_report_id);
  EXPECT_EQ(p->parse({}, out), pd::ParseError::too_short);
  EXPECT_EQ(p->stats().rejected, 4u);
  std::vector<std::uint8_t> padded(64, 0);  // hosts that pad input reports to 64 bytes
  padded[0] = 0x30;
  EXPECT_EQ(p->parse(padded, out), pd::ParseError::none);
  EXPECT_EQ(out.count, 3u);
}

TEST(JoyconProtocol, StartupSubcommandsAsData) {
  const pd::DeviceProtocol* p = pd::find_protocol("joycon-left");
  ASSERT_NE(p, nullptr);
  std::vector<std::pair<std::uint8_t, std::uint8_t>> subcommands;
  for (const auto& step : p->startup) {
    if (step.kind != pd::ControlKind::write_output) continue;
    ASSERT_GE(step.bytes.size(), 12u);
    EXPECT_EQ(step.bytes[0], 0x01);
    subcommands.push_back({step.bytes[10], step.bytes[11]});
  }
  const std::vector<std::pair<std::uint8_t, std::uint8_t>> expected{{0x03, 0x30}, {0x40, 0x01}, {0x48, 0x01}, {0x10, 0x20}};
  EXPECT_EQ(subcommands, expected);
}
