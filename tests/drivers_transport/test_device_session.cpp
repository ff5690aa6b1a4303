// DeviceSession through the scripted transport: start-up steps in order, stalls retried,
// failures explained in one line, reports parsed, keep-alive on schedule, disconnects.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "proprio/drivers/device_session.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "scripted_transport.hpp"
#include "test_parser_stub.hpp"

namespace pd = proprio::drivers;
namespace pt = proprio::test;

namespace {

constexpr std::int64_t kMs = 1'000'000;

pd::DeviceIdentity test_identity() {
  pd::DeviceIdentity id;
  id.name = "test-imu";
  id.product = "Test IMU";
  id.path = "/dev/hidraw9";
  id.serial = "T-1";
  return id;
}

struct CollectingSink final : pd::SampleSink {
  std::vector<pd::ImuSample> samples;
  std::vector<std::int64_t> host_ns;
  void on_report(const pd::DeviceIdentity& device, const pd::ParsedReport& report, std::int64_t t) noexcept override {
    EXPECT_EQ(device.path, "/dev/hidraw9");
    for (std::size_t i = 0; i < report.count; ++i) samples.push_back(report.samples[i]);
    host_ns.push_back(t);
  }
};

struct Fixture {
  std::shared_ptr<pt::TransportScript> script = std::make_shared<pt::TransportScript>();
  pt::TestDeps test_deps;
  Fixture() { script->feature_replies[0x10] = {0x10, 0xaa, 0xbb, 0xcc}; }
  pd::DeviceSession session(pd::SessionOptions options = {}) {
    return pd::DeviceSession(std::make_unique<pt::ScriptedTransport>(script, test_identity()), test_deps.deps(),
                             options);
  }
};

}  // namespace

TEST(DeviceSession, StartupStepsRunInOrderAndFeedTheParserConfig) {
  Fixture f;
  pd::DeviceSession s = f.session();
  EXPECT_EQ(s.state(), pd::SessionState::idle);
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(s.state(), pd::SessionState::running);

  ASSERT_EQ(f.script->calls.size(), 3u);
  EXPECT_EQ(f.script->calls[0].kind, 'S');
  EXPECT_EQ(f.script->calls[0].bytes, std::vector<std::uint8_t>(pt::kEnable.begin(), pt::kEnable.end()));
  EXPECT_EQ(f.script->calls[1].kind, 'G');
  EXPECT_EQ(f.script->calls[1].bytes, std::vector<std::uint8_t>{0x10});
  EXPECT_EQ(f.script->calls[2].kind, 'W');
  EXPECT_EQ(f.script->calls[2].bytes, std::vector<std::uint8_t>(pt::kLed.begin(), pt::kLed.end()));
  EXPECT_EQ(*f.test_deps.sleeps, std::vector<std::uint32_t>{25}) << "the wait step, between enable and read";

  // The reply, trimmed to the bytes the device returned, reaches the parser factory.
  ASSERT_EQ(f.test_deps.configs->size(), 1u);
  ASSERT_EQ(f.test_deps.configs->front().feature_reports.size(), 1u);
  EXPECT_EQ(f.test_deps.configs->front().feature_reports[0], (std::vector<std::uint8_t>{0x10, 0xaa, 0xbb, 0xcc}));
  EXPECT_EQ(s.stats().starts, 1u);
  EXPECT_EQ(s.stats().step_retries, 0u);
}

TEST(DeviceSession, StalledFeatureReportIsRetriedThenSucceeds) {
  Fixture f;
  f.script->feature_stalls[0x10] = 2;  // stalls twice, answers on the third try
  pd::DeviceSession s = f.session();
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(f.script->count('G'), 3u);
  EXPECT_EQ(s.stats().step_retries, 2u);
  // Two retry pauses of retry_wait_ms after the 25 ms wait step.
  EXPECT_EQ(*f.test_deps.sleeps, (std::vector<std::uint32_t>{25, 20, 20}));
}

TEST(DeviceSession, PermanentlyStalledFeatureReportFailsWithOneLineWhy) {
  Fixture f;
  f.script->feature_stalls[0x10] = 100;
  pd::DeviceSession s = f.session();
  EXPECT_FALSE(s.start(0));
  EXPECT_EQ(s.state(), pd::SessionState::failed);
  EXPECT_EQ(f.script->count('G'), 3u) << "step_attempts = 3";
  EXPECT_EQ(f.script->count('W'), 0u) << "steps after the failed one must not run";
  const std::string& why = s.reason();
  EXPECT_EQ(why,
            "Test IMU (/dev/hidraw9): start-up step 3/4 'read calibration (feature 0x10)' failed after 3 tries: "
            "feature report stalled: Broken pipe (scripted)");
  EXPECT_EQ(s.stats().start_failures, 1u);

  // The device recovers: start() may be called again on the same session.
  f.script->feature_stalls[0x10] = 0;
  EXPECT_TRUE(s.start(5 * kMs)) << s.reason();
  EXPECT_TRUE(s.reason().empty());
  EXPECT_EQ(s.stats().starts, 1u);
}

TEST(DeviceSession, DisconnectDuringStartupIsNotRetried) {
  Fixture f;
  f.script->disconnected = true;
  pd::DeviceSession s = f.session();
  EXPECT_FALSE(s.start(0));
  EXPECT_EQ(s.state(), pd::SessionState::disconnected);
  EXPECT_EQ(f.script->calls.size(), 1u) << "no retries against a device that is gone";
  EXPECT_NE(s.reason().find("device disconnected"), std::string::npos) << s.reason();
  EXPECT_FALSE(s.start(0)) << "a disconnected session needs a new transport";
}

TEST(DeviceSession, UnknownProtocolOrParserFailsClearly) {
  Fixture f;
  pd::DeviceIdentity id = test_identity();
  id.name = "no-such-device";
  pd::DeviceSession no_protocol(std::make_unique<pt::ScriptedTransport>(f.script, id));
  EXPECT_FALSE(no_protocol.start(0));
  EXPECT_EQ(no_protocol.reason(), "Test IMU (/dev/hidraw9): proprio has no start-up sequence for 'no-such-device'");

  pd::DeviceSession no_parser(std::make_unique<pt::ScriptedTransport>(f.script, id), f.test_deps.deps());
  EXPECT_FALSE(no_parser.start(0));
  EXPECT_EQ(no_parser.reason(),
            "Test IMU (/dev/hidraw9): cannot build the 'no-such-device' decoder: unknown device 'no-such-device'");
}

TEST(DeviceSession, ReportsAreParsedAndDelivered) {
  Fixture f;
  pd::DeviceSession s = f.session();
  ASSERT_TRUE(s.start(0));
  f.script->inputs.push_back(pt::test_report(1, 100, -200, 981));
  f.script->inputs.push_back({0x99, 0, 0, 0, 0, 0, 0, 0});  // wrong id
  f.script->inputs.push_back(pt::test_report(2, 0, 0, 1000));
  CollectingSink sink;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.pump(i * kMs, 0, sink), pd::SessionState::running);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(sink.samples[0].seq, 1u);
  EXPECT_NEAR(sink.samples[0].acc_mps2.x, 1.00f, 1e-5f);
  EXPECT_NEAR(sink.samples[0].acc_mps2.y, -2.00f, 1e-5f);
  EXPECT_NEAR(sink.samples[0].acc_mps2.z, 9.81f, 1e-5f);
  EXPECT_EQ(sink.host_ns, (std::vector<std::int64_t>{0, 2 * kMs}));
  EXPECT_EQ(s.stats().reports, 3u);
  EXPECT_EQ(s.stats().rejected, 1u);
  EXPECT_EQ(s.stats().samples, 2u);
  EXPECT_EQ(s.stats().timeouts, 1u);
  ASSERT_NE(s.parser_stats(), nullptr);
  EXPECT_EQ(s.parser_stats()->rejected, 1u);
}

TEST(DeviceSession, KeepAliveFollowsItsPeriod) {
  Fixture f;
  pd::DeviceSession s = f.session(pd::SessionOptions{.stall_timeout_ns = 0});
  ASSERT_TRUE(s.start(0));
  CollectingSink sink;
  const std::size_t before = f.script->count('S');
  s.pump(999 * kMs, 0, sink);
  EXPECT_EQ(f.script->count('S'), before) << "not due before 1000 ms";
  s.pump(1000 * kMs, 0, sink);
  EXPECT_EQ(f.script->count('S'), before + 1);
  EXPECT_EQ(f.script->calls[f.script->calls.size() - 2].bytes, (std::vector<std::uint8_t>{0x08, 0x01}));
  s.pump(1500 * kMs, 0, sink);
  EXPECT_EQ(f.script->count('S'), before + 1);
  // 3.7 s: the 2 s and 3 s deadlines were missed; one ping, next due at 4 s (no burst).
  s.pump(3700 * kMs, 0, sink);
  EXPECT_EQ(f.script->count('S'), before + 2);
  s.pump(3999 * kMs, 0, sink);
  EXPECT_EQ(f.script->count('S'), before + 2);
  s.pump(4000 * kMs, 0, sink);
  EXPECT_EQ(s.stats().keepalives, 3u);
}

TEST(DeviceSession, FailedKeepAliveIsCountedNotFatal) {
  Fixture f;
  pd::DeviceSession s = f.session(pd::SessionOptions{.stall_timeout_ns = 0});
  ASSERT_TRUE(s.start(0));
  f.script->feature_stalls[0x08] = 100;
  CollectingSink sink;
  EXPECT_EQ(s.pump(1000 * kMs, 0, sink), pd::SessionState::running);
  EXPECT_EQ(s.stats().keepalive_failures, 1u);
  EXPECT_EQ(s.stats().keepalives, 0u);
}

TEST(DeviceSession, UnplugWhileStreamingMarksDisconnected) {
  Fixture f;
  pd::DeviceSession s = f.session();
  ASSERT_TRUE(s.start(0));
  f.script->disconnected = true;
  CollectingSink sink;
  EXPECT_EQ(s.pump(kMs, 0, sink), pd::SessionState::disconnected);
  EXPECT_EQ(s.reason(), "Test IMU (/dev/hidraw9): unplugged");
  EXPECT_EQ(s.pump(2 * kMs, 0, sink), pd::SessionState::disconnected) << "stays disconnected";
}

TEST(DeviceSession, SilentStreamFailsAfterStallTimeout) {
  Fixture f;
  pd::DeviceSession s = f.session(pd::SessionOptions{.stall_timeout_ns = 500 * kMs});
  ASSERT_TRUE(s.start(0));
  CollectingSink sink;
  f.script->inputs.push_back(pt::test_report(1, 0, 0, 0));
  EXPECT_EQ(s.pump(100 * kMs, 0, sink), pd::SessionState::running);
  EXPECT_EQ(s.pump(600 * kMs, 0, sink), pd::SessionState::running) << "500 ms since the last report";
  EXPECT_EQ(s.pump(601 * kMs, 0, sink), pd::SessionState::failed);
  EXPECT_EQ(s.reason(), "Test IMU (/dev/hidraw9): no reports for 0.5 s (stream stalled)");
}

TEST(DeviceSession, RepeatedReadErrorsFailTheSession) {
  Fixture f;
  pd::DeviceSession s = f.session(pd::SessionOptions{.max_consecutive_io_errors = 3});
  ASSERT_TRUE(s.start(0));
  f.script->read_errors = 2;
  f.script->inputs.push_back(pt::test_report(1, 0, 0, 0));
  CollectingSink sink;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.pump(i * kMs, 0, sink), pd::SessionState::running);
  EXPECT_EQ(s.stats().io_errors, 2u);
  f.script->read_errors = 3;  // the good report reset the count; three more in a row fail it
  s.pump(4 * kMs, 0, sink);
  s.pump(5 * kMs, 0, sink);
  EXPECT_EQ(s.pump(6 * kMs, 0, sink), pd::SessionState::failed);
  EXPECT_NE(s.reason().find("3 read errors in a row: read: Input/output glitch"), std::string::npos) << s.reason();
}

// The real DualShock 4 USB start-up (Sony's protocol table and parser) against the real
// calibration feature report from ../shared/data: the session must reach running with
// the kernel-exact calibration accepted, even when the first 0x02 read stalls.
TEST(DeviceSession, RealDs4UsbStartupWithRealCalibrationBlob) {
  const std::string dir = std::string(PROPRIO_SHARED_DIR) + "/data/hid/sony-dualshock4";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "SKIPPED LOUDLY: " << dir << " is missing; no real DS4 blob";
  ASSERT_NE(pd::find_protocol("ds4-usb"), nullptr) << "no ds4-usb protocol built in";
  pd::HexFile calib, fw;
  std::string error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/feature-0x02-calibration-usb.hex", calib, error)) << error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/feature-0xa3-firmware.hex", fw, error)) << error;
  ASSERT_FALSE(calib.reports.empty());
  ASSERT_FALSE(fw.reports.empty());

  auto script = std::make_shared<pt::TransportScript>();
  script->feature_replies[0x02] = calib.reports[0].bytes;
  script->feature_replies[0xa3] = fw.reports[0].bytes;
  script->feature_stalls[0x02] = 1;
  pd::DeviceIdentity id;
  id.name = "ds4-usb";
  id.product = "Sony DualShock 4";
  id.path = "/dev/hidraw9";
  pd::SessionDeps deps;
  deps.sleep_ms = [](std::uint32_t) {};
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(script, id), deps);
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(s.stats().step_retries, 1u);
  EXPECT_EQ(script->count('G'), 3u);

  // A truncated calibration reply (the device answered 5 of 37 bytes) must be refused,
  // and the session must say so instead of streaming on a half-read calibration.
  script->feature_replies[0x02] = {calib.reports[0].bytes.begin(), calib.reports[0].bytes.begin() + 5};
  pd::DeviceSession s2(std::make_unique<pt::ScriptedTransport>(script, id), deps);
  EXPECT_FALSE(s2.start(0));
  EXPECT_NE(s2.reason().find("cannot build the 'ds4-usb' decoder"), std::string::npos) << s2.reason();
}

// The real wired Index controller start-up (Valve's protocol table and parser): the config
// arrives as 30 feature-0x11 chunks captured from the device, which the session must keep
// reading until the zero-length chunk; then real IMU reports from the same capture must
// decode to about 1 g at rest.
TEST(DeviceSession, RealIndexControllerConfigChunksAndImuStream) {
  const std::string dir = std::string(PROPRIO_SHARED_DIR) + "/data/hid/valve-index";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "SKIPPED LOUDLY: " << dir << " is missing; no real Index capture";
  ASSERT_NE(pd::find_protocol("index-controller"), nullptr) << "no index-controller protocol";
  pd::HexFile chunks, imu;
  std::string error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/index-controller-wired-28de-2300-config-0x11-chunks.hex", chunks, error)) << error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/index-controller-wired-28de-2300-ep81-report-0x20-imu.hex", imu, error)) << error;
  ASSERT_EQ(chunks.reports.size(), 30u);

  auto script = std::make_shared<pt::TransportScript>();
  for (const auto& c : chunks.reports) script->feature_sequences[0x11].push_back(c.bytes);
  script->feature_replies[0x10] = {0x10, 0x0c, 0x1f};  // the 0x10 reply seen in the Index HMD capture
  // Range report: not in this capture; composed with MPU-6500 codes for +-2000 dps / +-8 g,
  // the codes the Watchman-connected Index controller answered (01 03 02).
  script->feature_replies[0x01] = {0x01, 0x03, 0x02};
  for (const auto& r : imu.reports) script->inputs.push_back(r.bytes);

  pd::DeviceIdentity id;
  id.name = "index-controller";
  id.product = "Valve Index controller (cable)";
  id.path = "/dev/hidraw9";
  pd::SessionDeps deps;
  deps.sleep_ms = [](std::uint32_t) {};
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(script, id), deps);
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(script->feature_sequences[0x11].size(), 0u) << "every chunk up to the zero-length one was read";

  struct GravitySink final : pd::SampleSink {
    std::vector<float> norms;
    void on_report(const pd::DeviceIdentity&, const pd::ParsedReport& r, std::int64_t) noexcept override {
      for (std::size_t i = 0; i < r.count; ++i) {
        const glm::vec3 a = r.samples[i].acc_mps2;
        norms.push_back(std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z));
      }
    }
  } sink;
  for (std::size_t i = 0; i < imu.reports.size(); ++i) s.pump(static_cast<std::int64_t>(i) * 4 * kMs, 0, sink);
  EXPECT_EQ(s.stats().reports, imu.reports.size());
  ASSERT_GT(sink.norms.size(), imu.reports.size()) << "ring slots: more unique samples than reports";
  std::sort(sink.norms.begin(), sink.norms.end());
  const float median = sink.norms[sink.norms.size() / 2];
  EXPECT_NEAR(median, 9.81f, 0.5f) << "resting controller reads about 1 g";
}

TEST(DeviceSession, ChunkedReadWithoutEndIsCutOff) {
  ASSERT_NE(pd::find_protocol("index-controller"), nullptr) << "no index-controller protocol";
  auto script = std::make_shared<pt::TransportScript>();
  script->feature_replies[0x01] = {0x01, 0x03, 0x02};
  script->feature_replies[0x10] = {0x10, 0x0c, 0x1f};
  script->feature_replies[0x11] = {0x11, 0x02, 0x78, 0x9c};  // never a zero-length chunk
  pd::DeviceIdentity id;
  id.name = "index-controller";
  id.product = "Valve Index controller (cable)";
  id.path = "/dev/hidraw9";
  pd::SessionDeps deps;
  deps.sleep_ms = [](std::uint32_t) {};
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(script, id), deps);
  EXPECT_FALSE(s.start(0));
  EXPECT_NE(s.reason().find("did not end after 1024 replies"), std::string::npos) << s.reason();
  EXPECT_EQ(script->count('G'), 1024u + 2u);
}

// The real Joy-Con (L) start-up (Nintendo's protocol table and parser): the device answers
// each subcommand with an input report 0x21, the SPI read of 0x6020 carrying its factory
// IMU calibration. The session must hear those replies during its waits and hand them to
// the parser, so the stream decodes exactly as with that calibration given directly.
TEST(DeviceSession, RealJoyConSubcommandRepliesReachTheParser) {
  const std::string dir = std::string(PROPRIO_SHARED_DIR) + "/data/hid/nintendo-joycon";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "SKIPPED LOUDLY: " << dir << " is missing; no real Joy-Con capture";
  ASSERT_NE(pd::find_protocol("joycon-left"), nullptr) << "no joycon-left protocol";
  pd::HexFile replies, imu;
  std::string error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/left-uart-input-0x21-subcommand-replies.hex", replies, error)) << error;
  ASSERT_TRUE(pd::read_hex_file(dir + "/left-uart-input-0x30-imu.hex", imu, error)) << error;
  ASSERT_GE(imu.reports.size(), 20u);

  auto script = std::make_shared<pt::TransportScript>();
  script->inputs.push_back(imu.reports[0].bytes);  // a stream report before the replies: dropped
  for (const auto& r : replies.reports) script->inputs.push_back(r.bytes);
  pd::DeviceIdentity id;
  id.name = "joycon-left";
  id.product = "Nintendo Joy-Con (L)";
  id.path = "/dev/hidraw9";
  pd::SessionDeps deps;
  deps.sleep_ms = [](std::uint32_t) {};
  auto clock = std::make_shared<std::int64_t>(0);
  deps.now_ns = [clock] { return *clock += kMs; };  // 1 ms per look at the clock
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(script, id), deps);
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(script->count('W'), 4u) << "four subcommands";
  EXPECT_TRUE(script->inputs.empty()) << "every reply was read during start-up";

  // Reference: the parser built from the SPI reply alone (the 0x21 reply reading 0x6020).
  pd::ParserConfig ref_config;
  for (const auto& r : replies.reports) {
    if (r.bytes.size() > 18 && r.bytes[14] == 0x10 && r.bytes[15] == 0x20 && r.bytes[16] == 0x60) {
      ref_config.feature_reports.push_back(r.bytes);
    }
  }
  ASSERT_EQ(ref_config.feature_reports.size(), 1u);
  auto reference = pd::make_parser("joycon-left", ref_config, error);
  auto nominal = pd::make_parser("joycon-left", {}, error);
  ASSERT_TRUE(reference && nominal) << error;

  struct Collect final : pd::SampleSink {
    std::vector<pd::ImuSample> samples;
    void on_report(const pd::DeviceIdentity&, const pd::ParsedReport& r, std::int64_t) noexcept override {
      samples.insert(samples.end(), r.samples.begin(), r.samples.begin() + static_cast<std::ptrdiff_t>(r.count));
    }
  } sink;
  std::vector<pd::ImuSample> expected, uncalibrated;
  for (std::size_t i = 1; i < 21; ++i) {
    script->inputs.push_back(imu.reports[i].bytes);
    s.pump(static_cast<std::int64_t>(i) * 15 * kMs, 0, sink);
    pd::ParsedReport a, b;
    ASSERT_EQ(reference->parse(imu.reports[i].bytes, a), pd::ParseError::none);
    ASSERT_EQ(nominal->parse(imu.reports[i].bytes, b), pd::ParseError::none);
    expected.insert(expected.end(), a.samples.begin(), a.samples.begin() + static_cast<std::ptrdiff_t>(a.count));
    uncalibrated.insert(uncalibrated.end(), b.samples.begin(), b.samples.begin() + static_cast<std::ptrdiff_t>(b.count));
  }
  ASSERT_EQ(sink.samples.size(), expected.size());
  ASSERT_FALSE(expected.empty());
  bool differs_from_nominal = false;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(sink.samples[i].acc_mps2.x, expected[i].acc_mps2.x, 1e-6f) << i;
    EXPECT_NEAR(sink.samples[i].gyr_radps.y, expected[i].gyr_radps.y, 1e-6f) << i;
    differs_from_nominal |= std::abs(expected[i].acc_mps2.x - uncalibrated[i].acc_mps2.x) > 1e-3f;
  }
  EXPECT_TRUE(differs_from_nominal) << "the factory calibration must change the numbers (origin -186 on x)";
}
