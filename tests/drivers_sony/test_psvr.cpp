// PS VR: the real 0x86 calibration pages of one headset (shared/data/hid/sony-psvr, read at
// run time) against their published float32 decode; sensor reports BUILT HERE from the
// documented layout (Monado psvr_packet.c) since no raw sensor report was ever published.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include <glm/geometric.hpp>

#include "proprio/drivers/sony/psvr_calibration.hpp"
#include "proprio/drivers/sony/psvr_parser.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::sony;
using sony_test::put_i16;
using sony_test::put_u32;

namespace {

struct ExpectedVec {
  std::size_t offset = 0;
  glm::vec3 value{0.0f};
};

// Lines "offset  16 unknown0     = ( 0.00184, -0.06565, -0.02739)".
std::vector<ExpectedVec> parse_expected(const std::string& text) {
  std::vector<ExpectedVec> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("offset", 0) != 0) continue;
    ExpectedVec e;
    unsigned offset = 0;
    const auto eq = line.find('=');
    const auto paren = eq == std::string::npos ? eq : line.find('(', eq);  // not "(unnamed)"
    if (std::sscanf(line.c_str(), "offset %u", &offset) != 1 || paren == std::string::npos) continue;
    if (std::sscanf(line.c_str() + paren, "( %f, %f, %f)", &e.value.x, &e.value.y, &e.value.z) != 3) continue;
    e.offset = offset;
    out.push_back(e);
  }
  return out;
}

std::vector<std::uint8_t> sensor_report(std::uint8_t seq, std::uint32_t tick0, std::uint32_t tick1,
                                        std::array<int, 3> gyro_yxz, std::array<int, 3> accel_yxz) {
  std::vector<std::uint8_t> r(64, 0);
  r[0] = 0x02;
  for (const auto& [at, tick] : {std::pair<std::size_t, std::uint32_t>{16, tick0}, {32, tick1}}) {
    put_u32(r, at, tick);
    for (std::size_t i = 0; i < 3; ++i) {
      put_i16(r, at + 4 + 2 * i, gyro_yxz[i]);
      put_i16(r, at + 10 + 2 * i, accel_yxz[i]);
    }
  }
  sony_test::put_u16(r, 55, 1023);
  r[63] = seq;
  return r;
}

}  // namespace

TEST(PsvrCalibration, RealPagesMatchThePublishedDecode) {
  std::string why;
  const auto pages = sony_test::load_hex("sony-psvr/control-report-0x86-calibration-pages.hex", why);
  SONY_SKIP_IF_MISSING(pages, why);
  std::string text;
  ASSERT_TRUE(sony_test::load_text("sony-psvr/control-report-0x86-expected-decode.txt", text));
  const auto expected = parse_expected(text);
  ASSERT_EQ(expected.size(), 13u) << "expected-decode format changed";

  // Reverse the page order: pages are placed by their page number, not their arrival.
  std::vector<std::span<const std::uint8_t>> spans;
  for (auto it = pages.rbegin(); it != pages.rend(); ++it) spans.emplace_back(*it);
  PsvrCalibration c;
  ASSERT_EQ(decode_psvr_calibration(spans, c), ParseError::none);
  for (const ExpectedVec& e : expected) {
    const glm::vec3 v = c.vec3_at(e.offset);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i], e.value[i], 6e-6) << "offset " << e.offset << " axis " << i;
  }
  // Named accessors agree with the offsets in the file.
  EXPECT_NEAR(c.accel_pos_y().y, 1.06254f, 6e-6);
  EXPECT_NEAR(c.gyro_neg_z().z, -12.58929f, 6e-6);
  // Monado's per-axis correction from the +-1 g readings.
  EXPECT_NEAR(c.accel_scale().x, 2.0f / (1.00348f + 1.00722f), 1e-5);
  EXPECT_NEAR(c.accel_offset().y, (1.06254f - 0.93158f) / 2.0f, 1e-5);
}

TEST(PsvrCalibration, MissingDuplicateAndMalformedPages) {
  std::string why;
  const auto pages = sony_test::load_hex("sony-psvr/control-report-0x86-calibration-pages.hex", why);
  SONY_SKIP_IF_MISSING(pages, why);
  PsvrCalibration c;
  std::vector<std::span<const std::uint8_t>> four(pages.begin(), pages.begin() + 4);
  EXPECT_EQ(decode_psvr_calibration(four, c), ParseError::not_calibrated);
  std::vector<std::span<const std::uint8_t>> dup(pages.begin(), pages.end());
  dup.back() = pages.front();
  EXPECT_EQ(decode_psvr_calibration(dup, c), ParseError::bad_value);
  auto bad_magic = pages[2];
  bad_magic[2] = 0x00;
  std::vector<std::span<const std::uint8_t>> one{bad_magic};
  EXPECT_EQ(decode_psvr_calibration(one, c), ParseError::bad_value);
  std::vector<std::span<const std::uint8_t>> short_page{std::span(pages[0]).first(63)};
  EXPECT_EQ(decode_psvr_calibration(short_page, c), ParseError::too_short);
  auto wrong_id = pages[0];
  wrong_id[0] = 0x80;
  std::vector<std::span<const std::uint8_t>> wrong{wrong_id};
  EXPECT_EQ(decode_psvr_calibration(wrong, c), ParseError::wrong_report_id);
}

TEST(PsvrParser, SensorReportAtRestMatchesTheOpenHmdReading) {
  PsvrParser parser;
  ParsedReport out;
  // OpenHMD issue 110: at rest accel ~ (17073, 175, 3617) raw in report order (y, x, z).
  ASSERT_EQ(parser.parse(sensor_report(7, 1000, 1500, {3, -16, 10}, {17073, 175, 3617}), out), ParseError::none);
  ASSERT_EQ(out.count, 2u);
  const ImuSample& s = out.samples[0];
  EXPECT_NEAR(s.acc_mps2.y, 17073.0 / 16384.0 * sony_test::kG, 1e-4);
  EXPECT_NEAR(s.acc_mps2.x, 175.0 / 16384.0 * sony_test::kG, 1e-4);
  EXPECT_NEAR(s.acc_mps2.z, 3617.0 / 16384.0 * sony_test::kG, 1e-4);
  EXPECT_NEAR(glm::length(s.acc_mps2) / sony_test::kG, 1.065, 0.005);  // ~1 g at rest (OpenHMD: ~1.04 g)
  EXPECT_NEAR(s.gyr_radps.x, -16 * 0.00105, 1e-6);
  EXPECT_NEAR(s.gyr_radps.y, 3 * 0.00105, 1e-6);
  EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 500'000);  // 500 ticks of 1 us
  EXPECT_FLOAT_EQ(out.input.axes[0], 1.0f);                         // proximity: worn
  EXPECT_EQ(out.input.buttons, 0x02u);
}

TEST(PsvrParser, TickUsesOnly24BitsAndUnwraps) {
  PsvrParser parser;
  ParsedReport out;
  const std::uint32_t top_byte = 0xAB000000u;  // garbage above bit 23 must be ignored
  ASSERT_EQ(parser.parse(sensor_report(0, top_byte | 0xFFFE00u, top_byte | 0xFFFFF0u, {}, {}), out), ParseError::none);
  const std::int64_t t1 = out.samples[1].t_ns;
  ASSERT_EQ(parser.parse(sensor_report(1, 0x0001E0u, 0x0003D4u, {}, {}), out), ParseError::none);
  ASSERT_EQ(out.count, 2u);
  EXPECT_EQ(out.samples[0].t_ns - t1, (0x1000000 - 0xFFFFF0 + 0x1E0) * 1000LL);
  EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 500'000);
}

TEST(PsvrParser, RepeatedSamplesAreDuplicatesAndSeqGapsLost) {
  PsvrParser parser;
  ParsedReport out;
  ASSERT_EQ(parser.parse(sensor_report(10, 1000, 1500, {}, {}), out), ParseError::none);
  ASSERT_EQ(parser.parse(sensor_report(11, 1500, 2000, {}, {}), out), ParseError::none);  // first sample repeated
  EXPECT_EQ(out.count, 1u);
  EXPECT_EQ(out.samples[0].t_ns, 2'000'000);
  EXPECT_EQ(parser.stats().duplicates, 1u);
  ASSERT_EQ(parser.parse(sensor_report(13, 3000, 3500, {}, {}), out), ParseError::none);
  EXPECT_EQ(parser.stats().lost, 2u);  // report 12: two samples
  EXPECT_EQ(parser.stats().samples, 5u);
}

TEST(PsvrParser, WrongSizesAreRejected) {
  PsvrParser parser;
  ParsedReport out;
  const auto good = sensor_report(0, 1, 2, {}, {});
  EXPECT_EQ(parser.parse({}, out), ParseError::too_short);
  EXPECT_EQ(parser.parse(std::span(good).first(63), out), ParseError::too_short);
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(parser.parse(longer, out), ParseError::too_long);
  // Samples 6 ms apart cannot come from one report: e.g. a 0x86 calibration page.
  EXPECT_EQ(parser.parse(sensor_report(0, 1000, 7000, {}, {}), out), ParseError::bad_value);
  EXPECT_EQ(parser.parse(sensor_report(0, 0xFFFFF0u, 0x000100u, {}, {}), out), ParseError::none);  // 272 us, wrapped
  EXPECT_EQ(parser.stats().rejected, 4u);
  EXPECT_EQ(parser.stats().reports, 1u);
}

TEST(PsvrParser, RealCalibrationPagesAreNotSensorReports) {
  std::string why;
  const auto pages = sony_test::load_hex("sony-psvr/control-report-0x86-calibration-pages.hex", why);
  SONY_SKIP_IF_MISSING(pages, why);
  PsvrParser parser;
  ParsedReport out;
  for (const auto& page : pages) EXPECT_EQ(parser.parse(page, out), ParseError::bad_value);
  EXPECT_EQ(parser.stats().samples, 0u);
}
