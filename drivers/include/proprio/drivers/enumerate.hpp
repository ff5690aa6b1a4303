// What a /dev/hidrawN node is: udev's description of it (recorded as plain strings, so
// the parsing is tested without hardware), the parsed identity, and the supported-device
// match. enumerate_hidraw() is the only function here that talks to libudev.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "proprio/drivers/device.hpp"
#include "proprio/drivers/device_table.hpp"

namespace proprio::drivers {

using UdevProperties = std::vector<std::pair<std::string, std::string>>;

// Value of `key`, or empty when absent.
std::string_view find_property(const UdevProperties& props, std::string_view key) noexcept;

// Parses `udevadm info` output ("E: KEY=VALUE" lines) or a uevent file ("KEY=VALUE").
// Other lines ("P:", "N:", blank) are ignored.
UdevProperties parse_udev_properties(std::string_view text);

// One hidraw node as udev describes it: the node, its "hid" parent, and (USB only) the
// usb_interface and usb_device parents' sysfs attributes.
struct HidrawUdevRecord {
  std::string devnode;               // /dev/hidraw3
  std::string syspath;               // /sys/devices/.../hidraw/hidraw3
  std::string hid_sysname;           // the hid parent's KERNELS name, "0003:28DE:2300.0007"
  UdevProperties hid;                // HID_ID, HID_NAME, HID_PHYS, HID_UNIQ of the hid parent
  std::string usb_interface_number;  // bInterfaceNumber ("04"); empty when not USB
  std::string usb_serial;            // usb_device "serial" attribute; may be empty
  std::string usb_busnum;            // usb_device "busnum" (decimal)
  std::string usb_devnum;            // usb_device "devnum" (decimal)
};

struct HidrawInfo {
  std::string devnode;
  std::string syspath;
  Bus bus = Bus::usb;
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  int interface_number = -1;  // -1 on Bluetooth or when udev has none
  std::string hid_name;       // "Sony Interactive Entertainment Wireless Controller"
  std::string hid_phys;       // "usb-0000:00:14.0-2/input3" or the BT adapter's MAC
  std::string serial;         // HID_UNIQ (BT MAC, USB iSerial) or the usb_device serial
  int usb_busnum = -1;        // for libusb look-ups; -1 when not USB
  int usb_devnum = -1;
};

// HID_ID as the kernel's hid_uevent prints it: "BBBB:VVVVVVVV:PPPPPPPP" (hex).
bool parse_hid_id(std::string_view hid_id, Bus& bus, std::uint16_t& vid, std::uint16_t& pid) noexcept;
// The hid device's sysfs name: "BBBB:VVVV:PPPP.NNNN" (what a udev rule matches as KERNELS).
bool parse_hid_sysname(std::string_view sysname, Bus& bus, std::uint16_t& vid, std::uint16_t& pid) noexcept;
// The USB interface from HID_PHYS ".../input3" -> 3; -1 when absent.
int interface_from_hid_phys(std::string_view hid_phys) noexcept;

// Fills `out` from a record; false with a one-line reason when the record has no usable IDs.
bool parse_hidraw_record(const HidrawUdevRecord& record, HidrawInfo& out, std::string& error);

// Key for per-device state (slot, role, gyro bias): the serial, else the physical path.
std::string stable_key(const HidrawInfo& info);

struct EnumeratedDevice {
  HidrawInfo info;
  const DeviceTableEntry* entry = nullptr;  // nullptr: not a supported device/function
};

EnumeratedDevice classify(HidrawInfo info) noexcept;

// Another interface of the same USB device (same IDs and USB path in HID_PHYS, or the same
// usb bus/device number), e.g. the PS VR control interface next to its sensor interface.
const HidrawInfo* find_sibling(const std::vector<HidrawInfo>& nodes, const HidrawInfo& of,
                               int interface_number) noexcept;

// The DeviceIdentity a session opens (name = parser, product, IDs, serial, path, role hint).
DeviceIdentity make_identity(const EnumeratedDevice& device);

// A hidraw node arrived or left (from the udev monitor, or injected by tests). On remove
// only devnode/syspath are reliable: the sysfs parents are already gone.
struct HotplugEvent {
  enum class Action : std::uint8_t { add, remove };
  Action action = Action::add;
  HidrawInfo info;
};

// Lists every hidraw node via libudev. Unparsable nodes are skipped; `error` is set only
// when udev itself cannot be used.
std::vector<HidrawUdevRecord> enumerate_hidraw(std::string& error);

}  // namespace proprio::drivers
