// FakeHidTransport and FakeRig: pacing, feature replies, hotplug, failures, tracking.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "proprio/drivers/fake/fake_rig.hpp"
#include "proprio/drivers/fake/scenarios.hpp"
#include "proprio_test/worst.hpp"

using namespace proprio::drivers;
using namespace proprio::drivers::fake;

namespace {

std::vector<FakeReport> reports(int n, std::int64_t period_ns) {
  std::vector<FakeReport> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    v[static_cast<std::size_t>(i)].t_ns = i * period_ns;
    v[static_cast<std::size_t>(i)].size = 4;
    v[static_cast<std::size_t>(i)].bytes = {0x20, static_cast<std::uint8_t>(i), 0xAB, 0xCD};
  }
  return v;
}

DeviceIdentity fake_id() {
  DeviceIdentity id;
  id.name = "index-hmd";
  id.path = "fake:test";
  return id;
}

}  // namespace

TEST(FakeTransport, ServesReportsInOrderThenTimesOut) {
  FakeHidTransport t(fake_id(), std::make_unique<ListReportSource>(reports(3, 1'000'000)));
  std::array<std::uint8_t, 64> buf{};
  for (std::uint8_t i = 0; i < 3; ++i) {
    const IoResult r = t.read_input(buf, 0);
    ASSERT_EQ(r.status, IoStatus::ok);
    EXPECT_EQ(r.bytes, 4u);
    EXPECT_EQ(buf[1], i);
  }
  EXPECT_EQ(t.read_input(buf, 0).status, IoStatus::timeout);
  EXPECT_NE(std::string(t.last_error()).find("ended"), std::string::npos);
  // A short buffer gets the report truncated, as hidraw does.
  FakeHidTransport u(fake_id(), std::make_unique<ListReportSource>(reports(1, 0)));
  std::array<std::uint8_t, 2> small{};
  EXPECT_EQ(u.read_input(small, 0).bytes, 2u);
}

TEST(FakeTransport, RealTimePacingFollowsReportTimesScaledBySpeed) {
  // 11 reports 20 ms apart = 200 ms of device time, played at 2x: report i is due 10 i ms
  // after the first read. Never early: a blocking read returns report i no sooner than that.
  FakeHidTransport t(fake_id(), std::make_unique<ListReportSource>(reports(11, 20'000'000)),
                     {Pacing::real_time, 2.0});
  std::array<std::uint8_t, 64> buf{};
  const auto start = std::chrono::steady_clock::now();
  for (int got = 0; got < 11;) {
    const IoResult r = t.read_input(buf, 1000);
    if (r.status == IoStatus::timeout) continue;
    ASSERT_EQ(r.status, IoStatus::ok) << t.last_error();
    EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(10 * got)) << "report " << got;
    ++got;
  }
  // Scaled, not 1x: once 150 ms have passed (a sleep never returns early), every report of
  // the 100 ms the clip takes at 2x is due, so none has to be waited for. At 1x the last one
  // would still be 50 ms away.
  FakeHidTransport u(fake_id(), std::make_unique<ListReportSource>(reports(11, 20'000'000)),
                     {Pacing::real_time, 2.0});
  ASSERT_EQ(u.read_input(buf, 0).status, IoStatus::ok);  // the first is due at once
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  for (int i = 1; i < 11; ++i) EXPECT_EQ(u.read_input(buf, 0).status, IoStatus::ok) << "report " << i;
}

TEST(FakeTransport, FeatureRepliesAreServedInSequenceAndRestartOnReplug) {
  FakeHidTransport t(fake_id(), nullptr);
  t.set_feature_replies(0x11, {{0x11, 2, 0xAA, 0xBB}, {0x11, 0}});
  std::array<std::uint8_t, 64> buf{};
  buf[0] = 0x11;
  ASSERT_EQ(t.get_feature(buf).status, IoStatus::ok);
  EXPECT_EQ(buf[1], 2);
  ASSERT_EQ(t.get_feature(buf).status, IoStatus::ok);
  EXPECT_EQ(buf[1], 0);
  ASSERT_EQ(t.get_feature(buf).bytes, 2u);  // the last reply repeats
  buf[0] = 0x42;
  EXPECT_EQ(t.get_feature(buf).status, IoStatus::error);
  EXPECT_NE(std::string(t.last_error()).find("0x42"), std::string::npos) << t.last_error();
  t.unplug();
  t.replug();
  buf[0] = 0x11;
  ASSERT_EQ(t.get_feature(buf).status, IoStatus::ok);
  EXPECT_EQ(buf[1], 2);
}

TEST(FakeTransport, RecordsWhatTheHostSends) {
  FakeHidTransport t(fake_id(), nullptr);
  const std::array<std::uint8_t, 5> enable{0x04, 0, 0, 0, 0};
  const std::array<std::uint8_t, 3> led{0x06, 1, 2};
  EXPECT_EQ(t.send_feature(enable).status, IoStatus::ok);
  EXPECT_EQ(t.write_output(led).status, IoStatus::ok);
  ASSERT_EQ(t.sent_features().size(), 1u);
  EXPECT_EQ(t.sent_features()[0][0], 0x04);
  ASSERT_EQ(t.written_outputs().size(), 1u);
  EXPECT_EQ(t.written_outputs()[0][2], 2);
}

TEST(FakeTransport, UnpluggedDeviceReportsDisconnectedEvenToABlockedReader) {
  FakeHidTransport t(fake_id(), std::make_unique<ListReportSource>(reports(2, 100'000'000'000)),
                     {Pacing::real_time, 1.0});
  std::array<std::uint8_t, 64> buf{};
  ASSERT_EQ(t.read_input(buf, 0).status, IoStatus::ok);  // the first report is due at once
  // The pause only makes it likely that the reader is asleep when the unplug comes; an
  // unplug before the read ends it the same way.
  std::thread unplugger([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    t.unplug();
  });
  const auto start = std::chrono::steady_clock::now();
  const IoResult r = t.read_input(buf, 60'000);  // the next report is 100 s away, the timeout 60 s
  unplugger.join();
  EXPECT_EQ(r.status, IoStatus::disconnected);
  // Woken by the unplug, not by the timeout: a reader left to sleep would take the full minute.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_EQ(t.get_feature(buf).status, IoStatus::disconnected);
  EXPECT_EQ(t.send_feature(buf).status, IoStatus::disconnected);
  EXPECT_FALSE(t.plugged());
  t.replug();
  EXPECT_TRUE(t.plugged());
  EXPECT_EQ(t.read_input(buf, 0).status, IoStatus::ok);  // pacing restarts: due at once
  EXPECT_EQ(buf[1], 1);
}

TEST(FakeTransport, ADeviceThatFailsToStart) {
  FakeHidTransport t(fake_id(), nullptr);
  t.set_fail_requests(true);
  const std::array<std::uint8_t, 5> enable{0x04, 0, 0, 0, 0};
  EXPECT_EQ(t.send_feature(enable).status, IoStatus::error);
  EXPECT_NE(std::string(t.last_error()).find("refuses"), std::string::npos);
}

TEST(FakeRig, DevicesIdentitiesAndConfigs) {
  std::string error;
  FakeRig rig(make_scenario("idle", 1.75f, error), {});
  ASSERT_NE(rig.device(DeviceRole::head), nullptr);
  EXPECT_EQ(rig.device(DeviceRole::head)->identity.name, "index-hmd");
  EXPECT_EQ(rig.device(DeviceRole::right_hand)->identity.name, "index-controller");
  EXPECT_EQ(rig.device(DeviceRole::left_hand)->identity.name, "psmove-zcm1");
  EXPECT_TRUE(rig.device(DeviceRole::left_hand)->capabilities.has_magnetometer);
  EXPECT_EQ(rig.device(DeviceRole::tracker), nullptr);
  EXPECT_EQ(rig.open(DeviceRole::tracker), nullptr);
  // Range report codes: HMD +-4 g (code 1), controller +-8 g (code 2), both +-2000 deg/s (3).
  EXPECT_EQ(rig.device(DeviceRole::head)->parser_config.feature_reports[0][1], 3);
  EXPECT_EQ(rig.device(DeviceRole::head)->parser_config.feature_reports[0][2], 1);
  EXPECT_EQ(rig.device(DeviceRole::right_hand)->parser_config.feature_reports[0][2], 2);
  FakeRigOptions two_index;
  two_index.left_psmove = false;
  FakeRig rig2(make_scenario("idle", 1.75f, error), two_index);
  EXPECT_EQ(rig2.device(DeviceRole::left_hand)->identity.name, "index-controller");
}

TEST(FakeRig, SameSeedSameBytesAcrossRigs) {
  std::string error;
  FakeRigOptions o;
  o.speed = 0.0;
  o.seed = 5;
  FakeRig a(make_scenario("walk", 1.8f, error), o), b(make_scenario("walk", 1.8f, error), o);
  for (DeviceRole role : {DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand}) {
    auto ta = a.open(role), tb = b.open(role);
    std::array<std::uint8_t, 64> ba{}, bb{};
    for (int k = 0; k < 500; ++k) {
      const IoResult ra = ta->read_input(ba, 0);
      const IoResult rb = tb->read_input(bb, 0);
      ASSERT_EQ(ra.status, IoStatus::ok);
      ASSERT_EQ(ra.bytes, rb.bytes);
      ASSERT_EQ(ba, bb) << "report " << k;
    }
  }
}

TEST(FakeRig, TrackingChannelIsTheTruthPlusSmallNoise) {
  std::string error;
  FakeRigOptions o;
  o.seed = 9;
  FakeRig rig(make_scenario("demo", 1.75f, error), o);
  std::array<TrackedPose, 3> poses;
  double worst_mm = 0.0;
  double sum_mm = 0.0;
  int n = 0;
  for (std::uint64_t k = 0; k < 900; ++k) {  // 10 s at 90 Hz
    ASSERT_TRUE(rig.tracking(k, poses));
    BodyTruth truth;
    ASSERT_TRUE(rig.motion().sample(poses[0].t_ns, truth));
    EXPECT_EQ(poses[0].role, DeviceRole::head);
    EXPECT_EQ(poses[2].role, DeviceRole::right_hand);
    const double e = 1000.0 * glm::length(poses[0].T_world_device.position_m - truth.T_world_head.position_m);
    worst_mm = proprio::test::WorseOf(worst_mm, e);
    sum_mm += e;
    ++n;
  }
  EXPECT_EQ(poses[1].t_ns, poses[0].t_ns);
  // Reproducible per tick, whatever was asked before.
  std::array<TrackedPose, 3> again;
  ASSERT_TRUE(rig.tracking(899, again));
  EXPECT_EQ(again[0].T_world_device.position_m, poses[0].T_world_device.position_m);
  ASSERT_TRUE(rig.tracking(3, again));
  EXPECT_NE(again[0].T_world_device.position_m, poses[0].T_world_device.position_m);
  EXPECT_GT(sum_mm / n, 0.2);  // noisy...
  EXPECT_LT(worst_mm, 5.0);    // ...but small (0.5 mm sigma per axis)
}

#include "proprio/drivers/protocol.hpp"

// Every fake device answers the real start-up sequence of its device table entry (the
// steps the session plays on hardware): each SET succeeds, each GET gets a reply with its id.
TEST(FakeRig, AnswersTheRealStartupSequences) {
  std::string error;
  FakeRig rig(make_scenario("idle", 1.75f, error), {});
  for (DeviceRole role : {DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand}) {
    auto t = rig.open(role);
    const DeviceProtocol* p = find_protocol(t->identity().name);
    ASSERT_NE(p, nullptr) << "no start-up table for " << t->identity().name;
    ASSERT_FALSE(p->startup.empty());
    for (const ControlStep& step : p->startup) {
      std::vector<std::uint8_t> buf(step.bytes.begin(), step.bytes.end());
      IoResult r{};
      switch (step.kind) {
        case ControlKind::send_feature: r = t->send_feature(buf); break;
        case ControlKind::write_output: r = t->write_output(buf); break;
        case ControlKind::get_feature: r = t->get_feature(buf); break;
        case ControlKind::wait_ms: continue;
      }
      ASSERT_EQ(r.status, IoStatus::ok) << t->identity().name << ": " << step.why << ": " << t->last_error();
      if (step.kind == ControlKind::get_feature) {
        EXPECT_EQ(buf[0], step.bytes[0]) << step.why;
      }
    }
    if (t->identity().vid == 0x28de) {  // Valve: the enable command was recorded
      ASSERT_FALSE(t->sent_features().empty());
      EXPECT_EQ(t->sent_features().front()[0], 0x04);
    }
  }
}
