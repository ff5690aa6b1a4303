// DualSense input reports. No real DualSense input report was ever published, so these are
// BUILT HERE from the documented layout (hid-playstation struct dualsense_input_report,
// docs/devices.md); the calibration numbers are the real pad's (expected-calibration.txt).
#include <gtest/gtest.h>

#include "proprio/drivers/sony/dualsense_parser.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::sony;
using sony_test::put_i16;
using sony_test::put_u32;

namespace {

DsImuCalibration real_pad() {
  DsImuCalibration c;
  c.accel = {DsAxisCalibration{0, 16384, 16374}, DsAxisCalibration{-114, 16384, 16362},
             DsAxisCalibration{2, 16384, 16395}};
  c.gyro = {DsAxisCalibration{0, 1105920, 17727}, DsAxisCalibration{0, 1105920, 17728},
            DsAxisCalibration{0, 1105920, 17769}};
  return c;
}

std::vector<std::uint8_t> build(bool bt, std::uint32_t timestamp, std::uint8_t seq, std::array<int, 3> gyro,
                                std::array<int, 3> accel, std::uint8_t status = 0x07) {
  std::vector<std::uint8_t> r(bt ? dualsense::kBtReportSize : dualsense::kUsbReportSize, 0);
  r[0] = bt ? dualsense::kBtReportId : dualsense::kUsbReportId;
  // The input block's start as hid-playstation reads it (&data[1] over USB, &data[2] for the
  // Bluetooth 0x31 report), typed in here so a wrong offset in the parser cannot hide.
  const std::size_t c = bt ? 2 : 1;
  for (std::size_t i = 0; i < 4; ++i) r[c + i] = 128;
  r[c + 4] = 255;  // L2 fully pressed
  r[c + 6] = seq;
  r[c + 7] = 0x08;  // hat released
  r[c + 9] = 0x01;  // PS button (buttons[2] bit 0)
  for (std::size_t i = 0; i < 3; ++i) {
    put_i16(r, c + 15 + 2 * i, gyro[i]);
    put_i16(r, c + 21 + 2 * i, accel[i]);
  }
  put_u32(r, c + 27, timestamp);
  r[c + 52] = status;
  if (bt) crc32_store(kCrcSeedInput, r);
  return r;
}

}  // namespace

TEST(DualSenseParser, UsbReportDecodesToSi) {
  DualSenseParser parser(SonyBus::usb, real_pad());
  ParsedReport out;
  // y at its +1 g reading (acc_y plus = 8067); x at bias; z at -1 g (acc_z minus = -8196).
  ASSERT_EQ(parser.parse(build(false, 3000, 1, {0, 8864, -100}, {0, 8067, -8196}), out), ParseError::none);
  ASSERT_EQ(out.count, 1u);
  const ImuSample& s = out.samples[0];
  EXPECT_NEAR(s.acc_mps2.x, 0.0, 1e-4);
  EXPECT_NEAR(s.acc_mps2.y, sony_test::kG, 2e-3);
  EXPECT_NEAR(s.acc_mps2.z, -sony_test::kG, 2e-3);
  EXPECT_NEAR(s.gyr_radps.y, 8864.0 * 1105920.0 / 17728.0 / 1024.0 * sony_test::kPi / 180.0, 1e-4);
  EXPECT_NEAR(s.gyr_radps.y, 540.0 * sony_test::kPi / 180.0, 0.05);  // ~ the reference speed
  EXPECT_EQ(s.t_ns, 1'000'000);  // 3000 ticks of 1/3 us
  EXPECT_EQ(out.input.buttons, 0x10008u);
  EXPECT_FLOAT_EQ(out.input.axes[3], 1.0f);  // L2
  EXPECT_NEAR(out.input.battery, 0.75f, 1e-6);
}

TEST(DualSenseParser, BluetoothCrcAndU32Wrap) {
  DualSenseParser parser(SonyBus::bluetooth, real_pad());
  ParsedReport out;
  const std::uint32_t near_wrap = 0xFFFFFFFFu - 1000;
  ASSERT_EQ(parser.parse(build(true, near_wrap, 250, {}, {}), out), ParseError::none);
  const std::int64_t t0 = out.samples[0].t_ns;
  ASSERT_EQ(parser.parse(build(true, near_wrap + 12000u, 251, {}, {}), out), ParseError::none);  // wraps
  ASSERT_EQ(out.count, 1u);
  EXPECT_EQ(out.samples[0].t_ns - t0, 4'000'000);
  auto bad = build(true, near_wrap + 24000u, 252, {}, {});
  bad[75] ^= 0xFF;  // damaged CRC byte
  EXPECT_EQ(parser.parse(bad, out), ParseError::bad_crc);
  EXPECT_EQ(parser.stats().rejected, 1u);
}

TEST(DualSenseParser, SeqGapsCountLostAndRepeatsAreDuplicates) {
  DualSenseParser parser(SonyBus::usb, real_pad());
  ParsedReport out;
  ASSERT_EQ(parser.parse(build(false, 100, 254, {}, {}), out), ParseError::none);
  ASSERT_EQ(parser.parse(build(false, 100, 255, {}, {}), out), ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(parser.stats().duplicates, 1u);
  ASSERT_EQ(parser.parse(build(false, 30100, 2, {}, {}), out), ParseError::none);  // 0, 1 lost (wrapped)
  EXPECT_EQ(out.count, 1u);
  EXPECT_EQ(parser.stats().lost, 2u);
  EXPECT_EQ(out.samples[0].seq, 258u);
}

TEST(DualSenseParser, CalibrationThroughParseAndMalformedInput) {
  DualSenseParser parser(SonyBus::usb);
  EXPECT_FALSE(parser.has_device_calibration());
  std::vector<std::uint8_t> cal(41, 0);
  cal[0] = 0x05;
  ParsedReport out;
  ASSERT_EQ(parser.parse(cal, out), ParseError::none);  // all-zero: kernel fallback, but read
  EXPECT_TRUE(parser.has_device_calibration());

  const auto good = build(false, 10, 0, {}, {});
  EXPECT_EQ(parser.parse(std::span(good).first(40), out), ParseError::too_short);
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(parser.parse(longer, out), ParseError::too_long);
  auto wrong = good;
  wrong[0] = 0x31;
  EXPECT_EQ(parser.parse(wrong, out), ParseError::wrong_report_id);
  EXPECT_EQ(parser.stats().rejected, 3u);
  EXPECT_EQ(parser.stats().samples, 0u);

  DualSenseParser bt(SonyBus::bluetooth);
  std::vector<std::uint8_t> simple(10, 0);
  simple[0] = 0x01;
  ASSERT_EQ(bt.parse(simple, out), ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(bt.parse(good, out), ParseError::too_long);  // 64-byte 0x01 is USB-only
}
