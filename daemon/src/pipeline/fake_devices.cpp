#include "proprio/daemon/fake_devices.hpp"

namespace proprio::daemon {

namespace {

using drivers::DeviceRole;
namespace fake = drivers::fake;

constexpr std::array<DeviceRole, kRoleCount> kRoles{DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand};
constexpr std::array<std::string_view, kRoleCount + 1> kNames{"head", "left", "right", "spare"};

// A session's view of a fake device it does not own.
class BorrowedTransport final : public drivers::HidTransport {
 public:
  explicit BorrowedTransport(fake::FakeHidTransport& t) : t_(t) {}
  drivers::IoResult read_input(std::span<std::uint8_t> b, int timeout_ms) noexcept override {
    return t_.read_input(b, timeout_ms);
  }
  drivers::IoResult get_feature(std::span<std::uint8_t> b) noexcept override { return t_.get_feature(b); }
  drivers::IoResult send_feature(std::span<const std::uint8_t> r) noexcept override { return t_.send_feature(r); }
  drivers::IoResult write_output(std::span<const std::uint8_t> r) noexcept override { return t_.write_output(r); }
  [[nodiscard]] const drivers::DeviceIdentity& identity() const noexcept override { return t_.identity(); }
  [[nodiscard]] const char* last_error() const noexcept override { return t_.last_error(); }

 private:
  fake::FakeHidTransport& t_;
};

}  // namespace

FakeDevices::FakeDevices(const fake::FakeRig& rig) : rig_(rig) {
  for (std::size_t i = 0; i < kRoleCount; ++i) transports_[i] = rig_.open(kRoles[i]);
  transports_[kRoleCount] = rig_.open_spare();
  if (transports_[kRoleCount]) transports_[kRoleCount]->unplug();  // on the desk, not plugged in
}

const drivers::DeviceIdentity& FakeDevices::identity(std::size_t role) const { return transports_[role]->identity(); }

drivers::HotplugManager::TransportFactory FakeDevices::factory() {
  return [this](const drivers::DeviceIdentity& id, std::string& error) -> std::unique_ptr<drivers::HidTransport> {
    for (auto& t : transports_) {
      if (!t || t->identity().path != id.path) continue;
      if (!t->plugged()) {
        error = id.path + ": fake device is unplugged";
        return nullptr;
      }
      t->replug();  // a new open replays the start-up: feature replies from the first again
      return std::make_unique<BorrowedTransport>(*t);
    }
    error = id.path + ": no such fake device";
    return nullptr;
  };
}

DevicePipelineConfig FakeDevices::pipeline_config(const drivers::DeviceIdentity& identity) const {
  DevicePipelineConfig pc;
  for (std::size_t i = 0; i < transports_.size(); ++i) {
    if (!transports_[i] || transports_[i]->identity().path != identity.path) continue;
    const fake::FakeDeviceSpec* spec = i < kRoleCount ? rig_.device(kRoles[i]) : rig_.spare();
    pc.T_device_imu = spec->model.T_device_imu;
    pc.use_magnetometer = spec->model.has_mag;
  }
  pc.fake = true;
  return pc;
}

void FakeDevices::plug_all(DeviceHub& hub) const {
  for (std::size_t i = 0; i < kRoleCount; ++i) hub.post_add(transports_[i]->identity(), transports_[i]->identity().serial);
}

bool FakeDevices::set_plugged(std::string_view device, bool plugged, DeviceHub& hub, std::string& error) {
  for (std::size_t i = 0; i < transports_.size(); ++i) {
    if (kNames[i] != device || !transports_[i]) continue;
    fake::FakeHidTransport& t = *transports_[i];
    if (plugged) {
      t.replug();
      hub.post_add(t.identity(), t.identity().serial);
    } else {
      t.unplug();  // a blocked read returns at once: the reader sees it before udev would
      hub.post_remove(t.identity().path);
    }
    return true;
  }
  error = "unknown fake device '" + std::string(device) + "' (head, left, right" +
          (transports_[kRoleCount] ? ", spare)" : "; spare only with a spare device)");
  return false;
}

}  // namespace proprio::daemon
