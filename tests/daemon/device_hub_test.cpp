// The device layer in-process, with the fake rig as "hardware": sessions opened by the
// hotplug manager through an injected transport factory, handed to the reader threads,
// revoked on unplug, reopened on replug; roles from the device table; the config filter.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/device_hub.hpp"
#include "proprio/daemon/fake_devices.hpp"
#include "proprio/drivers/fake/scenarios.hpp"
#include "proprio/shm.h"
#include "proprio_test/process.hpp"

namespace {

using namespace proprio;
using namespace proprio::daemon;

struct Rig {
  Rig() {
    std::string error;
    auto motion = drivers::fake::make_scenario("idle", 1.75f, error);
    drivers::fake::FakeRigOptions o;
    o.left_psmove = false;
    o.controller_rate_hz = 1000.0;
    rig = std::make_unique<drivers::fake::FakeRig>(std::move(motion), o);
    devices = std::make_unique<FakeDevices>(*rig);
  }
  DeviceHubOptions options() {
    DeviceHubOptions ho;
    ho.real_devices = false;
    ho.fake = true;
    ho.factory = devices->factory();
    FakeDevices* fd = devices.get();
    ho.pipeline_config = [fd](const drivers::DeviceIdentity& id) { return fd->pipeline_config(id); };
    return ho;
  }
  std::unique_ptr<drivers::fake::FakeRig> rig;
  std::unique_ptr<FakeDevices> devices;
};

// Deadlines only bound a failing test (a loaded machine may be slow, never wrong).
bool eventually(const std::function<bool()>& pred, double seconds) { return proprio::test::wait_until(pred, seconds); }

DeviceState state_of(const DeviceHub& hub, std::size_t role) {
  DeviceState s;
  hub.state(role).load(s);
  return s;
}

TEST(DeviceHub, FakeDevicesStreamThroughTheHotplugManagerIntoTheirRoles) {
  Rig rig;
  Doorbell bell;
  DeviceHub hub(rig.options(), bell);
  rig.devices->plug_all(hub);
  const std::uint32_t rung_before = bell.seq();
  const std::int64_t t_start = monotonic_now_ns();
  std::string warning;
  hub.start(warning);
  EXPECT_TRUE(warning.empty()) << warning;
  EXPECT_EQ(hub.running(), 3u) << "started before start() returns, so READY can follow";
  for (std::size_t role = 0; role < kRoleCount; ++role) {
    EXPECT_TRUE(eventually([&] { return state_of(hub, role).samples > 100; }, 20.0)) << "role " << role;
    const DeviceState s = state_of(hub, role);
    EXPECT_TRUE(s.status & PROPRIO_SHM_DEV_CONNECTED);
    EXPECT_TRUE(s.status & PROPRIO_SHM_DEV_FAKE);
    EXPECT_GT(s.report_read_ns, 0);
  }
  EXPECT_NE(bell.seq(), rung_before) << "readers ring the solver's doorbell";
  const auto ids = hub.identities();
  EXPECT_EQ(ids[0].name, "index-hmd");
  EXPECT_EQ(ids[1].path, "fake:left");
  EXPECT_EQ(ids[2].path, "fake:right");
  // Rates are measured over a second once reports flow; how fast is bench/'s business, so
  // only the unit is checked here: a 1 kHz device's rate in Hz, not per ms or per us.
  ASSERT_TRUE(eventually([&] {
    const auto d = hub.devices();
    return d.size() == 3 && d[2].rate_hz > 0.0 && d[2].reports > 500;
  }, 20.0));
  const auto devices = hub.devices();
  const std::int64_t t_read = monotonic_now_ns();
  EXPECT_EQ(devices[0].role, "head");
  EXPECT_EQ(devices[1].role, "left hand");
  EXPECT_EQ(devices[2].role, "right hand");
  EXPECT_EQ(devices[2].state, "running");
  EXPECT_GT(devices[2].rate_hz, 10.0) << "the 1 kHz fake controller";
  EXPECT_LT(devices[2].rate_hz, 10'000.0) << "the 1 kHz fake controller";
  // The fake paces its reports by their own time stamps and never sends one early, so the
  // count is bounded by the time since the start, however the machine schedules the reader.
  const double elapsed_s = static_cast<double>(t_read - t_start) * 1e-9;
  EXPECT_LE(static_cast<double>(devices[2].reports), 1000.0 * elapsed_s + 2.0) << elapsed_s << " s";
  hub.stop();
}

TEST(DeviceHub, UnplugMarksDisconnectedAtOnceAndReplugReusesTheSlotAndFilter) {
  Rig rig;
  Doorbell bell;
  DeviceHub hub(rig.options(), bell);
  rig.devices->plug_all(hub);
  std::string warning;
  hub.start(warning);
  ASSERT_TRUE(eventually([&] { return state_of(hub, 1).samples > 50; }, 20.0));
  std::string error;
  ASSERT_TRUE(rig.devices->set_plugged("left", false, hub, error)) << error;
  // (The 100 ms requirement is measured end to end through the ring: HotplugE2E.)
  EXPECT_TRUE(eventually([&] { return !(state_of(hub, 1).status & PROPRIO_SHM_DEV_CONNECTED); }, 20.0));
  ASSERT_TRUE(eventually([&] { return hub.devices()[1].state == "absent"; }, 20.0));
  const std::uint64_t samples = state_of(hub, 1).samples;
  ASSERT_TRUE(rig.devices->set_plugged("left", true, hub, error)) << error;
  ASSERT_TRUE(eventually([&] { return state_of(hub, 1).status & PROPRIO_SHM_DEV_CONNECTED; }, 20.0));
  ASSERT_TRUE(eventually([&] { return state_of(hub, 1).samples > samples + 50; }, 20.0))
      << "the same pipeline (filter) continues after a replug";
  const auto devices = hub.devices();
  ASSERT_EQ(devices.size(), 3u) << "a replugged device keeps its slot";
  EXPECT_EQ(devices[1].connects, 2u);
  EXPECT_EQ(devices[1].role, "left hand");
  EXPECT_TRUE(state_of(hub, 0).status & PROPRIO_SHM_DEV_CONNECTED) << "the others never noticed";
  EXPECT_FALSE(rig.devices->set_plugged("tail", false, hub, error));
  EXPECT_NE(error.find("head, left, right"), std::string::npos);
  hub.stop();
}

TEST(DeviceHub, ConfigFilterKeepsAnIgnoredDeviceOutOfItsRole) {
  Rig rig;
  Doorbell bell;
  DeviceHubOptions ho = rig.options();
  std::string error;
  ho.filter.ignore.push_back(*parse_device_selector("serial:" + rig.devices->identity(1).serial, error));
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  ho.log = [&](std::string_view line) {
    std::lock_guard lock(lines_mutex);
    lines.emplace_back(line);
  };
  DeviceHub hub(std::move(ho), bell);
  rig.devices->plug_all(hub);
  std::string warning;
  hub.start(warning);
  EXPECT_EQ(hub.running(), 2u);
  ASSERT_TRUE(eventually([&] { return state_of(hub, 2).samples > 10; }, 20.0));
  DeviceState left;
  EXPECT_FALSE(hub.state(1).load(left)) << "nothing ever streamed into the ignored device's role";
  hub.stop();
  std::lock_guard lock(lines_mutex);
  bool said = false;
  for (const auto& l : lines) said = said || l.find("excluded by [devices]") != std::string::npos;
  EXPECT_TRUE(said);
}

}  // namespace
