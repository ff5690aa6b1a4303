// Round trip: fake device -> real wire bytes -> fake transport -> the real parser
// (make_parser) returns the synthesised samples within quantisation. The Index config is
// read over the transport exactly as start-up does (0x01 range, 0x10, 0x11 chunks).
#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>

#include "proprio/drivers/fake/fake_rig.hpp"
#include "proprio/drivers/fake/scenarios.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/sony/psmove_parser.hpp"
#include "proprio_test/worst.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::fake;

namespace {

FakeRig demo_rig(std::uint64_t seed) {
  std::string error;
  FakeRigOptions o;
  o.seed = seed;
  o.speed = 0.0;  // as fast as possible
  return FakeRig(make_scenario("demo", 1.75f, error), o);
}

// The config a real session reads before streaming: range report, then the config chunks.
ParserConfig read_index_config(FakeHidTransport& t) {
  ParserConfig cfg;
  std::array<std::uint8_t, 64> buf{};
  buf[0] = 0x01;
  IoResult r = t.get_feature(buf);
  EXPECT_EQ(r.status, IoStatus::ok) << t.last_error();
  cfg.feature_reports.emplace_back(buf.begin(), buf.begin() + static_cast<long>(r.bytes));
  buf.fill(0);
  buf[0] = 0x10;
  EXPECT_EQ(t.get_feature(buf).status, IoStatus::ok);
  for (int k = 0; k < 1000; ++k) {
    buf.fill(0);
    buf[0] = 0x11;
    r = t.get_feature(buf);
    EXPECT_EQ(r.status, IoStatus::ok) << t.last_error();
    cfg.feature_reports.emplace_back(buf.begin(), buf.begin() + static_cast<long>(r.bytes));
    if (buf[1] == 0) break;
  }
  return cfg;
}

struct RoundTrip {
  std::uint64_t reports = 0, samples = 0, mismatches = 0;
  double worst_acc_lsb = 0.0, worst_gyr_lsb = 0.0, worst_mag_uT = 0.0, worst_dt_ns = 0.0;
};

// Reads `reports` reports and compares every parsed sample with the fake's reading
// (minus the factory bias the config declares, which the parser subtracts).
RoundTrip round_trip(FakeHidTransport& t, ImuParser& parser, const ImuModel& model, int reports, bool bias_in_config) {
  RoundTrip rt;
  std::array<std::uint8_t, 64> buf{};
  ParsedReport out;
  bool have_t0 = false;
  std::int64_t parser_t0 = 0, fake_t0 = 0;
  for (int k = 0; k < reports; ++k) {
    const IoResult r = t.read_input(buf, 0);
    if (r.status != IoStatus::ok) {
      ADD_FAILURE() << "read " << k << ": " << t.last_error();
      break;
    }
    const ParseError e = parser.parse(std::span(buf.data(), r.bytes), out);
    EXPECT_EQ(e, ParseError::none) << to_string(e);
    const FakeReport& fr = t.last_report();
    if (fr.sample_count == 0) continue;  // the stale first report: nothing new
    ++rt.reports;
    if (out.count != fr.sample_count) {
      ++rt.mismatches;
      continue;
    }
    for (std::size_t i = 0; i < out.count; ++i) {
      const ImuSample& p = out.samples[i];
      const SynthSample& f = fr.samples[i];
      const glm::vec3 acc_expect = f.reading.acc_mps2 - (bias_in_config ? model.acc.bias : glm::vec3{0.0f});
      const glm::vec3 gyr_expect = f.reading.gyr_radps - (bias_in_config ? model.gyr.bias : glm::vec3{0.0f});
      for (int a = 0; a < 3; ++a) {
        rt.worst_acc_lsb = proprio::test::WorseOf(rt.worst_acc_lsb, double(std::abs(p.acc_mps2[a] - acc_expect[a]) / model.acc.lsb));
        rt.worst_gyr_lsb = proprio::test::WorseOf(rt.worst_gyr_lsb, double(std::abs(p.gyr_radps[a] - gyr_expect[a]) / model.gyr.lsb));
        // ZCM1 sends one magnetometer reading per report (the newer half-frame's).
        const glm::vec3 mag_expect = fr.samples[out.count - 1].reading.mag_uT;
        if (model.has_mag) rt.worst_mag_uT = proprio::test::WorseOf(rt.worst_mag_uT, double(std::abs(p.mag_uT[a] - mag_expect[a])));
      }
      // Sample times on the device clock: only the spacing is comparable.
      if (!have_t0) {
        have_t0 = true;
        parser_t0 = p.t_ns;
        fake_t0 = f.truth.t_ns;
      }
      if (i + 1 == out.count || !model.has_mag)  // PS Move: only the newer half-frame has a sent time
        rt.worst_dt_ns = proprio::test::WorseOf(rt.worst_dt_ns, std::abs(double((p.t_ns - parser_t0) - (f.truth.t_ns - fake_t0))));
      ++rt.samples;
    }
  }
  return rt;
}

std::unique_ptr<ImuParser> parser_for(const char* name, const ParserConfig& cfg) {
  std::string error;
  auto p = make_parser(name, cfg, error);
  if (!p) std::printf("make_parser(%s): %s\n", name, error.c_str());
  return p;
}

}  // namespace

// 100 s of the demo at 1 kHz: crosses the 32-bit 48 MHz tick wrap (every 89.5 s) and the
// 8-bit seq wrap many times; the parser must see every sample once, in order.
TEST(RoundTrip, IndexHmdThroughTheRealParser) {
  FakeRig rig = demo_rig(11);
  auto t = rig.open(proprio::drivers::DeviceRole::head);
  ASSERT_TRUE(t);
  auto parser = parser_for("index-hmd", read_index_config(*t));
  ASSERT_TRUE(parser) << "the index-hmd parser refused the config read over the transport";
  const RoundTrip rt = round_trip(*t, *parser, rig.device(DeviceRole::head)->model, 40'001, true);
  std::printf("index-hmd: %llu reports, %llu samples, worst acc %.3f LSB, gyro %.3f LSB, time %.0f ns; "
              "parser dup %llu stale %llu lost %llu\n",
              static_cast<unsigned long long>(rt.reports), static_cast<unsigned long long>(rt.samples), rt.worst_acc_lsb, rt.worst_gyr_lsb,
              rt.worst_dt_ns, static_cast<unsigned long long>(parser->stats().duplicates), static_cast<unsigned long long>(parser->stats().stale),
              static_cast<unsigned long long>(parser->stats().lost));
  EXPECT_EQ(rt.mismatches, 0u);
  EXPECT_GT(rt.samples, 99'000u);
  EXPECT_LE(rt.worst_acc_lsb, 0.51);
  EXPECT_LE(rt.worst_gyr_lsb, 0.51);
  EXPECT_LE(rt.worst_dt_ns, 21.0);  // one 48 MHz tick
  EXPECT_EQ(parser->stats().lost, 0u);
  EXPECT_GT(parser->stats().duplicates, 0u);  // ring slots repeat across reports
  EXPECT_GE(parser->stats().stale, 1u);       // the stale first report was recognised
}

TEST(RoundTrip, IndexControllerThroughTheRealParser) {
  FakeRig rig = demo_rig(12);
  auto t = rig.open(DeviceRole::right_hand);
  ASSERT_TRUE(t);
  auto parser = parser_for("index-controller", read_index_config(*t));
  ASSERT_TRUE(parser) << "the index-controller parser refused the config read over the transport";
  const RoundTrip rt = round_trip(*t, *parser, rig.device(DeviceRole::right_hand)->model, 25'001, true);
  std::printf("index-controller: %llu reports, %llu samples, worst acc %.3f LSB, gyro %.3f LSB, time %.0f ns\n",
              static_cast<unsigned long long>(rt.reports), static_cast<unsigned long long>(rt.samples), rt.worst_acc_lsb, rt.worst_gyr_lsb,
              rt.worst_dt_ns);
  EXPECT_EQ(rt.mismatches, 0u);
  EXPECT_EQ(rt.samples, 25'000u + 2u);  // the first report brings a full ring of 3
  EXPECT_LE(rt.worst_acc_lsb, 0.51);
  EXPECT_LE(rt.worst_gyr_lsb, 0.51);
  EXPECT_LE(rt.worst_dt_ns, 21.0);
  EXPECT_EQ(parser->stats().lost, 0u);
}

// PS Move ZCM1: no capture exists; the bytes come from the Sony encoder (documented layout).
TEST(RoundTrip, PsMoveZcm1ThroughTheRealParser) {
  FakeRig rig = demo_rig(13);
  auto t = rig.open(DeviceRole::left_hand);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->identity().name, "psmove-zcm1");
  // Start-up reads the three calibration blocks (feature 0x10) before streaming.
  ParserConfig cfg;
  for (int k = 0; k < 3; ++k) {
    std::array<std::uint8_t, 49> buf{};
    buf[0] = 0x10;
    const IoResult r = t->get_feature(buf);
    ASSERT_EQ(r.status, IoStatus::ok) << t->last_error();
    cfg.feature_reports.emplace_back(buf.begin(), buf.begin() + static_cast<long>(r.bytes));
  }
  auto parser = parser_for("psmove-zcm1", cfg);
  ASSERT_TRUE(parser) << "the psmove-zcm1 parser refused the calibration blocks";
  const auto* move = dynamic_cast<const proprio::drivers::sony::PsMoveParser*>(parser.get());
  ASSERT_NE(move, nullptr);
  EXPECT_TRUE(move->has_device_calibration());  // the fake's blocks decoded
  ASSERT_TRUE(rig.device(DeviceRole::left_hand)->model.has_mag) << "worst_mag_uT would check nothing";
  const RoundTrip rt = round_trip(*t, *parser, rig.device(DeviceRole::left_hand)->model, 9'000, false);
  std::printf("psmove-zcm1: %llu reports, %llu samples, worst acc %.3f LSB, gyro %.3f LSB, mag %.3f uT, time %.0f ns\n",
              static_cast<unsigned long long>(rt.reports), static_cast<unsigned long long>(rt.samples), rt.worst_acc_lsb, rt.worst_gyr_lsb,
              rt.worst_mag_uT, rt.worst_dt_ns);
  EXPECT_EQ(rt.mismatches, 0u);
  EXPECT_EQ(rt.samples, 18'000u);
  EXPECT_LE(rt.worst_acc_lsb, 0.51);
  EXPECT_LE(rt.worst_gyr_lsb, 0.51);
  EXPECT_LE(rt.worst_mag_uT, 0.151);
  EXPECT_LE(rt.worst_dt_ns, 1000.0);  // 1 us device clock
  EXPECT_EQ(parser->stats().lost, 0u);
}

#include "proprio/drivers/valve/valve_config.hpp"

// The fake's IMU mounting is the inverse of what parser + fusion apply: rotating parsed
// samples by the config's R_device_imu gives the device-frame specific force, which for a
// level device at rest (the calibration T-pose) is +9.81 m/s^2 along device +Y.
TEST(RoundTrip, ConfigMountingUndoesTheChipRotation) {
  FakeRig rig = demo_rig(21);
  for (DeviceRole role : {DeviceRole::head, DeviceRole::right_hand}) {
    const FakeDeviceSpec* spec = rig.device(role);
    proprio::drivers::valve::ImuCalibration cal;
    proprio::drivers::valve::ImuPose pose;
    std::string error;
    ASSERT_TRUE(proprio::drivers::valve::apply_config_json(spec->parser_config.config_json, cal, pose, error)) << error;
    ASSERT_TRUE(pose.valid);
    EXPECT_NEAR(glm::length(pose.p_device_imu_m - spec->model.T_device_imu.position_m), 0.0f, 1e-6f);
    auto t = rig.open(role);
    auto parser = parser_for(spec->identity.name.c_str(), read_index_config(*t));
    ASSERT_TRUE(parser);
    std::array<std::uint8_t, 64> buf{};
    ParsedReport out;
    glm::dvec3 sum{0.0};
    int n = 0;
    while (n < 200) {  // within the still T-pose (the first 2 s)
      const IoResult r = t->read_input(buf, 0);
      ASSERT_EQ(r.status, IoStatus::ok);
      ASSERT_EQ(parser->parse(std::span(buf.data(), r.bytes), out), ParseError::none);
      for (std::size_t i = 0; i < out.count; ++i, ++n) sum += glm::dvec3(pose.R_device_imu * out.samples[i].acc_mps2);
    }
    const glm::dvec3 mean = sum / double(n);
    EXPECT_NEAR(mean.x, 0.0, 0.02) << spec->identity.name;
    EXPECT_NEAR(mean.y, 9.80665, 0.02) << spec->identity.name;
    EXPECT_NEAR(mean.z, 0.0, 0.02) << spec->identity.name;
  }
}
