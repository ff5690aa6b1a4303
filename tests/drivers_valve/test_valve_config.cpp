// Valve calibration: the zlib config read through 0x11 chunks (real captures) and the 0x01
// range report, plus the exact SI conversion on a hand-built report.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "capture.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/valve/valve_config.hpp"
#include "proprio/drivers/valve/valve_imu.hpp"

namespace pd = proprio::drivers;
namespace pv = proprio::drivers::valve;
using proprio::test::hid_data;

namespace {

const char* const kConfigs[] = {
    "valve-index/index-hmd-28de-2300-config",
    "valve-index/index-controller-wired-28de-2300-config",
    "valve-index/watchman-28de-2102-index-controller-config",
    "valve-index/watchman-28de-2102-index-controller-buttons-config",
    "valve-vive/vive-hmd-28de-2000-config",
    "valve-vive/watchman-28de-2101-vive-wand-config",
};

pd::HexFile read_chunks(const std::string& prefix) {
  pd::HexFile f;
  std::string error;
  EXPECT_TRUE(pd::read_hex_file(hid_data(prefix + "-0x11-chunks.hex").string(), f, error)) << error;
  return f;
}

// One IMU report with the same sample in all 3 slots except seq/ticks.
std::vector<std::uint8_t> imu_report(const std::array<std::int16_t, 6>& raw, std::uint32_t ticks0, std::uint8_t seq0) {
  std::vector<std::uint8_t> r(pv::kImuReportSize, 0);
  r[0] = pv::kImuReportId;
  for (std::size_t s = 0; s < 3; ++s) {
    std::uint8_t* p = r.data() + 1 + s * pv::kImuSlotSize;
    for (std::size_t i = 0; i < 6; ++i) {
      p[2 * i] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(raw[i]) & 0xff);
      p[2 * i + 1] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(raw[i]) >> 8);
    }
    const std::uint32_t t = ticks0 + static_cast<std::uint32_t>(s) * 48'000u;
    for (std::size_t b = 0; b < 4; ++b) p[12 + b] = static_cast<std::uint8_t>(t >> (8 * b));
    p[16] = static_cast<std::uint8_t>(seq0 + s);
  }
  return r;
}

}  // namespace

TEST(ValveConfig, ChunksInflateToTheShippedJsonByteForByte) {
  for (const char* prefix : kConfigs) {
    SCOPED_TRACE(prefix);
    const auto chunks_path = hid_data(std::string(prefix) + "-0x11-chunks.hex");
    PROPRIO_REQUIRE_CAPTURE(chunks_path);
    const pd::HexFile f = read_chunks(prefix);
    pv::ConfigReader reader;
    for (const auto& r : f.reports) ASSERT_EQ(reader.add_chunk(r.bytes), pd::ParseError::none) << "line " << r.line;
    EXPECT_TRUE(reader.complete());
    std::string json, error;
    ASSERT_TRUE(reader.inflate(json, error)) << error;
    EXPECT_EQ(json, proprio::test::read_text(hid_data(std::string(prefix) + ".json")));
  }
}

TEST(ValveConfig, IndexHmdValuesAndPose) {
  const auto path = hid_data("valve-index/index-hmd-28de-2300-config.json");
  PROPRIO_REQUIRE_CAPTURE(path);
  pv::ImuCalibration cal = pv::default_calibration(pv::Variant::index_hmd);
  pv::ImuPose pose;
  std::string error;
  ASSERT_TRUE(pv::apply_config_json(proprio::test::read_text(path), cal, pose, error)) << error;
  EXPECT_FLOAT_EQ(cal.acc_bias_mps2.y, -0.0671509728f);
  EXPECT_FLOAT_EQ(cal.acc_scale.z, 1.00038922f);
  EXPECT_FLOAT_EQ(cal.gyro_bias_radps.z, 0.0266171675f);
  EXPECT_FLOAT_EQ(cal.gyro_scale.x, 1.0f);  // absent in Index configs: stays 1
  ASSERT_TRUE(pose.valid);
  // plus_x = (0,-1,0), plus_z = (0,0,1) -> IMU y = z x x = (1,0,0).
  EXPECT_NEAR(pose.R_device_imu[0].y, -1.0f, 1e-6f);
  EXPECT_NEAR(pose.R_device_imu[1].x, 1.0f, 1e-6f);
  EXPECT_NEAR(pose.R_device_imu[2].z, 1.0f, 1e-6f);
  EXPECT_NEAR(pose.p_device_imu_m.x, -0.05334f, 1e-5f);
  EXPECT_FALSE(pose.has_trackref_from_imu);
}

TEST(ValveConfig, ViveTopLevelFields) {
  const auto path = hid_data("valve-vive/vive-hmd-28de-2000-config.json");
  PROPRIO_REQUIRE_CAPTURE(path);
  pv::ImuCalibration cal = pv::default_calibration(pv::Variant::vive_hmd);
  pv::ImuPose pose;
  std::string error;
  ASSERT_TRUE(pv::apply_config_json(proprio::test::read_text(path), cal, pose, error)) << error;
  EXPECT_FLOAT_EQ(cal.acc_bias_mps2.z, -0.08301f);
  EXPECT_FLOAT_EQ(cal.acc_scale.x, 1.001f);
  EXPECT_FLOAT_EQ(cal.gyro_bias_radps.y, -0.02049f);
  EXPECT_FALSE(pose.valid);
  ASSERT_TRUE(pose.has_trackref_from_imu);
  EXPECT_FLOAT_EQ(pose.trackref_from_imu[2], -1.0f);
}

TEST(ValveConfig, FactoryAcceptsRealChunksAsFeatureReports) {
  const std::string prefix = "valve-index/index-hmd-28de-2300-config";
  PROPRIO_REQUIRE_CAPTURE(hid_data(prefix + "-0x11-chunks.hex"));
  pd::ParserConfig cfg;
  for (const auto& r : read_chunks(prefix).reports) cfg.feature_reports.push_back(r.bytes);
  std::string error;
  auto parser = pd::make_parser("index-hmd", cfg, error);
  ASSERT_NE(parser, nullptr) << error;
  const auto* valve = dynamic_cast<const pv::ImuReportParser*>(parser.get());
  ASSERT_NE(valve, nullptr);
  EXPECT_FLOAT_EQ(valve->calibration().acc_bias_mps2.y, -0.0671509728f);
}

TEST(ValveConfig, BadConfigIsAClearError) {
  pd::ParserConfig cfg;
  cfg.config_json = "{ not json";
  std::string error;
  EXPECT_EQ(pd::make_parser("vive-hmd", cfg, error), nullptr);
  EXPECT_EQ(error, "device config is not a JSON object");
  cfg.config_json = R"({"acc_bias": [1, 2]})";
  EXPECT_EQ(pd::make_parser("vive-hmd", cfg, error), nullptr);
  EXPECT_EQ(error, "config field 'acc_bias' must be an array of 3 numbers");
  cfg.config_json.clear();
  cfg.feature_reports = {{0x11, 0x05, 0x78, 0x9c}};  // length says 5, only 2 bytes follow
  EXPECT_EQ(pd::make_parser("vive-hmd", cfg, error), nullptr);
  EXPECT_NE(error.find("shorter than its layout"), std::string::npos) << error;
  cfg.feature_reports = {{0x11, 0x02, 0x78, 0x9c}, {0x11, 0x00}};  // a zlib header and nothing else
  EXPECT_EQ(pd::make_parser("vive-hmd", cfg, error), nullptr);
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  cfg.feature_reports = {{0x25, 0x00}};
  EXPECT_EQ(pd::make_parser("vive-hmd", cfg, error), nullptr);
  EXPECT_NE(error.find("not a Valve calibration report"), std::string::npos) << error;
}

TEST(ValveRange, CodesGiveMpu6500Ranges) {
  pv::ImuCalibration cal;
  // The watchman dongle's real reply (control capture): 01 03 02 = +-2000 deg/s, +-8 g.
  ASSERT_EQ(pv::apply_range_report(std::vector<std::uint8_t>{0x01, 0x03, 0x02, 0xbc}, cal), pd::ParseError::none);
  EXPECT_NEAR(cal.gyro_range_radps, 2000.0f * 3.14159265f / 180.0f, 1e-4f);
  EXPECT_NEAR(cal.acc_range_mps2, 8.0f * 9.80665f, 1e-4f);
  EXPECT_EQ(pv::apply_range_report(std::vector<std::uint8_t>{0x01, 0x04, 0x00}, cal), pd::ParseError::bad_value);
  EXPECT_EQ(pv::apply_range_report(std::vector<std::uint8_t>{0x01, 0x01}, cal), pd::ParseError::too_short);
  EXPECT_EQ(pv::apply_range_report(std::vector<std::uint8_t>{0x02, 0x01, 0x01}, cal), pd::ParseError::wrong_report_id);
}

TEST(ValveImu, SiConversionAppliesRangeScaleAndBias) {
  pv::ImuCalibration cal;
  cal.acc_range_mps2 = 4.0f * 9.80665f;  // 8192 LSB/g
  cal.gyro_range_radps = 2.0f;
  cal.acc_scale = glm::vec3(1.0f, 2.0f, 0.5f);
  cal.acc_bias_mps2 = glm::vec3(0.1f, 0.0f, -0.2f);
  cal.gyro_bias_radps = glm::vec3(0.0f, 0.01f, 0.0f);
  pv::ImuReportParser parser(pv::Variant::vive_hmd, cal);
  pd::ParsedReport out;
  const std::array<std::int16_t, 6> raw{8192, -4096, 16384, 16384, 0, -32768};
  ASSERT_EQ(parser.parse(imu_report(raw, 1000, 10), out), pd::ParseError::none);
  EXPECT_EQ(out.count, 0u);  // first report: stale by definition
  ASSERT_EQ(parser.parse(imu_report(raw, 1000 + 3 * 48'000, 13), out), pd::ParseError::none);
  ASSERT_EQ(out.count, 3u);
  const auto& s = out.samples[0];
  EXPECT_NEAR(s.acc_mps2.x, 9.80665f * 1.0f - 0.1f, 1e-5f);
  EXPECT_NEAR(s.acc_mps2.y, -0.5f * 9.80665f * 2.0f, 1e-5f);
  EXPECT_NEAR(s.acc_mps2.z, 2.0f * 9.80665f * 0.5f + 0.2f, 1e-5f);
  EXPECT_NEAR(s.gyr_radps.x, 1.0f, 1e-6f);
  EXPECT_NEAR(s.gyr_radps.y, -0.01f, 1e-6f);
  EXPECT_NEAR(s.gyr_radps.z, -2.0f, 1e-6f);
  EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 1'000'000);
  EXPECT_FALSE(s.has_mag);
}

TEST(ValveProtocol, StartupTablesAreData) {
  const pd::DeviceProtocol* p = pd::find_protocol("index-hmd");
  ASSERT_NE(p, nullptr);
  ASSERT_GE(p->startup.size(), 2u);
  EXPECT_EQ(p->startup[0].kind, pd::ControlKind::send_feature);
  EXPECT_EQ(std::vector<std::uint8_t>(p->startup[0].bytes.begin(), p->startup[0].bytes.end()),
            (std::vector<std::uint8_t>{0x04, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(p->startup[1].bytes[1], 0x03);
  EXPECT_EQ(pd::find_protocol("index-controller")->startup[1].bytes[1], 0x02);
  EXPECT_EQ(p->report_size, 52u);
  EXPECT_TRUE(p->keepalive.empty());
}

TEST(ValveImu, DeviceClockRestartStartsANewEpochWithoutGoingBack) {
  pv::ImuReportParser parser(pv::Variant::index_hmd, pv::default_calibration(pv::Variant::index_hmd));
  pd::ParsedReport out;
  const std::array<std::int16_t, 6> raw{0, 0, 8192, 0, 0, 0};
  parser.parse(imu_report(raw, 2'000'000'000u, 10), out);  // stale first report
  parser.parse(imu_report(raw, 2'000'144'000u, 13), out);
  ASSERT_EQ(out.count, 3u);
  const std::int64_t last_t = out.samples[2].t_ns;
  const std::uint64_t last_seq = out.samples[2].seq;
  // Ticks ~40 s older than the stream: the device restarted its clock.
  ASSERT_EQ(parser.parse(imu_report(raw, 100'000'000u, 0), out), pd::ParseError::none);
  ASSERT_EQ(out.count, 3u);
  EXPECT_EQ(out.samples[0].t_ns, last_t + 1'000'000);  // one nominal period later
  EXPECT_EQ(out.samples[1].t_ns - out.samples[0].t_ns, 1'000'000);
  EXPECT_EQ(out.samples[0].seq, last_seq + 1);
  // And the new epoch continues normally.
  ASSERT_EQ(parser.parse(imu_report(raw, 100'144'000u, 3), out), pd::ParseError::none);
  ASSERT_EQ(out.count, 3u);
  EXPECT_EQ(out.samples[0].t_ns, last_t + 4'000'000);
  EXPECT_EQ(parser.stats().lost, 0u);
}

TEST(ValveImu, SlightlyOlderReportIsDuplicatesNotARestart) {
  pv::ImuReportParser parser(pv::Variant::index_hmd, pv::default_calibration(pv::Variant::index_hmd));
  pd::ParsedReport out;
  const std::array<std::int16_t, 6> raw{0, 0, 8192, 0, 0, 0};
  parser.parse(imu_report(raw, 50'000'000u, 10), out);
  parser.parse(imu_report(raw, 50'144'000u, 13), out);
  ASSERT_EQ(parser.parse(imu_report(raw, 40'000'000u, 200), out), pd::ParseError::none);  // 0.2 s older
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(parser.stats().duplicates, 3u);  // all three slots counted as duplicates, not dropped silently
}
