// PlayStation Move ZCM1/ZCM2. No real Move report or calibration dump is in shared/data
// (none was found), so every report here is BUILT FROM THE DOCUMENTED LAYOUTS (psmoveapi
// psmove_private.h, Monado psmv_driver.c, moveonpc wiki) — the tests check our reading of
// those layouts, the encoder/parser round trip and malformed input, not a real capture.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "proprio/drivers/sony/psmove_calibration.hpp"
#include "proprio/drivers/sony/psmove_encoder.hpp"
#include "proprio/drivers/sony/psmove_layout.hpp"
#include "proprio/drivers/sony/psmove_parser.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::sony;
using sony_test::put_i16;
using sony_test::put_u16;

namespace {

void put_offset_vec(std::vector<std::uint8_t>& r, std::size_t at, std::array<int, 3> v) {
  for (std::size_t i = 0; i < 3; ++i) put_u16(r, at + 2 * i, static_cast<std::uint16_t>(v[i] + 0x8000));
}

// Splits a calibration blob into 0x10 blocks: block 0 is blob[0..49) (its header included),
// block i > 0 is {0x10, tag} + the next 47 bytes.
std::vector<std::vector<std::uint8_t>> split_blocks(const std::vector<std::uint8_t>& blob,
                                                    std::vector<std::uint8_t> tags) {
  std::vector<std::vector<std::uint8_t>> blocks;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    std::vector<std::uint8_t> b(49, 0);
    if (i == 0) {
      std::copy_n(blob.begin(), 49, b.begin());
    } else {
      std::copy_n(blob.begin() + static_cast<std::ptrdiff_t>(49 + (i - 1) * 47), 47, b.begin() + 2);
    }
    b[0] = 0x10;
    b[1] = tags[i];
    blocks.push_back(b);
  }
  return blocks;
}

// A ZCM1 blob: +-1 g = (bias +- 4000) per axis with biases (10, -20, 30); gyro 5400 counts
// at 80 rpm about x, 5000 about y, 6000 about z; gyro bias (100, 0, 0) with gyro_fact 1.0.
std::vector<std::uint8_t> zcm1_blob() {
  std::vector<std::uint8_t> blob(kPsMoveZcm1BlobSize, 0);
  put_offset_vec(blob, 4, {0, 0, 30 + 4000});     // max_z
  put_offset_vec(blob, 10, {10 - 4000, 0, 0});    // min_x
  put_offset_vec(blob, 16, {0, 0, 30 - 4000});    // min_z
  put_offset_vec(blob, 22, {10 + 4000, 0, 0});    // max_x
  put_offset_vec(blob, 28, {0, -20 + 4000, 0});   // max_y
  put_offset_vec(blob, 34, {0, -20 - 4000, 0});   // min_y
  put_offset_vec(blob, 42, {100, 0, 0});          // gyro bias
  put_offset_vec(blob, 70, {5500, 0, 0});         // 80 rpm about x (5400 after the bias)
  put_offset_vec(blob, 78, {0, 5000, 0});
  put_offset_vec(blob, 86, {0, 0, 6000});
  for (std::size_t i = 0; i < 3; ++i) sony_test::put_u32(blob, 106 + 4 * i, std::bit_cast<std::uint32_t>(1.0f));
  return blob;
}

std::vector<std::uint8_t> zcm1_input(std::uint16_t timestamp, std::uint8_t seq, std::array<int, 3> acc1,
                                     std::array<int, 3> acc2, std::array<int, 3> gyr1, std::array<int, 3> gyr2) {
  std::vector<std::uint8_t> r(49, 0);
  r[0] = 0x01;
  r[4] = seq & 0x0F;
  r[11] = static_cast<std::uint8_t>(timestamp >> 8);
  r[43] = static_cast<std::uint8_t>(timestamp & 0xFF);
  r[12] = 0x04;
  put_offset_vec(r, 13, acc1);
  put_offset_vec(r, 19, acc2);
  put_offset_vec(r, 25, gyr1);
  put_offset_vec(r, 31, gyr2);
  return r;
}

constexpr double kRpm80 = 80.0 * 2.0 * sony_test::kPi / 60.0;

}  // namespace

TEST(PsMoveCalibration, Zcm1BlocksInAnyOrderDecodeToTheDocumentedFormula) {
  auto blocks = split_blocks(zcm1_blob(), {0x00, 0x01, 0x82});
  std::swap(blocks[0], blocks[2]);  // "the first report retrieved might as well be the last"
  PsMoveCalibrationAssembler assembler(PsMoveModel::zcm1);
  for (const auto& b : blocks) ASSERT_EQ(assembler.add_block(b), ParseError::none);
  ASSERT_TRUE(assembler.complete());
  PsMoveImuCalibration c;
  ASSERT_EQ(assembler.decode(c), ParseError::none);
  EXPECT_FLOAT_EQ(c.accel_bias[0], 10.0f);
  EXPECT_FLOAT_EQ(c.accel_bias[1], -20.0f);
  EXPECT_FLOAT_EQ(c.accel_bias[2], 30.0f);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(c.accel_scale[i], sony_test::kG / 4000.0, 1e-7);
  EXPECT_NEAR(c.gyro_scale[0], kRpm80 / 5400.0, 1e-8);
  EXPECT_NEAR(c.gyro_scale[1], kRpm80 / 5000.0, 1e-8);
  EXPECT_NEAR(c.gyro_scale[2], kRpm80 / 6000.0, 1e-8);
}

TEST(PsMoveCalibration, Zcm2BlocksDecode) {
  std::vector<std::uint8_t> blob(kPsMoveZcm2BlobSize, 0);
  put_i16(blob, 2, 4100);       // max_x.x
  put_i16(blob, 8, -4000);      // min_x.x
  put_i16(blob, 14 + 2, 4096);  // max_y.y
  put_i16(blob, 20 + 2, -4096);
  put_i16(blob, 26 + 4, 4000);  // max_z.z
  put_i16(blob, 32 + 4, -4200);
  put_i16(blob, 38, -5);        // gyro bias x
  put_i16(blob, 48, 6800);      // +90 rpm about x
  put_i16(blob, 66, -6800);     // -90 rpm about x
  put_i16(blob, 54 + 2, 7000);
  put_i16(blob, 72 + 2, -7000);
  put_i16(blob, 60 + 4, 6000);
  put_i16(blob, 78 + 4, -6000);
  PsMoveCalibrationAssembler assembler(PsMoveModel::zcm2);
  for (const auto& b : split_blocks(blob, {0x00, 0x81})) ASSERT_EQ(assembler.add_block(b), ParseError::none);
  PsMoveImuCalibration c;
  ASSERT_EQ(assembler.decode(c), ParseError::none);
  EXPECT_FLOAT_EQ(c.accel_bias[0], 50.0f);
  EXPECT_NEAR(c.accel_scale[0], 2.0 * sony_test::kG / 8100.0, 1e-7);
  EXPECT_FLOAT_EQ(c.accel_bias[2], -100.0f);
  EXPECT_FLOAT_EQ(c.gyro_bias[0], -5.0f);
  EXPECT_NEAR(c.gyro_scale[0], 90.0 * 2.0 * sony_test::kPi / 60.0 / 6800.0, 1e-8);
  EXPECT_NEAR(c.gyro_scale[1], 90.0 * 2.0 * sony_test::kPi / 60.0 / 7000.0, 1e-8);
}

TEST(PsMoveCalibration, BadBlocksAreRejected) {
  PsMoveCalibrationAssembler a(PsMoveModel::zcm1);
  std::vector<std::uint8_t> b(49, 0);
  b[0] = 0x10;
  b[1] = 0x81;  // a ZCM2 tag
  EXPECT_EQ(a.add_block(b), ParseError::bad_value);
  b[1] = 0x00;
  EXPECT_EQ(a.add_block(std::span(b).first(48)), ParseError::too_short);
  b.push_back(0);
  EXPECT_EQ(a.add_block(b), ParseError::too_long);
  b.pop_back();
  b[0] = 0x11;
  EXPECT_EQ(a.add_block(b), ParseError::wrong_report_id);
  PsMoveImuCalibration c;
  EXPECT_EQ(a.decode(c), ParseError::not_calibrated);
  // All blocks present but all-zero: zero ranges are a bad calibration, not a division by zero.
  for (const auto& blk : split_blocks(std::vector<std::uint8_t>(kPsMoveZcm1BlobSize, 0), {0x00, 0x01, 0x82}))
    ASSERT_EQ(a.add_block(blk), ParseError::none);
  EXPECT_EQ(a.decode(c), ParseError::bad_value);
}

TEST(PsMoveParser, Zcm1ReportGivesTwoHalfFramesAndMagnetometer) {
  PsMoveCalibrationAssembler assembler(PsMoveModel::zcm1);
  for (const auto& b : split_blocks(zcm1_blob(), {0x00, 0x01, 0x82})) ASSERT_EQ(assembler.add_block(b), ParseError::none);
  PsMoveImuCalibration cal;
  ASSERT_EQ(assembler.decode(cal), ParseError::none);
  PsMoveParser parser(PsMoveModel::zcm1, cal);

  auto r = zcm1_input(20000, 3, {10 + 4000, -20, 30}, {10, -20 - 4000, 30}, {5400, 0, 0}, {0, -2500, 3000});
  // Magnetometer x = -5, y = 300, z = -2048, temperature 0x9AB, packed per psmoveapi.
  r[37] = 0x9A;
  r[38] = 0xBF;  // temp low nibble B, mag x high nibble F (-5 = 0xFFB)
  r[39] = 0xFB;
  r[40] = 0x12;  // y = 0x12C
  r[41] = 0xC8;  // y low nibble C, z high nibble 8 (-2048 = 0x800)
  r[42] = 0x00;
  ParsedReport out;
  ASSERT_EQ(parser.parse(r, out), ParseError::none);
  ASSERT_EQ(out.count, 2u);
  const ImuSample& older = out.samples[0];
  const ImuSample& newer = out.samples[1];
  EXPECT_NEAR(older.acc_mps2.x, sony_test::kG, 1e-4);
  EXPECT_NEAR(older.acc_mps2.y, 0.0, 1e-4);
  EXPECT_NEAR(newer.acc_mps2.y, -sony_test::kG, 1e-4);
  EXPECT_NEAR(older.gyr_radps.x, kRpm80, 1e-4);
  EXPECT_NEAR(newer.gyr_radps.y, -0.5 * kRpm80, 1e-4);
  EXPECT_NEAR(newer.gyr_radps.z, 0.5 * kRpm80, 1e-4);
  EXPECT_EQ(newer.t_ns, 20000 * 1000);
  EXPECT_EQ(newer.t_ns - older.t_ns, psmove::kNominalHalfFrameNs);
  ASSERT_TRUE(newer.has_mag);
  EXPECT_NEAR(newer.mag_uT.x, -5 * 0.3f, 1e-5);
  EXPECT_NEAR(newer.mag_uT.y, 300 * 0.3f, 1e-4);
  EXPECT_NEAR(newer.mag_uT.z, -2048 * 0.3f, 1e-3);
  EXPECT_NEAR(out.input.battery, 0.8f, 1e-6);
}

TEST(PsMoveParser, Zcm1HalfFrameSpacingFollowsTheReportPeriodAndTimestampWraps) {
  PsMoveParser parser(PsMoveModel::zcm1);
  ParsedReport out;
  std::uint16_t ts = 65535 - 15000;
  std::int64_t last_newer = 0;
  for (std::uint8_t seq = 0; seq < 6; ++seq) {
    ASSERT_EQ(parser.parse(zcm1_input(ts, seq, {}, {}, {}, {}), out), ParseError::none);
    ASSERT_EQ(out.count, 2u);
    if (seq > 0) {
      EXPECT_EQ(out.samples[1].t_ns - last_newer, 11'000'000);  // 11000 us per report, across the wrap
      EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 5'500'000);
    }
    last_newer = out.samples[1].t_ns;
    ts = static_cast<std::uint16_t>(ts + 11000);
  }
  EXPECT_EQ(parser.stats().samples, 12u);
}

TEST(PsMoveParser, DuplicatesAndLostReports) {
  PsMoveParser parser(PsMoveModel::zcm1);
  ParsedReport out;
  ASSERT_EQ(parser.parse(zcm1_input(1000, 14, {}, {}, {}, {}), out), ParseError::none);
  ASSERT_EQ(parser.parse(zcm1_input(1000, 14, {}, {}, {}, {}), out), ParseError::none);  // same report again
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(parser.stats().duplicates, 2u);
  ASSERT_EQ(parser.parse(zcm1_input(1000 + 3 * 11000, 1, {}, {}, {}, {}), out), ParseError::none);  // 15, 0 lost
  EXPECT_EQ(out.count, 2u);
  EXPECT_EQ(parser.stats().lost, 4u);  // two reports, two samples each
  EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 5'500'000);  // spacing over the gap
  const std::int64_t before_gap = out.samples[1].t_ns;
  // Six lost reports: 77 ms, more than the 65.5 ms the 16-bit timestamp can span; the
  // 4-bit sequence number tells how many wraps to add.
  ASSERT_EQ(parser.parse(zcm1_input(static_cast<std::uint16_t>(34000 + 7 * 11000), 8, {}, {}, {}, {}), out),
            ParseError::none);
  ASSERT_EQ(out.count, 2u);
  EXPECT_EQ(out.samples[1].t_ns - before_gap, 77'000'000);
  EXPECT_EQ(parser.stats().lost, 4u + 12u);
}

TEST(PsMoveParser, Zcm2ReportGivesOneSignedSample) {
  PsMoveParser parser(PsMoveModel::zcm2);
  std::vector<std::uint8_t> r(49, 0);
  r[0] = 0x01;
  r[4] = 0x07;
  r[5] = 255;
  put_i16(r, 13, 4096);
  put_i16(r, 15, -4096);
  put_i16(r, 25, -6800);
  r[39] = 0x34;
  r[40] = 0x12;
  ParsedReport out;
  ASSERT_EQ(parser.parse(r, out), ParseError::none);
  ASSERT_EQ(out.count, 1u);
  EXPECT_NEAR(out.samples[0].acc_mps2.x, sony_test::kG, 1e-4);
  EXPECT_NEAR(out.samples[0].acc_mps2.y, -sony_test::kG, 1e-4);
  EXPECT_NEAR(out.samples[0].gyr_radps.x, -90.0 * 2.0 * sony_test::kPi / 60.0, 1e-4);
  EXPECT_EQ(out.samples[0].t_ns, 0x1234 * 1000);
  EXPECT_FALSE(out.samples[0].has_mag);
  EXPECT_FLOAT_EQ(out.input.axes[2], 1.0f);
}

TEST(PsMoveParser, CalibrationBlocksThroughParse) {
  PsMoveParser parser(PsMoveModel::zcm1);
  EXPECT_FALSE(parser.has_device_calibration());
  const auto blocks = split_blocks(zcm1_blob(), {0x00, 0x01, 0x82});
  ParsedReport out;
  ASSERT_EQ(parser.parse(blocks[0], out), ParseError::none);
  ASSERT_EQ(parser.parse(blocks[1], out), ParseError::none);
  EXPECT_FALSE(parser.has_device_calibration());
  ASSERT_EQ(parser.parse(blocks[2], out), ParseError::none);
  EXPECT_TRUE(parser.has_device_calibration());
  EXPECT_FLOAT_EQ(parser.calibration().accel_bias[1], -20.0f);
}

TEST(PsMoveParser, MalformedReportsAreRejected) {
  PsMoveParser parser(PsMoveModel::zcm1);
  const auto good = zcm1_input(5, 0, {}, {}, {}, {});
  ParsedReport out;
  EXPECT_EQ(parser.parse({}, out), ParseError::too_short);
  EXPECT_EQ(parser.parse(std::span(good).first(48), out), ParseError::too_short);
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(parser.parse(longer, out), ParseError::too_long);
  auto wrong = good;
  wrong[0] = 0x02;
  EXPECT_EQ(parser.parse(wrong, out), ParseError::wrong_report_id);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(parser.stats().rejected, 4u);
  EXPECT_EQ(parser.stats().reports, 0u);
}

TEST(PsMoveEncoder, RoundTripThroughTheParserWithinHalfACount) {
  PsMoveCalibrationAssembler assembler(PsMoveModel::zcm1);
  for (const auto& b : split_blocks(zcm1_blob(), {0x00, 0x01, 0x82})) ASSERT_EQ(assembler.add_block(b), ParseError::none);
  PsMoveImuCalibration cal;
  ASSERT_EQ(assembler.decode(cal), ParseError::none);

  for (const bool device_calibration : {false, true}) {
    const PsMoveImuCalibration c = device_calibration ? cal : psmove_nominal_calibration(PsMoveModel::zcm1);
    PsMoveParser parser = device_calibration ? PsMoveParser(PsMoveModel::zcm1, cal) : PsMoveParser(PsMoveModel::zcm1);
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> acc(-30.0f, 30.0f), gyr(-8.0f, 8.0f), mag(-60.0f, 60.0f);
    const std::int64_t period_ns = 11'363'000;  // ~88 Hz reports
    std::array<std::uint8_t, 49> bytes{};
    for (int k = 0; k < 200; ++k) {
      PsMoveZcm1EncodeJob job;
      job.calibration = c;
      job.seq = static_cast<std::uint8_t>(k);
      job.buttons = 0x08100000u | 0x10u;  // start, triangle, trigger F2 bit
      job.trigger = {0.25f, 0.5f};
      for (int i = 0; i < 2; ++i) {
        ImuSample& s = job.samples[static_cast<std::size_t>(i)];
        s.acc_mps2 = {acc(rng), acc(rng), acc(rng)};
        s.gyr_radps = {gyr(rng), gyr(rng), gyr(rng)};
        s.t_ns = 1'000'000'000 + k * period_ns - (1 - i) * period_ns / 2;
      }
      job.samples[1].mag_uT = {mag(rng), mag(rng), mag(rng)};
      job.output = bytes;
      ASSERT_TRUE(job.Validate());
      ASSERT_TRUE(job.Run());
      ParsedReport out;
      ASSERT_EQ(parser.parse(bytes, out), ParseError::none) << k;
      ASSERT_EQ(out.count, 2u);
      for (std::size_t i = 0; i < 2; ++i) {
        for (int a = 0; a < 3; ++a) {
          const auto u = static_cast<std::size_t>(a);
          EXPECT_NEAR(out.samples[i].acc_mps2[a], job.samples[i].acc_mps2[a], 0.5f * c.accel_scale[u] + 1e-5f);
          EXPECT_NEAR(out.samples[i].gyr_radps[a], job.samples[i].gyr_radps[a], 0.5f * c.gyro_scale[u] + 1e-6f);
        }
      }
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(out.samples[1].mag_uT[a], job.samples[1].mag_uT[a], 0.5f * psmove::kMagMicroteslaPerCount + 1e-4f);
      // Report timestamp: whole microseconds of the newer sample (mod 2^16, unwrapped again).
      const std::int64_t sent_us = job.samples[1].t_ns / 1000;
      if (k > 0) {
        EXPECT_EQ(out.samples[1].t_ns % (65536LL * 1000), (sent_us % 65536) * 1000);
        EXPECT_NEAR(static_cast<double>(out.samples[1].t_ns - out.samples[0].t_ns), period_ns / 2.0, 1000.0);
      }
      EXPECT_EQ(out.input.buttons, job.buttons);
      EXPECT_NEAR(out.input.axes[2], 0.5f, 0.5f / 255.0f + 1e-6f);
      EXPECT_EQ(out.samples[0].seq, out.samples[1].seq);
    }
    EXPECT_EQ(parser.stats().lost, 0u);
    EXPECT_EQ(parser.stats().duplicates, 0u);
  }
}

TEST(PsMoveEncoder, ClampsOutOfRangeValuesAndValidatesInputs) {
  PsMoveZcm1EncodeJob job;
  std::array<std::uint8_t, 49> bytes{};
  job.output = bytes;
  job.samples[1].acc_mps2 = {1e6f, -1e6f, 0.0f};
  job.samples[1].mag_uT = {1e4f, -1e4f, 0.0f};
  ASSERT_TRUE(job.Run());
  PsMoveParser parser(PsMoveModel::zcm1);
  ParsedReport out;
  ASSERT_EQ(parser.parse(bytes, out), ParseError::none);
  const auto c = psmove_nominal_calibration(PsMoveModel::zcm1);
  EXPECT_NEAR(out.samples[1].acc_mps2.x, 32767 * c.accel_scale[0], 1e-3);
  EXPECT_NEAR(out.samples[1].acc_mps2.y, -32768 * c.accel_scale[1], 1e-3);
  EXPECT_NEAR(out.samples[1].mag_uT.x, 2047 * 0.3f, 1e-3);
  EXPECT_NEAR(out.samples[1].mag_uT.y, -2048 * 0.3f, 1e-3);

  std::array<std::uint8_t, 48> small{};
  job.output = small;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  job.output = bytes;
  job.samples[0].gyr_radps.x = std::nanf("");
  EXPECT_FALSE(job.Validate());
  job.samples[0].gyr_radps.x = 0.0f;
  job.calibration.gyro_scale[1] = 0.0f;
  EXPECT_FALSE(job.Validate());
}

TEST(PsMoveEncoder, CalibrationBlocksRoundTripThroughTheAssembler) {
  PsMoveImuCalibration want;
  want.accel_bias = {12.0f, -40.0f, 7.5f};
  want.accel_scale = {static_cast<float>(sony_test::kG / 4050.0), static_cast<float>(sony_test::kG / 4110.0),
                      static_cast<float>(sony_test::kG / 3990.0)};
  want.gyro_scale = {static_cast<float>(kRpm80 / 5400.0), static_cast<float>(kRpm80 / 5350.0),
                     static_cast<float>(kRpm80 / 5480.0)};
  std::array<std::array<std::uint8_t, 49>, 3> storage{};
  PsMoveZcm1CalibrationEncodeJob job;
  job.calibration = want;
  for (std::size_t i = 0; i < 3; ++i) job.blocks[i] = storage[i];
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(storage[2][1], 0x82);
  PsMoveCalibrationAssembler assembler(PsMoveModel::zcm1);
  for (const auto& b : storage) ASSERT_EQ(assembler.add_block(b), ParseError::none);
  PsMoveImuCalibration got;
  ASSERT_EQ(assembler.decode(got), ParseError::none);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(got.accel_bias[i], want.accel_bias[i], 0.5f);  // readings are whole counts
    EXPECT_NEAR(got.accel_scale[i] / want.accel_scale[i], 1.0f, 1e-3f);
    EXPECT_NEAR(got.gyro_scale[i] / want.gyro_scale[i], 1.0f, 1e-3f);
    EXPECT_EQ(got.gyro_bias[i], 0.0f);
  }
  job.calibration.gyro_bias[0] = 3.0f;  // not representable in a ZCM1 blob
  EXPECT_FALSE(job.Run());
  job.calibration = want;
  job.calibration.accel_scale[1] = 1e-6f;  // +-1 g would not fit 16 bits
  EXPECT_FALSE(job.Validate());
}
