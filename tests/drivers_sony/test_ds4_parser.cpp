// DualShock 4 input reports. No real DS4 input report was ever published (hid-tools
// synthesises them), so these reports are BUILT HERE from the documented layout
// (hid-playstation struct dualshock4_input_report_common, docs/devices.md); the calibration
// is the real pad's (expected-calibration.txt numbers, typed in as test constants).
#include <gtest/gtest.h>

#include <cmath>

#include "proprio/drivers/sony/ds4_parser.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::sony;
using sony_test::put_i16;
using sony_test::put_u16;

namespace {

// The real pad's kernel calibration (shared/data/hid/sony-dualshock4/expected-calibration.txt).
DsImuCalibration real_pad() {
  DsImuCalibration c;
  c.accel = {DsAxisCalibration{-73, 16384, 16472}, DsAxisCalibration{-352, 16384, 16344},
             DsAxisCalibration{81, 16384, 16319}};
  c.gyro = {DsAxisCalibration{0, 1105920, 17827}, DsAxisCalibration{0, 1105920, 17777},
            DsAxisCalibration{0, 1105920, 17748}};
  return c;
}

struct Ds4Fields {
  std::array<int, 3> gyro{};
  std::array<int, 3> accel{};
  std::uint16_t timestamp = 0;
  std::uint8_t counter = 0;  // 6 bits
  std::uint8_t lx = 128, ly = 128, rx = 128, ry = 128, l2 = 0, r2 = 0;
  std::array<std::uint8_t, 2> buttons{0x08, 0x00};  // hat released = 8
  std::uint8_t status = 0x05;
};

std::vector<std::uint8_t> build(const Ds4Fields& f, bool bt) {
  std::vector<std::uint8_t> r(bt ? ds4::kBtReportSize : ds4::kUsbReportSize, 0);
  r[0] = bt ? ds4::kBtReportId : ds4::kUsbReportId;
  if (bt) r[1] = 0xC0;  // hid + crc flags as a real pad sends
  // The common block's start as hid-playstation lays it out, typed in here so a wrong offset in
  // the parser cannot hide: USB after the report id (1), Bluetooth 0x11 after the id and two
  // bytes (struct dualshock4_input_report_bt: report_id, reserved[2], common).
  const std::size_t c = bt ? 3 : 1;
  r[c + 0] = f.lx;
  r[c + 1] = f.ly;
  r[c + 2] = f.rx;
  r[c + 3] = f.ry;
  r[c + 4] = f.buttons[0];
  r[c + 5] = f.buttons[1];
  r[c + 6] = static_cast<std::uint8_t>(f.counter << 2);
  r[c + 7] = f.l2;
  r[c + 8] = f.r2;
  put_u16(r, c + 9, f.timestamp);
  for (std::size_t i = 0; i < 3; ++i) {
    put_i16(r, c + 12 + 2 * i, f.gyro[i]);
    put_i16(r, c + 18 + 2 * i, f.accel[i]);
  }
  r[c + 29] = f.status;
  if (bt) crc32_store(kCrcSeedInput, r);
  return r;
}

double kernel_accel_mps2(const DsAxisCalibration& a, int raw) {
  return (raw - a.bias) * static_cast<double>(a.numer) / a.denom / 8192.0 * sony_test::kG;
}
double kernel_gyro_radps(const DsAxisCalibration& g, int raw) {
  return (raw - g.bias) * static_cast<double>(g.numer) / g.denom / 1024.0 * sony_test::kPi / 180.0;
}

}  // namespace

TEST(Ds4Parser, UsbReportDecodesToSiWithTheRealCalibration) {
  Ds4Parser parser(SonyBus::usb, real_pad());
  Ds4Fields f;
  f.accel = {8163, -8524, 8240};  // x at its +1 g reading, y at -1 g, z at +1 g
  f.gyro = {8914, -4000, 100};
  f.timestamp = 1000;
  ParsedReport out;
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  ASSERT_EQ(out.count, 1u);
  const ImuSample& s = out.samples[0];
  EXPECT_NEAR(s.acc_mps2.x, sony_test::kG, 1e-3);
  EXPECT_NEAR(s.acc_mps2.y, -sony_test::kG, 1e-3);
  EXPECT_NEAR(s.acc_mps2.z, sony_test::kG, 1e-3);
  const DsImuCalibration c = real_pad();
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    EXPECT_NEAR(s.gyr_radps[i], kernel_gyro_radps(c.gyro[u], f.gyro[u]), 1e-4) << i;
    EXPECT_NEAR(s.acc_mps2[i], kernel_accel_mps2(c.accel[u], f.accel[u]), 1e-4) << i;
  }
  // ~540 deg/s: the calibration's reference speed at (plus - minus) / 2 counts.
  EXPECT_NEAR(s.gyr_radps.x, 540.0 * sony_test::kPi / 180.0, 0.05);
  EXPECT_EQ(s.t_ns, 1000 * 16'000 / 3);
  EXPECT_FALSE(s.has_mag);
}

TEST(Ds4Parser, BluetoothReportNeedsValidCrc) {
  Ds4Parser parser(SonyBus::bluetooth, real_pad());
  Ds4Fields f;
  f.accel = {-73, 8000, -352};
  auto r = build(f, true);
  ParsedReport out;
  ASSERT_EQ(parser.parse(r, out), ParseError::none);
  ASSERT_EQ(out.count, 1u);
  EXPECT_NEAR(out.samples[0].acc_mps2.x, 0.0, 1e-4);  // raw == bias

  f.timestamp = 750;
  r = build(f, true);
  r[30] ^= 0x40;  // one flipped bit past the sensor fields: the CRC covers every byte
  EXPECT_EQ(parser.parse(r, out), ParseError::bad_crc);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(parser.stats().rejected, 1u);
}

TEST(Ds4Parser, TimestampUnwrapsAcrossTheU16Wrap) {
  Ds4Parser parser(SonyBus::usb, real_pad());
  Ds4Fields f;
  std::int64_t previous = -1;
  std::uint16_t ts = 65536 - 3 * 750;  // wraps after three 4 ms reports
  for (int i = 0; i < 8; ++i) {
    f.timestamp = ts;
    f.counter = static_cast<std::uint8_t>(i & 0x3F);
    ParsedReport out;
    ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
    ASSERT_EQ(out.count, 1u);
    if (i > 0) {
      EXPECT_EQ(out.samples[0].t_ns - previous, 4'000'000) << i;  // 750 ticks * 16/3 us
    }
    previous = out.samples[0].t_ns;
    ts = static_cast<std::uint16_t>(ts + 750);
  }
  EXPECT_EQ(parser.stats().samples, 8u);
  EXPECT_EQ(parser.stats().lost, 0u);
}

TEST(Ds4Parser, RepeatedTimestampIsADuplicateAndCounterGapsAreLost) {
  Ds4Parser parser(SonyBus::usb, real_pad());
  Ds4Fields f;
  ParsedReport out;
  f.timestamp = 100;
  f.counter = 1;
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  f.counter = 2;  // new report, same IMU sample
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_TRUE(out.input.valid);
  EXPECT_EQ(parser.stats().duplicates, 1u);
  f.counter = 6;  // 3, 4, 5 never arrived
  f.timestamp = 100 + 4 * 750;
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  EXPECT_EQ(out.count, 1u);
  EXPECT_EQ(parser.stats().lost, 3u);
  EXPECT_EQ(out.samples[0].seq, 6u);
}

TEST(Ds4Parser, InputStateFromDocumentedBits) {
  Ds4Parser parser(SonyBus::usb, real_pad());
  Ds4Fields f;
  f.lx = 255;
  f.ly = 0;
  f.r2 = 255;
  f.l2 = 0;
  f.buttons = {0x28, 0x01};  // hat released (8) + cross (bit 5); L1
  f.status = 0x03;           // 30 % (kernel: level * 10 + 5)
  ParsedReport out;
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  EXPECT_TRUE(out.input.valid);
  EXPECT_EQ(out.input.buttons, 0x0128u);
  EXPECT_FLOAT_EQ(out.input.axes[0], 1.0f);
  EXPECT_FLOAT_EQ(out.input.axes[1], -1.0f);  // clamped: 0 is one count past -127
  EXPECT_FLOAT_EQ(out.input.axes[2], 1.0f);
  EXPECT_FLOAT_EQ(out.input.axes[3], 0.0f);
  EXPECT_NEAR(out.input.battery, 0.35f, 1e-6);
}

TEST(Ds4Parser, CalibrationReportThroughParseReplacesTheFallback) {
  Ds4Parser parser(SonyBus::usb);
  EXPECT_FALSE(parser.has_device_calibration());
  std::vector<std::uint8_t> cal(37, 0);
  cal[0] = 0x02;
  // acc x +-8192 around 0, the rest left zero (kernel fallback for those axes).
  put_i16(cal, 23, 8192);
  put_i16(cal, 25, -8192);
  ParsedReport out;
  ASSERT_EQ(parser.parse(cal, out), ParseError::none);
  EXPECT_TRUE(parser.has_device_calibration());
  EXPECT_EQ(parser.calibration().accel[0].denom, 16384);
  EXPECT_EQ(parser.calibration().accel[1].denom, 32767);  // zero range -> fallback
  Ds4Fields f;
  f.accel = {4096, 8192, 0};
  ASSERT_EQ(parser.parse(build(f, false), out), ParseError::none);
  EXPECT_NEAR(out.samples[0].acc_mps2.x, 0.5 * sony_test::kG, 1e-4);
  EXPECT_NEAR(out.samples[0].acc_mps2.y, sony_test::kG, 1e-3);  // fallback: 8192 counts per g
}

TEST(Ds4Parser, BluetoothMinimalReportGivesInputsOnly) {
  Ds4Parser parser(SonyBus::bluetooth);
  std::vector<std::uint8_t> r(10, 0);
  r[0] = 0x01;
  r[1] = 255;  // lx
  r[5] = 0x18; // hat 8 + square
  ParsedReport out;
  ASSERT_EQ(parser.parse(r, out), ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_TRUE(out.input.valid);
  EXPECT_EQ(out.input.buttons & 0xFFu, 0x18u);
}

TEST(Ds4Parser, MalformedReportsAreRejectedAndLeaveStateUnchanged) {
  Ds4Parser usb(SonyBus::usb, real_pad());
  Ds4Fields f;
  f.timestamp = 500;
  ParsedReport out;
  ASSERT_EQ(usb.parse(build(f, false), out), ParseError::none);
  const ParseStats before = usb.stats();

  auto good = build(f, false);
  EXPECT_EQ(usb.parse({}, out), ParseError::too_short);
  EXPECT_EQ(usb.parse(std::span(good).first(63), out), ParseError::too_short);
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(usb.parse(longer, out), ParseError::too_long);
  auto wrong = good;
  wrong[0] = 0x11;
  EXPECT_EQ(usb.parse(wrong, out), ParseError::wrong_report_id);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(usb.stats().rejected, before.rejected + 4);
  EXPECT_EQ(usb.stats().samples, before.samples);

  // The next good report continues the same clock: nothing was disturbed.
  f.timestamp = 500 + 750;
  ASSERT_EQ(usb.parse(build(f, false), out), ParseError::none);
  EXPECT_EQ(out.samples[0].t_ns, (500 + 750) * 16'000LL / 3);

  Ds4Parser bt(SonyBus::bluetooth);
  auto bt_report = build(f, true);
  EXPECT_EQ(bt.parse(std::span(bt_report).first(77), out), ParseError::too_short);
  bt_report.push_back(0);
  EXPECT_EQ(bt.parse(bt_report, out), ParseError::too_long);
  EXPECT_EQ(bt.parse(good, out), ParseError::too_long);  // 64-byte 0x01 is not the 10-byte BT form
}
