// The fake rig's three devices as "hardware" for the DeviceHub: each fake transport lives
// as long as the daemon (like a device on the desk) and every session the hotplug manager
// opens borrows it, so an unplug/replug continues the same report stream, and the start-up
// sequence is replayed on each open. unplug()/replug() behave like pulling the cable: the
// transport goes quiet at once and the hub gets the remove/add event udev would send. The
// rig's spare left-hand device (FakeRigOptions::spare_left), if any, starts unplugged: plug
// it in as "spare" with the left one out and the hub gives it the left hand.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "proprio/daemon/device_hub.hpp"
#include "proprio/drivers/fake/fake_rig.hpp"

namespace proprio::daemon {

class FakeDevices {
 public:
  explicit FakeDevices(const drivers::fake::FakeRig& rig);

  // What the hotplug manager opens: a borrowing transport for "fake:<role>" paths.
  [[nodiscard]] drivers::HotplugManager::TransportFactory factory();
  // The pipeline settings of a fake device (its IMU model).
  [[nodiscard]] DevicePipelineConfig pipeline_config(const drivers::DeviceIdentity& identity) const;
  // Posts the three devices to the hub (at start).
  void plug_all(DeviceHub& hub) const;

  // "head", "left", "right" or (with one) "spare". False with a one-line reason for another name.
  bool set_plugged(std::string_view device, bool plugged, DeviceHub& hub, std::string& error);

  [[nodiscard]] const drivers::DeviceIdentity& identity(std::size_t role) const;

 private:
  const drivers::fake::FakeRig& rig_;
  // head, left, right, then the spare (null without one).
  std::array<std::unique_ptr<drivers::fake::FakeHidTransport>, kRoleCount + 1> transports_;
};

}  // namespace proprio::daemon
