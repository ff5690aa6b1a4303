// The supported-device table. IDs, interfaces, rates and ranges are from
// ../shared/docs/devices.md (which cites the kernel, Monado, psmoveapi, libsurvive and the
// dekuNukem notes); a 0 in a capability means "not documented there", not "zero".
#include "proprio/drivers/device_table.hpp"

#include <array>
#include <numbers>

namespace proprio::drivers {

namespace {

using R = DeviceRole;
constexpr Bus kUsb = Bus::usb;
constexpr Bus kBt = Bus::bluetooth;

// Rate/ranges as measured or documented: Vive/Index rates from the capture tick deltas,
// Index HMD +-4 g (8192 LSB/g at rest), Index controller +-8 g (4096 LSB/g at rest).
constexpr DeviceTableCaps kViveHmd{1000.0f, 4.0f, 0.0f, false, false, false};
constexpr DeviceTableCaps kIndexHmd{1000.0f, 4.0f, 0.0f, false, false, false};
constexpr DeviceTableCaps kIndexController{250.0f, 8.0f, 0.0f, false, false, true};
constexpr DeviceTableCaps kLighthouseNone{0.0f, 0.0f, 0.0f, false, false, false};
// Watchman dongles answered range report 01 03 02: +-2000 dps, +-8 g (MPU-6500 codes); one IMU
// sample per ~4 ms radio message in both the wand and the Index controller captures.
constexpr DeviceTableCaps kWatchman{250.0f, 8.0f, 2000.0f, false, false, true};
// DS4/DualSense: one sample per report, 250 Hz on USB (4 ms); BT rate set by the host, kernel 4 ms.
constexpr DeviceTableCaps kSonyPad{250.0f, 0.0f, 0.0f, false, false, true};
// Move: ZCM1 has a magnetometer, ZCM2 does not; rates/ranges not documented in our sources.
constexpr DeviceTableCaps kMoveZcm1{0.0f, 0.0f, 0.0f, true, false, true};
constexpr DeviceTableCaps kMoveZcm2{0.0f, 0.0f, 0.0f, false, false, true};
// PS VR: two samples per ~1 kHz report, accel 16384 LSB/g (int16 -> +-2 g).
constexpr DeviceTableCaps kPsvr{2000.0f, 2.0f, 0.0f, false, false, true};
// Joy-Con: 3 samples 5 ms apart per 60 Hz report 0x30; LSM6DS3 at +-8 g, +-2000 dps.
constexpr DeviceTableCaps kJoyCon{200.0f, 8.0f, 2000.0f, false, false, true};
// Hydra: no IMU; absolute position + orientation from the magnetic base.
constexpr DeviceTableCaps kHydra{0.0f, 0.0f, 0.0f, false, true, true};

constexpr std::array kTable{
    // --- Valve / HTC Lighthouse (IMU on interface 0, EP 0x81: Monado opens HID interface 0) ---
    DeviceTableEntry{0x28de, 0x2000, kUsb, 0, "", "vive-hmd", "HTC Vive HMD", R::head, kViveHmd, ""},
    // 28de:2300 is shared by the Index HMD, Vive Pro, Tracker 2018 and the Index controller on a
    // cable; the USB product string tells them apart ("Index Controller" is in the capture,
    // "Index HMD"/"VIVE Pro" are the strings Monado's prober checks).
    DeviceTableEntry{0x28de, 0x2300, kUsb, 0, "Index HMD", "index-hmd", "Valve Index HMD", R::head,
                     kIndexHmd, ""},
    DeviceTableEntry{0x28de, 0x2300, kUsb, 0, "Index Controller", "index-controller",
                     "Valve Index controller (cable)", R::unknown, kIndexController, ""},
    DeviceTableEntry{0x28de, 0x2300, kUsb, 0, "VIVE Pro", "vive-hmd", "HTC Vive Pro HMD", R::head,
                     kViveHmd, "same 0x20 report as the Vive; axes come from its config"},
    DeviceTableEntry{0x28de, 0x2300, kUsb, 0, "", "", "Valve Lighthouse device", R::unknown,
                     kLighthouseNone, "unrecognised product string on 28de:2300 (tracker?)"},
    // The receiver's PID says which message generation it speaks (Monado watchman_gen); the
    // captures pair 2101 with a Vive wand and 2102 with an Index controller.
    DeviceTableEntry{0x28de, 0x2101, kUsb, -1, "", "watchman-vive-wand", "Valve Watchman receiver (Vive wand)",
                     R::unknown, kWatchman, "radio reports 0x23/0x24; lightcap skipped"},
    DeviceTableEntry{0x28de, 0x2102, kUsb, -1, "", "watchman-index-controller",
                     "Valve Watchman receiver (Index controller)", R::unknown, kWatchman,
                     "radio reports 0x23/0x24; lightcap skipped"},
    // --- Sony DualShock 4 (v1, v2, USB wireless adapter) ---
    DeviceTableEntry{0x054c, 0x05c4, kUsb, -1, "", "ds4-usb", "Sony DualShock 4", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x05c4, kBt, -1, "", "ds4-bt", "Sony DualShock 4", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x09cc, kUsb, -1, "", "ds4-usb", "Sony DualShock 4 (v2)", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x09cc, kBt, -1, "", "ds4-bt", "Sony DualShock 4 (v2)", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x0ba0, kUsb, -1, "", "ds4-usb", "Sony DualShock 4 USB wireless adapter",
                     R::unknown, kSonyPad, ""},
    // --- Sony DualSense / DualSense Edge ---
    DeviceTableEntry{0x054c, 0x0ce6, kUsb, -1, "", "dualsense-usb", "Sony DualSense", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x0ce6, kBt, -1, "", "dualsense-bt", "Sony DualSense", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x0df2, kUsb, -1, "", "dualsense-usb", "Sony DualSense Edge", R::unknown, kSonyPad, ""},
    DeviceTableEntry{0x054c, 0x0df2, kBt, -1, "", "dualsense-bt", "Sony DualSense Edge", R::unknown, kSonyPad, ""},
    // --- Sony PlayStation Move: streams over Bluetooth; USB is for pairing (feature 0x05) ---
    DeviceTableEntry{0x054c, 0x03d5, kBt, -1, "", "psmove-zcm1", "Sony PS Move (ZCM1)", R::unknown, kMoveZcm1, ""},
    DeviceTableEntry{0x054c, 0x0c5e, kBt, -1, "", "psmove-zcm2", "Sony PS Move (ZCM2)", R::unknown, kMoveZcm2, ""},
    DeviceTableEntry{0x054c, 0x03d5, kUsb, -1, "", "", "Sony PS Move (ZCM1) on USB", R::unknown, kMoveZcm1,
                     "USB is for pairing only: connect it over Bluetooth to stream"},
    DeviceTableEntry{0x054c, 0x0c5e, kUsb, -1, "", "", "Sony PS Move (ZCM2) on USB", R::unknown, kMoveZcm2,
                     "USB is for pairing only: connect it over Bluetooth to stream"},
    // --- Sony PS VR processor unit: interface 4 = sensors, 5 = control ---
    DeviceTableEntry{0x054c, 0x09af, kUsb, 4, "", "psvr", "Sony PS VR headset (sensors)", R::head, kPsvr, "", 5},
    DeviceTableEntry{0x054c, 0x09af, kUsb, 5, "", "", "Sony PS VR headset (control)", R::head, kPsvr,
                     "control interface (power, VR mode, calibration pages)"},
    // --- Nintendo Joy-Con (Bluetooth HID) ---
    DeviceTableEntry{0x057e, 0x2006, kBt, -1, "", "joycon-left", "Nintendo Joy-Con (L)", R::left_hand, kJoyCon, ""},
    DeviceTableEntry{0x057e, 0x2007, kBt, -1, "", "joycon-right", "Nintendo Joy-Con (R)", R::right_hand, kJoyCon, ""},
    // --- Razer Hydra: interface 0 = data, 1 = commands (feature reports) ---
    DeviceTableEntry{0x1532, 0x0300, kUsb, 0, "", "hydra", "Razer Hydra", R::unknown, kHydra, "", 1},
    DeviceTableEntry{0x1532, 0x0300, kUsb, 1, "", "", "Razer Hydra (commands)", R::unknown, kHydra,
                     "command interface (motion-mode feature report)"},
};

bool contains(std::string_view haystack, std::string_view needle) noexcept {
  return haystack.find(needle) != std::string_view::npos;
}

}  // namespace

std::span<const DeviceTableEntry> device_table() noexcept { return kTable; }

const DeviceTableEntry* match_device(std::uint16_t vid, std::uint16_t pid, Bus bus,
                                     int interface_number, std::string_view hid_name) noexcept {
  for (const DeviceTableEntry& e : kTable) {
    if (e.vid != vid || e.pid != pid || e.bus != bus) continue;
    // An unknown interface (Bluetooth, or udev gave none) matches; a different one does not.
    if (e.interface_number >= 0 && interface_number >= 0 && e.interface_number != interface_number) continue;
    if (!e.product_match.empty() && !contains(hid_name, e.product_match)) continue;
    return &e;  // entries with a product_match precede their catch-all
  }
  return nullptr;
}

bool is_known_vendor_product(std::uint16_t vid, std::uint16_t pid) noexcept {
  for (const DeviceTableEntry& e : kTable) {
    if (e.vid == vid && e.pid == pid) return true;
  }
  return false;
}

DeviceCapabilities to_capabilities(const DeviceTableCaps& caps) noexcept {
  constexpr float kStandardGravity_mps2 = 9.80665f;
  constexpr float kRadPerDeg = std::numbers::pi_v<float> / 180.0f;
  DeviceCapabilities out;
  out.imu_rate_hz = caps.imu_rate_hz;
  out.accel_range_mps2 = caps.accel_range_g * kStandardGravity_mps2;
  out.gyro_range_radps = caps.gyro_range_dps * kRadPerDeg;
  out.has_magnetometer = caps.has_magnetometer;
  out.has_position = caps.has_position;
  out.has_inputs = caps.has_inputs;
  return out;
}

const char* bus_name(Bus bus) noexcept {
  switch (bus) {
    case Bus::usb: return "usb";
    case Bus::bluetooth: return "bluetooth";
    case Bus::virtual_: return "virtual";
  }
  return "unknown";
}

const char* role_name(DeviceRole role) noexcept {
  switch (role) {
    case DeviceRole::head: return "head";
    case DeviceRole::left_hand: return "left hand";
    case DeviceRole::right_hand: return "right hand";
    case DeviceRole::tracker: return "tracker";
    case DeviceRole::unknown: return "unassigned";
  }
  return "unassigned";
}

}  // namespace proprio::drivers
