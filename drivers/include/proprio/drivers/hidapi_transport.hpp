// HidTransport over hidapi's hidraw backend: the transport for every supported device.
// Thin by design: each method is one hidapi call plus the status mapping below, and the
// mapping is the only decision here, so it is the part that is unit-tested.
#pragma once

#include <memory>
#include <string>

#include "proprio/drivers/transport.hpp"

struct hid_device_;

namespace proprio::drivers {

// errno after a failed hidraw read()/ioctl(). ENODEV/EIO/ENXIO/ESHUTDOWN: the device is gone
// (hidraw answers EIO after unplug, ENODEV on a stale fd); EAGAIN/EINTR/ETIMEDOUT: nothing
// yet; anything else (EPIPE = the device stalled the request) is an error.
IoStatus io_status_from_errno(int err) noexcept;

// True when the node (/dev/hidrawN) no longer exists. hidapi does not always keep errno
// (a poll() POLLHUP carries none), so a failed call double-checks the node.
bool device_node_gone(const char* path) noexcept;

class HidapiTransport final : public HidTransport {
 public:
  // Opens identity.path (/dev/hidrawN). nullptr and a one-line reason on failure.
  static std::unique_ptr<HidapiTransport> open(const DeviceIdentity& identity, std::string& error);
  ~HidapiTransport() override;
  HidapiTransport(const HidapiTransport&) = delete;
  HidapiTransport& operator=(const HidapiTransport&) = delete;

  IoResult read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept override;
  IoResult get_feature(std::span<std::uint8_t> buffer) noexcept override;
  IoResult send_feature(std::span<const std::uint8_t> report) noexcept override;
  IoResult write_output(std::span<const std::uint8_t> report) noexcept override;
  [[nodiscard]] const DeviceIdentity& identity() const noexcept override { return identity_; }
  [[nodiscard]] const char* last_error() const noexcept override { return last_error_.c_str(); }

 private:
  HidapiTransport(hid_device_* dev, DeviceIdentity identity) noexcept;
  IoResult fail(const char* what, int saved_errno) noexcept;

  hid_device_* dev_ = nullptr;
  DeviceIdentity identity_;
  std::string last_error_;
};

}  // namespace proprio::drivers
