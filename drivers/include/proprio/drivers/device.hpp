// Identity and capabilities of one physical (or fake) device, as the device table and the
// transports describe it. Plain data; no I/O.
#pragma once

#include <cstdint>
#include <string>

namespace proprio::drivers {

enum class DeviceRole : std::uint8_t { head = 0, left_hand = 1, right_hand = 2, tracker = 3, unknown = 255 };

enum class Bus : std::uint8_t { usb = 3, bluetooth = 5, virtual_ = 0 };

struct DeviceIdentity {
  std::string name;        // parser/device name, e.g. "index-hmd", "ds4-bt" (proprio decode --device)
  std::string product;     // human name, e.g. "Valve Index HMD"
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  Bus bus = Bus::usb;
  int interface_number = -1;
  std::string serial;      // USB serial or Bluetooth MAC; the key for per-device state (gyro bias)
  std::string path;        // /dev/hidrawN (or "fake:<role>")
  DeviceRole role = DeviceRole::unknown;
};

struct DeviceCapabilities {
  float imu_rate_hz = 0.0f;
  float accel_range_mps2 = 0.0f;
  float gyro_range_radps = 0.0f;
  bool has_magnetometer = false;
  bool has_position = false;  // absolute position from the device itself (Hydra) or tracking
  bool has_inputs = false;    // buttons / sticks / triggers
};

}  // namespace proprio::drivers
