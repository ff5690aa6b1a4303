// The thin transport boundary: the only place bytes cross between proprio and a device.
// Real implementations wrap hidapi (hidraw) or libusb; the fake transport serves reports
// that the fake devices encode in the real wire formats. Everything above this interface
// (parsers, start-up sequences, hotplug logic) is tested through the fake.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/device.hpp"

namespace proprio::drivers {

enum class IoStatus : std::uint8_t {
  ok = 0,
  timeout,       // nothing arrived within the timeout; try again
  disconnected,  // the device is gone (unplugged); close and wait for hotplug
  error,         // any other failure; see last_error()
};

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;
};

class HidTransport {
 public:
  virtual ~HidTransport() = default;
  // Blocks up to timeout_ms for one input report (report id first, as hidraw returns it).
  virtual IoResult read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept = 0;
  // buffer[0] is the report id; on success bytes = length of the reply including the id.
  virtual IoResult get_feature(std::span<std::uint8_t> buffer) noexcept = 0;
  virtual IoResult send_feature(std::span<const std::uint8_t> report) noexcept = 0;
  virtual IoResult write_output(std::span<const std::uint8_t> report) noexcept = 0;
  [[nodiscard]] virtual const DeviceIdentity& identity() const noexcept = 0;
  // One line a person understands, for the last non-ok result.
  [[nodiscard]] virtual const char* last_error() const noexcept = 0;
};

}  // namespace proprio::drivers
