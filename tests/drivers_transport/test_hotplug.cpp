// HotplugManager through the scripted transport: add, remove, re-add (same slot/role),
// duplicate events, a device that fails to start (backoff), flapping, unsupported nodes.
#include <gtest/gtest.h>

#include <map>

#include "proprio/drivers/hotplug.hpp"
#include "scripted_transport.hpp"
#include "test_parser_stub.hpp"

namespace pd = proprio::drivers;
namespace pt = proprio::test;

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct NullSink final : pd::SampleSink {
  std::size_t samples = 0;
  void on_report(const pd::DeviceIdentity&, const pd::ParsedReport& r, std::int64_t) noexcept override {
    samples += r.count;
  }
};

// A bench of fake devices keyed by serial; the factory opens whichever is asked for.
struct Bench {
  std::map<std::string, std::shared_ptr<pt::TransportScript>> devices;
  std::vector<std::string> log;
  int opens = 0;
  bool refuse_open = false;
  pt::TestDeps test_deps;

  // One script per function: serial, plus "/ifN" when the identity has an interface.
  static std::string key_of(const pd::DeviceIdentity& id) {
    return id.interface_number < 0 ? id.serial : id.serial + "/if" + std::to_string(id.interface_number);
  }
  std::shared_ptr<pt::TransportScript> device(const std::string& key) {
    auto& s = devices[key];
    if (!s) {
      s = std::make_shared<pt::TransportScript>();
      s->feature_replies[0x10] = {0x10, 0x01};
    }
    return s;
  }

  pd::HotplugManager manager(pd::HotplugOptions options = {}) {
    auto factory = [this](const pd::DeviceIdentity& id, std::string& error) -> std::unique_ptr<pd::HidTransport> {
      ++opens;
      if (refuse_open) {
        error = "cannot open " + id.path + ": permission denied (see proprio devices)";
        return nullptr;
      }
      return std::make_unique<pt::ScriptedTransport>(device(key_of(id)), id);
    };
    pd::SessionOptions so;
    so.stall_timeout_ns = 0;
    return pd::HotplugManager(factory, test_deps.deps(), options, so,
                              [this](std::string_view line) { log.emplace_back(line); });
  }
};

pd::DeviceIdentity ident(const std::string& serial, const std::string& path) {
  pd::DeviceIdentity id;
  id.name = "test-imu";
  id.product = "Test IMU";
  id.serial = serial;
  id.path = path;
  id.role = pd::DeviceRole::head;
  return id;
}

}  // namespace

TEST(Hotplug, AddStartsASessionAndRemoveEndsIt) {
  Bench b;
  auto m = b.manager();
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  ASSERT_EQ(m.slots().size(), 1u);
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::running);
  EXPECT_EQ(slot.index, 0);
  EXPECT_EQ(m.running_count(), 1u);
  EXPECT_EQ(b.device("A")->count('S'), 1u) << "start-up ran";

  b.device("A")->inputs.push_back(pt::test_report(1, 0, 0, 981));
  NullSink sink;
  m.pump(kMs, 0, sink);
  EXPECT_EQ(sink.samples, 1u);

  m.remove_path("/dev/hidraw3", 2 * kMs);
  EXPECT_EQ(slot.state, pd::SlotState::absent);
  EXPECT_EQ(slot.session, nullptr);
  EXPECT_EQ(b.device("A")->destroyed, 1) << "the transport is closed on remove";
  EXPECT_EQ(m.running_count(), 0u);
  m.remove_path("/dev/hidraw3", 3 * kMs);  // a second remove is harmless
  EXPECT_EQ(slot.removals_ns.size(), 1u);
}

TEST(Hotplug, ReplugOnAnotherNodeKeepsSlotAndRole) {
  Bench b;
  auto m = b.manager();
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  m.add(ident("B", "/dev/hidraw4"), "key-B", 0);
  ASSERT_TRUE(m.assign_role(0, pd::DeviceRole::left_hand));
  m.remove_path("/dev/hidraw3", kMs);
  m.add(ident("A", "/dev/hidraw7"), "key-A", 2 * kMs);
  ASSERT_EQ(m.slots().size(), 2u) << "no new slot for a known device";
  const pd::DeviceSlot* a = m.find_slot("key-A");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->index, 0);
  EXPECT_EQ(a->state, pd::SlotState::running);
  EXPECT_EQ(a->identity.path, "/dev/hidraw7");
  EXPECT_EQ(a->role, pd::DeviceRole::left_hand) << "role survives the replug";
  EXPECT_EQ(a->session->identity().role, pd::DeviceRole::left_hand);
  EXPECT_EQ(a->connects, 2u);
  EXPECT_EQ(m.find_slot("key-B")->index, 1);
  EXPECT_FALSE(m.assign_role(9, pd::DeviceRole::head));
}

TEST(Hotplug, DuplicateAddDoesNotReopen) {
  Bench b;
  auto m = b.manager();
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  m.add(ident("A", "/dev/hidraw3"), "key-A", kMs);
  EXPECT_EQ(b.opens, 1);
  // A re-add under a new node while the old session still runs (missed remove): replaced.
  m.add(ident("A", "/dev/hidraw5"), "key-A", 2 * kMs);
  EXPECT_EQ(b.opens, 2);
  EXPECT_EQ(b.device("A")->destroyed, 1);
  EXPECT_EQ(m.slots()[0]->identity.path, "/dev/hidraw5");
}

TEST(Hotplug, DeviceThatFailsToStartIsRetriedWithBackoff) {
  Bench b;
  b.device("A")->feature_stalls[0x10] = 1'000'000;  // never answers its calibration read
  pd::HotplugOptions o;
  o.backoff_initial_ns = 500 * kMs;
  o.backoff_max_ns = 2000 * kMs;
  auto m = b.manager(o);
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::waiting);
  EXPECT_EQ(slot.failed_attempts, 1);
  EXPECT_EQ(slot.next_attempt_ns, 500 * kMs);
  EXPECT_NE(slot.last_error.find("'read calibration (feature 0x10)' failed after 3 tries"), std::string::npos)
      << slot.last_error;
  ASSERT_FALSE(b.log.empty());
  EXPECT_NE(b.log.back().find("retrying in 0.5 s"), std::string::npos) << b.log.back();

  m.tick(499 * kMs);
  EXPECT_EQ(b.opens, 1) << "not before the backoff";
  m.tick(500 * kMs);
  EXPECT_EQ(b.opens, 2);
  EXPECT_EQ(slot.next_attempt_ns, 1500 * kMs) << "second failure waits 1 s";
  m.tick(1500 * kMs);
  EXPECT_EQ(slot.next_attempt_ns, 3500 * kMs) << "third waits 2 s";
  m.tick(3500 * kMs);
  EXPECT_EQ(slot.next_attempt_ns, 5500 * kMs) << "capped at backoff_max";

  b.device("A")->feature_stalls[0x10] = 0;  // the device comes good
  m.tick(5500 * kMs);
  EXPECT_EQ(slot.state, pd::SlotState::running);
  EXPECT_EQ(slot.failed_attempts, 0);
  EXPECT_TRUE(slot.last_error.empty());
}

TEST(Hotplug, OpenFailureIsReportedAndRetried) {
  Bench b;
  b.refuse_open = true;
  auto m = b.manager();
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::waiting);
  EXPECT_EQ(slot.last_error, "slot 0 (Test IMU, /dev/hidraw3): cannot open /dev/hidraw3: permission denied (see proprio devices)");
  b.refuse_open = false;
  m.tick(slot.next_attempt_ns);
  EXPECT_EQ(slot.state, pd::SlotState::running);
}

TEST(Hotplug, UnplugSeenByTheReaderBeforeUdevRetriesThenRemoveWins) {
  Bench b;
  auto m = b.manager();
  m.add(ident("A", "/dev/hidraw3"), "key-A", 0);
  b.device("A")->disconnected = true;
  NullSink sink;
  m.pump(kMs, 0, sink);
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::waiting);
  EXPECT_EQ(slot.last_error, "Test IMU (/dev/hidraw3): unplugged");
  m.remove_path("/dev/hidraw3", 2 * kMs);
  EXPECT_EQ(slot.state, pd::SlotState::absent);
  m.tick(10'000 * kMs);
  EXPECT_EQ(b.opens, 1) << "an absent device is not reopened by tick";
}

TEST(Hotplug, FlappingDeviceIsHeldBack) {
  Bench b;
  pd::HotplugOptions o;
  o.flap_window_ns = 10'000 * kMs;
  o.flap_removals = 3;
  o.flap_hold_ns = 5'000 * kMs;
  auto m = b.manager(o);
  std::int64_t t = 0;
  for (int i = 0; i < 3; ++i) {
    m.add(ident("A", "/dev/hidraw3"), "key-A", t);
    EXPECT_EQ(m.slots()[0]->state, pd::SlotState::running) << "plug " << i;
    t += 100 * kMs;
    m.remove_path("/dev/hidraw3", t);
    t += 100 * kMs;
  }
  m.add(ident("A", "/dev/hidraw3"), "key-A", t);  // fourth plug within 10 s
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::waiting);
  EXPECT_EQ(slot.next_attempt_ns, t + 5'000 * kMs);
  EXPECT_EQ(b.opens, 3);
  EXPECT_NE(b.log.back().find("is flapping: unplugged 3 times in 10.0 s"), std::string::npos) << b.log.back();
  m.tick(t + 4'999 * kMs);
  EXPECT_EQ(b.opens, 3);
  m.tick(t + 5'000 * kMs);
  EXPECT_EQ(slot.state, pd::SlotState::running);

  // Once the removals age out of the window, a replug opens at once again.
  m.remove_path("/dev/hidraw3", t + 6'000 * kMs);
  m.add(ident("A", "/dev/hidraw3"), "key-A", t + 20'000 * kMs);
  EXPECT_EQ(slot.state, pd::SlotState::running);
}

TEST(Hotplug, UdevEventsAreClassifiedAgainstTheTable) {
  Bench b;
  auto m = b.manager();
  pd::HotplugEvent ev;
  ev.info.devnode = "/dev/hidraw1";
  ev.info.vid = 0x046d;  // a mouse receiver: ignored
  ev.info.pid = 0xc52b;
  m.handle(ev, 0);
  ev.info.devnode = "/dev/hidraw2";
  ev.info.vid = 0x28de;  // a Lighthouse device we cannot name: recognised, no decoder: ignored
  ev.info.pid = 0x2300;
  ev.info.interface_number = 0;
  ev.info.hid_name = "Valve Software Something New";
  m.handle(ev, 0);
  ev.info.interface_number = -1;
  ev.info.hid_name.clear();
  EXPECT_TRUE(m.slots().empty());
  EXPECT_EQ(b.opens, 0);

  // A supported device gets a session named after its parser; the scripted transport
  // uses the test protocol, so only the identity plumbing is checked here.
  ev.info.devnode = "/dev/hidraw3";
  ev.info.bus = pd::Bus::bluetooth;
  ev.info.vid = 0x057e;
  ev.info.pid = 0x2007;
  ev.info.serial = "98:b6:e9:00:00:01";
  m.handle(ev, 0);
  ASSERT_EQ(m.slots().size(), 1u);
  EXPECT_EQ(m.slots()[0]->identity.name, "joycon-right");
  EXPECT_EQ(m.slots()[0]->role, pd::DeviceRole::right_hand);
  EXPECT_EQ(m.slots()[0]->key, "057e:2007/98:b6:e9:00:00:01");
  pd::HotplugEvent rm;
  rm.action = pd::HotplugEvent::Action::remove;
  rm.info.devnode = "/dev/hidraw3";
  m.handle(rm, kMs);
  EXPECT_EQ(m.slots()[0]->state, pd::SlotState::absent);
}

namespace {
pd::HotplugEvent psvr_event(int interface_number, const std::string& node) {
  pd::HotplugEvent ev;
  ev.info.devnode = node;
  ev.info.vid = 0x054c;
  ev.info.pid = 0x09af;
  ev.info.interface_number = interface_number;
  ev.info.hid_phys = "usb-0000:00:14.0-4/input" + std::to_string(interface_number);
  ev.info.serial = "PSVR-1";
  return ev;
}
}  // namespace

TEST(Hotplug, ControlInterfaceTakesTheRequestsAndMayArriveSecond) {
  Bench b;
  auto m = b.manager();
  m.handle(psvr_event(4, "/dev/hidraw4"), 0);  // sensor interface first
  ASSERT_EQ(m.slots().size(), 1u);
  const pd::DeviceSlot& slot = *m.slots()[0];
  EXPECT_EQ(slot.state, pd::SlotState::waiting);
  EXPECT_EQ(slot.failed_attempts, 0) << "waiting for a sibling is not a failure";
  EXPECT_NE(slot.last_error.find("waiting for its control interface 5"), std::string::npos) << slot.last_error;
  EXPECT_EQ(b.opens, 0);

  // Another PS VR's control interface (different USB path) must not be paired with it.
  pd::HotplugEvent other = psvr_event(5, "/dev/hidraw8");
  other.info.hid_phys = "usb-0000:00:14.0-9/input5";
  m.handle(other, kMs);
  EXPECT_EQ(slot.state, pd::SlotState::waiting);

  m.handle(psvr_event(5, "/dev/hidraw5"), 2 * kMs);
  // The test parser factory only knows "test-imu", so the start fails at the parser, after
  // every request went to the control interface and none to the sensor interface.
  const auto control = b.devices.at("PSVR-1/if5");
  const auto sensor = b.devices.at("PSVR-1/if4");
  EXPECT_EQ(control->count('S'), 1u);
  EXPECT_EQ(control->count('G'), 1u);
  EXPECT_EQ(control->count('W'), 1u);
  EXPECT_EQ(sensor->calls.size(), 0u);
  EXPECT_NE(slot.last_error.find("cannot build the 'psvr' decoder"), std::string::npos) << slot.last_error;
}

TEST(Hotplug, SiblingLookupUsesUsbPathOrBusAddress) {
  std::vector<pd::HidrawInfo> nodes;
  pd::HidrawInfo a = psvr_event(4, "/dev/hidraw4").info;
  pd::HidrawInfo b = psvr_event(5, "/dev/hidraw5").info;
  nodes.push_back(b);
  EXPECT_EQ(pd::find_sibling(nodes, a, 5), &nodes[0]);
  EXPECT_EQ(pd::find_sibling(nodes, a, 6), nullptr);
  nodes[0].hid_phys.clear();
  EXPECT_EQ(pd::find_sibling(nodes, a, 5), nullptr);
  a.usb_busnum = nodes[0].usb_busnum = 1;
  a.usb_devnum = nodes[0].usb_devnum = 7;
  EXPECT_EQ(pd::find_sibling(nodes, a, 5), &nodes[0]);
  nodes[0].pid = 0x05c4;
  EXPECT_EQ(pd::find_sibling(nodes, a, 5), nullptr);
}
