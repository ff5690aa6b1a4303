// The table of supported devices (data): which USB/Bluetooth IDs proprio recognises, which
// parser decodes each, and what the device can measure. Facts and sources:
// ../shared/docs/devices.md. Enumeration, `proprio devices`, the udev rules test and the
// hotplug manager all read this one table.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "proprio/drivers/device.hpp"

namespace proprio::drivers {

// Capabilities as compile-time data (DeviceCapabilities holds the same fields at run time).
struct DeviceTableCaps {
  float imu_rate_hz = 0.0f;        // unique IMU samples per second; 0 = no IMU or not documented
  float accel_range_g = 0.0f;      // full scale, +-g; 0 = not documented
  float gyro_range_dps = 0.0f;     // full scale, +-degrees/s; 0 = not documented
  bool has_magnetometer = false;
  bool has_position = false;
  bool has_inputs = false;
};

struct DeviceTableEntry {
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  Bus bus = Bus::usb;
  int interface_number = -1;       // USB interface carrying this function; -1 = any / not USB
  std::string_view product_match;  // substring of the HID name that selects this entry among
                                   // entries with the same IDs; empty = matches any name
  std::string_view parser;         // a make_parser() name; empty = recognised, no decoder
  std::string_view product;        // what a person calls it, e.g. "Valve Index HMD"
  DeviceRole role_hint = DeviceRole::unknown;
  DeviceTableCaps caps{};
  std::string_view note;           // why it has no parser / what this interface is for
  int control_interface = -1;      // start-up/keep-alive requests go to this interface of the
                                   // same USB device (PS VR 5, Hydra 1); -1 = this one
};

// Every entry, grouped by vendor. USB and Bluetooth appear as separate entries.
std::span<const DeviceTableEntry> device_table() noexcept;

// The entry for one enumerated HID function, or nullptr when it is not a supported device.
// `interface_number` is -1 when unknown (Bluetooth); `hid_name` is the HID_NAME / product string.
const DeviceTableEntry* match_device(std::uint16_t vid, std::uint16_t pid, Bus bus,
                                     int interface_number, std::string_view hid_name) noexcept;

// True when some entry has these IDs (on any bus/interface): "a device we know, wrong function".
bool is_known_vendor_product(std::uint16_t vid, std::uint16_t pid) noexcept;

// Run-time capabilities in SI units.
DeviceCapabilities to_capabilities(const DeviceTableCaps& caps) noexcept;

const char* bus_name(Bus bus) noexcept;
const char* role_name(DeviceRole role) noexcept;

}  // namespace proprio::drivers
