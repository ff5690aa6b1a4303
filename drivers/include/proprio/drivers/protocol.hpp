// Start-up and keep-alive sequences as data: what must be sent to a device before it
// streams IMU reports, and what must be re-sent to keep it streaming. A device session
// (drivers/transport) plays these through a HidTransport; tests play them through the fake.
// A start-up step marked `background` is not waited for: the session starts streaming
// without it and plays it between reads afterwards (DeviceSession, device_session.hpp),
// for reads a device answers only slowly (the Watchman receivers fetch their config over
// the radio) and whose replies the parser can take late (ImuParser::reconfigure).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace proprio::drivers {

enum class ControlKind : std::uint8_t {
  send_feature,  // SET_REPORT(feature) with `bytes` (report id first)
  get_feature,   // GET_REPORT(feature) for report id bytes[0]; reply of `bytes.size()` bytes
  write_output,  // output report `bytes` (report id first)
  wait_ms,       // pause `wait_ms` before the next step
};

struct ControlStep {
  ControlKind kind = ControlKind::wait_ms;
  std::span<const std::uint8_t> bytes{};
  std::uint32_t wait_ms = 0;
  std::string_view why;  // one line for logs: "enable IMU streaming (feature 0x04)"
  bool background = false;  // run after streaming starts, between reads, after every other step
};

struct DeviceProtocol {
  std::string_view name;                  // parser name, e.g. "index-hmd"
  std::span<const ControlStep> startup;   // run once after open, in order
  std::span<const ControlStep> keepalive; // re-sent every keepalive_period_ms (empty: none)
  std::uint32_t keepalive_period_ms = 0;
  std::uint32_t report_size = 0;          // expected input report size in bytes (0: variable)
};

// The protocol for a parser name, or nullptr when the name is unknown.
const DeviceProtocol* find_protocol(std::string_view device_name) noexcept;

}  // namespace proprio::drivers
