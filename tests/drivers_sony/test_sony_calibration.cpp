// DS4 / DualSense calibration feature reports from real pads (shared/data/hid/sony-*, read
// at run time) decoded as Linux hid-playstation does; every number of the kernel selftest's
// expected-calibration.txt is compared. Also: the Bluetooth CRC32 on the real blobs.
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <sstream>

#include "proprio/drivers/sony/ds_calibration.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::sony;

namespace {

// "gyro_bias pitch=30 yaw=5" -> {"gyro_bias.pitch": 30, ...};
// "accel x bias=-73 numer=16384" -> {"accel.x.bias": -73, ...}.
std::map<std::string, long> parse_expected(const std::string& text) {
  std::map<std::string, long> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream tokens(line);
    std::string prefix, token;
    tokens >> prefix;
    while (tokens >> token) {
      const auto eq = token.find('=');
      if (eq == std::string::npos) {
        prefix += "." + token;  // the axis word of "accel x ..."
        continue;
      }
      values[prefix + "." + token.substr(0, eq)] = std::stol(token.substr(eq + 1));
    }
  }
  return values;
}

std::optional<long> decoded_value(const std::string& key, const DsCalibrationFields& f, const DsImuCalibration& c) {
  static const std::map<std::string, std::size_t> kAxis{{"pitch", 0}, {"yaw", 1}, {"roll", 2},
                                                        {"x", 0},     {"y", 1},   {"z", 2}};
  const auto dot = key.rfind('.');
  const std::string head = key.substr(0, dot), tail = key.substr(dot + 1);
  auto axis_of = [&](const std::string& word) -> std::optional<std::size_t> {
    const auto it = kAxis.find(word);
    if (it == kAxis.end()) return std::nullopt;
    return it->second;
  };
  if (head == "gyro_bias" && axis_of(tail)) return f.gyro_bias[*axis_of(tail)];
  if (head == "gyro_plus" && axis_of(tail)) return f.gyro_plus[*axis_of(tail)];
  if (head == "gyro_minus" && axis_of(tail)) return f.gyro_minus[*axis_of(tail)];
  if (head == "gyro_speed") {
    if (tail == "plus") return f.gyro_speed_plus;
    if (tail == "minus") return f.gyro_speed_minus;
  }
  if (head.rfind("acc_", 0) == 0 && axis_of(head.substr(4))) {
    const std::size_t a = *axis_of(head.substr(4));
    if (tail == "plus") return f.acc_plus[a];
    if (tail == "minus") return f.acc_minus[a];
  }
  for (const char* sensor : {"accel", "gyro"}) {
    const std::string p = std::string(sensor) + ".";
    if (head.rfind(p, 0) != 0 || !axis_of(head.substr(p.size()))) continue;
    const DsAxisCalibration& axis =
        (std::string(sensor) == "accel" ? c.accel : c.gyro)[*axis_of(head.substr(p.size()))];
    if (tail == "bias") return axis.bias;
    if (tail == "numer") return axis.numer;
    if (tail == "denom") return axis.denom;
  }
  return std::nullopt;
}

void expect_all_numbers(const std::string& expected_file, const DsCalibrationFields& f, std::size_t expected_count) {
  std::string text;
  ASSERT_TRUE(sony_test::load_text(expected_file, text)) << expected_file;
  const auto expected = parse_expected(text);
  // Guards the reader itself: a format change must not turn this into a no-op.
  ASSERT_EQ(expected.size(), expected_count) << "unexpected number of values in " << expected_file;
  const DsImuCalibration c = ds_calibration_from_fields(f);
  for (const auto& [key, value] : expected) {
    const auto got = decoded_value(key, f, c);
    ASSERT_TRUE(got.has_value()) << "no decoded counterpart for '" << key << "'";
    EXPECT_EQ(*got, value) << key;
  }
}

// raw fields 17 (3 bias + 3 plus + 3 minus + 2 speed + 6 accel) + processed 18.
constexpr std::size_t kDs4ExpectedValues = 35;

}  // namespace

TEST(SonyCrc, RealDs4BluetoothCalibrationReportHasValidCrc) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualshock4/feature-0x05-calibration-bt.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  EXPECT_TRUE(crc32_matches(kCrcSeedFeature, reports[0]));
  EXPECT_EQ(crc32_with_seed(kCrcSeedFeature, std::span(reports[0]).first(37)), 0x4d64fccau);  // from the data README
  EXPECT_FALSE(crc32_matches(kCrcSeedInput, reports[0]));  // the seed matters
  auto corrupted = reports[0];
  corrupted[10] ^= 0x01;
  EXPECT_FALSE(crc32_matches(kCrcSeedFeature, corrupted));
}

TEST(SonyCrc, RealDualSenseFirmwareReportHasValidCrc) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualsense/feature-0x20-firmware.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  EXPECT_TRUE(crc32_matches(kCrcSeedFeature, reports[0]));
}

TEST(SonyCrc, StoreThenMatchRoundTrips) {
  std::vector<std::uint8_t> r(78, 0);
  r[0] = 0x11;
  r[20] = 0x5a;
  crc32_store(kCrcSeedInput, r);
  EXPECT_TRUE(crc32_matches(kCrcSeedInput, r));
  EXPECT_FALSE(crc32_matches(kCrcSeedInput, std::span(r).first(4)));  // too short to hold a CRC
}

TEST(Ds4Calibration, RealUsbReportMatchesKernelSelftest) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualshock4/feature-0x02-calibration-usb.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  DsCalibrationFields f;
  ASSERT_EQ(decode_ds_calibration_fields(reports[0], CalibrationReportKind::ds4_usb, f), ParseError::none);
  expect_all_numbers("sony-dualshock4/expected-calibration.txt", f, kDs4ExpectedValues);
}

TEST(Ds4Calibration, RealBluetoothReportMatchesKernelSelftest) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualshock4/feature-0x05-calibration-bt.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  DsCalibrationFields f;
  ASSERT_EQ(decode_ds_calibration_fields(reports[0], CalibrationReportKind::ds4_bt, f), ParseError::none);
  expect_all_numbers("sony-dualshock4/expected-calibration.txt", f, kDs4ExpectedValues);
}

TEST(Ds4Calibration, UsbAndBluetoothOrdersGiveTheSameFields) {
  std::string why;
  const auto usb = sony_test::load_hex("sony-dualshock4/feature-0x02-calibration-usb.hex", why);
  SONY_SKIP_IF_MISSING(usb, why);
  const auto bt = sony_test::load_hex("sony-dualshock4/feature-0x05-calibration-bt.hex", why);
  SONY_SKIP_IF_MISSING(bt, why);
  DsCalibrationFields a, b;
  ASSERT_EQ(decode_ds_calibration_fields(usb[0], CalibrationReportKind::ds4_usb, a), ParseError::none);
  ASSERT_EQ(decode_ds_calibration_fields(bt[0], CalibrationReportKind::ds4_bt, b), ParseError::none);
  EXPECT_EQ(a.gyro_plus, b.gyro_plus);
  EXPECT_EQ(a.gyro_minus, b.gyro_minus);
  // Reading the BT report with the USB order must give different (wrong) numbers.
  DsCalibrationFields wrong;
  auto as_usb = bt[0];
  as_usb[0] = 0x02;
  as_usb.resize(37);
  ASSERT_EQ(decode_ds_calibration_fields(as_usb, CalibrationReportKind::ds4_usb, wrong), ParseError::none);
  EXPECT_NE(wrong.gyro_minus, a.gyro_minus);
}

TEST(DualSenseCalibration, RealReportMatchesKernelSelftest) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualsense/feature-0x05-calibration.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  DsCalibrationFields f;
  ASSERT_EQ(decode_ds_calibration_fields(reports[0], CalibrationReportKind::dualsense_usb, f), ParseError::none);
  expect_all_numbers("sony-dualsense/expected-calibration.txt", f, kDs4ExpectedValues);
}

TEST(DualSenseCalibration, BluetoothFormNeedsItsCrc) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualsense/feature-0x05-calibration.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  DsCalibrationFields f;
  // The USB form has zeros where Bluetooth carries the CRC.
  EXPECT_EQ(decode_ds_calibration_fields(reports[0], CalibrationReportKind::dualsense_bt, f), ParseError::bad_crc);
  auto bt = reports[0];
  crc32_store(kCrcSeedFeature, bt);
  EXPECT_EQ(decode_ds_calibration_fields(bt, CalibrationReportKind::dualsense_bt, f), ParseError::none);
  EXPECT_EQ(f.acc_plus[1], 8067);
}

TEST(DsCalibration, RejectsMalformedReports) {
  std::vector<std::uint8_t> r(37, 0);
  r[0] = 0x02;
  DsCalibrationFields f;
  f.gyro_speed_plus = 77;
  EXPECT_EQ(decode_ds_calibration_fields({}, CalibrationReportKind::ds4_usb, f), ParseError::too_short);
  EXPECT_EQ(decode_ds_calibration_fields(std::span(r).first(36), CalibrationReportKind::ds4_usb, f),
            ParseError::too_short);
  r.push_back(0);
  EXPECT_EQ(decode_ds_calibration_fields(r, CalibrationReportKind::ds4_usb, f), ParseError::too_long);
  r.pop_back();
  r[0] = 0x05;
  EXPECT_EQ(decode_ds_calibration_fields(r, CalibrationReportKind::ds4_usb, f), ParseError::wrong_report_id);
  EXPECT_EQ(f.gyro_speed_plus, 77);  // untouched on error
}

TEST(DsCalibration, ZeroRangesFallBackLikeTheKernel) {
  DsCalibrationFields f;  // all zero: every denom would be 0
  const DsImuCalibration c = ds_calibration_from_fields(f);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.accel[i].numer, 4 * 8192);
    EXPECT_EQ(c.accel[i].denom, 32767);
    EXPECT_EQ(c.gyro[i].numer, 2048 * 1024);
    EXPECT_EQ(c.gyro[i].denom, 32767);
  }
}

TEST(DsCalibration, KernelIntegerMathMatchesMultFrac) {
  const DsAxisCalibration accel_x{-73, 16384, 16472};
  // Raw reading at +1 g (acc_x plus = 8163) is 8192 counts of 1/8192 g.
  EXPECT_EQ(ds_apply_kernel(accel_x, 8163), 8192);
  EXPECT_EQ(ds_apply_kernel(accel_x, -8309), -8192);
  // (100 + 73) * 16384 / 16472 = 172.076.. -> 172 (truncating, as mult_frac)
  EXPECT_EQ(ds_apply_kernel(accel_x, 100), 172);
  EXPECT_EQ(ds_apply_kernel(DsAxisCalibration{0, 1, 0}, 100), 0);  // total: no division by zero
}
