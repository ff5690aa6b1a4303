// Pure parsing of udev's strings about a hidraw node. Formats: the kernel's hid_uevent()
// (drivers/hid/hid-core.c) prints HID_ID=%04X:%08X:%08X, HID_NAME, HID_PHYS, HID_UNIQ; the
// hid device's sysfs name is "%04X:%04X:%04X.%04X" (bus:vendor:product.instance); usbhid
// sets HID_PHYS to "<usb path>/input<interface number>".
#include <charconv>
#include <cstdio>
#include <string>

#include "proprio/drivers/enumerate.hpp"

namespace proprio::drivers {

namespace {

template <typename T>
bool parse_hex(std::string_view text, T& value) noexcept {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, 16);
  return ec == std::errc{} && ptr == end;
}

bool bus_from_code(std::uint32_t code, Bus& bus) noexcept {
  // BUS_USB = 0x03, BUS_BLUETOOTH = 0x05 (linux/input.h); other buses are not supported.
  if (code == 0x03) { bus = Bus::usb; return true; }
  if (code == 0x05) { bus = Bus::bluetooth; return true; }
  return false;
}

// Splits "a:b:c" into exactly three fields.
bool split3(std::string_view text, std::string_view (&out)[3]) noexcept {
  for (int i = 0; i < 2; ++i) {
    const auto colon = text.find(':');
    if (colon == std::string_view::npos) return false;
    out[i] = text.substr(0, colon);
    text.remove_prefix(colon + 1);
  }
  out[2] = text;
  return true;
}

bool parse_ids(std::string_view bus_s, std::string_view vid_s, std::string_view pid_s, Bus& bus,
               std::uint16_t& vid, std::uint16_t& pid) noexcept {
  std::uint32_t bus_code = 0, vid32 = 0, pid32 = 0;
  if (!parse_hex(bus_s, bus_code) || !parse_hex(vid_s, vid32) || !parse_hex(pid_s, pid32)) return false;
  if (vid32 > 0xffff || pid32 > 0xffff || !bus_from_code(bus_code, bus)) return false;
  vid = static_cast<std::uint16_t>(vid32);
  pid = static_cast<std::uint16_t>(pid32);
  return true;
}

int parse_decimal(std::string_view text) noexcept {
  int value = -1;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, 10);
  return (ec == std::errc{} && ptr == end && !text.empty()) ? value : -1;
}

}  // namespace

std::string_view find_property(const UdevProperties& props, std::string_view key) noexcept {
  for (const auto& [k, v] : props) {
    if (k == key) return v;
  }
  return {};
}

UdevProperties parse_udev_properties(std::string_view text) {
  UdevProperties out;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.starts_with("E: ")) {
      line.remove_prefix(3);
    } else if (line.size() > 1 && line[1] == ':') {
      continue;  // "P:", "N:", "S:", "L:" lines of udevadm info
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos || eq == 0) continue;
    out.emplace_back(std::string(line.substr(0, eq)), std::string(line.substr(eq + 1)));
  }
  return out;
}

bool parse_hid_id(std::string_view hid_id, Bus& bus, std::uint16_t& vid, std::uint16_t& pid) noexcept {
  std::string_view f[3];
  return split3(hid_id, f) && parse_ids(f[0], f[1], f[2], bus, vid, pid);
}

bool parse_hid_sysname(std::string_view sysname, Bus& bus, std::uint16_t& vid, std::uint16_t& pid) noexcept {
  const auto dot = sysname.rfind('.');
  if (dot == std::string_view::npos) return false;
  std::string_view f[3];
  return split3(sysname.substr(0, dot), f) && parse_ids(f[0], f[1], f[2], bus, vid, pid);
}

int interface_from_hid_phys(std::string_view hid_phys) noexcept {
  const auto pos = hid_phys.rfind("/input");
  if (pos == std::string_view::npos) return -1;
  return parse_decimal(hid_phys.substr(pos + 6));
}

bool parse_hidraw_record(const HidrawUdevRecord& record, HidrawInfo& out, std::string& error) {
  out = HidrawInfo{};
  out.devnode = record.devnode;
  out.syspath = record.syspath;
  const std::string_view hid_id = find_property(record.hid, "HID_ID");
  bool ids = !hid_id.empty() && parse_hid_id(hid_id, out.bus, out.vid, out.pid);
  if (!ids) ids = parse_hid_sysname(record.hid_sysname, out.bus, out.vid, out.pid);
  if (!ids) {
    const std::string_view shown = hid_id.empty() ? std::string_view(record.hid_sysname) : hid_id;
    error = record.devnode + ": cannot read bus/vendor/product from '" + std::string(shown) + "'";
    return false;
  }
  out.hid_name = std::string(find_property(record.hid, "HID_NAME"));
  out.hid_phys = std::string(find_property(record.hid, "HID_PHYS"));
  out.serial = std::string(find_property(record.hid, "HID_UNIQ"));
  if (out.serial.empty()) out.serial = record.usb_serial;
  if (out.bus == Bus::usb) {
    std::uint32_t iface = 0;
    out.interface_number = parse_hex(std::string_view(record.usb_interface_number), iface)
                               ? static_cast<int>(iface)
                               : interface_from_hid_phys(out.hid_phys);
    out.usb_busnum = parse_decimal(record.usb_busnum);
    out.usb_devnum = parse_decimal(record.usb_devnum);
  }
  error.clear();
  return true;
}

std::string stable_key(const HidrawInfo& info) {
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", static_cast<unsigned>(info.vid), static_cast<unsigned>(info.pid));
  const std::string& where = info.serial.empty() ? info.hid_phys : info.serial;
  std::string key = std::string(ids) + "/" + (where.empty() ? info.devnode : where);
  if (info.interface_number >= 0) key += "/if" + std::to_string(info.interface_number);
  return key;
}

EnumeratedDevice classify(HidrawInfo info) noexcept {
  EnumeratedDevice out;
  out.entry = match_device(info.vid, info.pid, info.bus, info.interface_number, info.hid_name);
  out.info = std::move(info);
  return out;
}

namespace {
// "usb-0000:00:14.0-2/input4" -> "usb-0000:00:14.0-2".
std::string_view usb_path(std::string_view hid_phys) noexcept {
  const auto pos = hid_phys.rfind("/input");
  return pos == std::string_view::npos ? std::string_view{} : hid_phys.substr(0, pos);
}
}  // namespace

const HidrawInfo* find_sibling(const std::vector<HidrawInfo>& nodes, const HidrawInfo& of,
                               int interface_number) noexcept {
  const std::string_view path = usb_path(of.hid_phys);
  for (const HidrawInfo& n : nodes) {
    if (n.vid != of.vid || n.pid != of.pid || n.bus != of.bus || n.interface_number != interface_number) continue;
    const bool same_path = !path.empty() && usb_path(n.hid_phys) == path;
    const bool same_usb = of.usb_busnum >= 0 && n.usb_busnum == of.usb_busnum && n.usb_devnum == of.usb_devnum;
    if (same_path || same_usb) return &n;
  }
  return nullptr;
}

DeviceIdentity make_identity(const EnumeratedDevice& device) {
  DeviceIdentity id;
  const HidrawInfo& info = device.info;
  if (device.entry != nullptr) {
    id.name = std::string(device.entry->parser);
    id.product = std::string(device.entry->product);
    id.role = device.entry->role_hint;
  } else {
    id.product = info.hid_name;
  }
  id.vid = info.vid;
  id.pid = info.pid;
  id.bus = info.bus;
  id.interface_number = info.interface_number;
  id.serial = info.serial;
  id.path = info.devnode;
  return id;
}

}  // namespace proprio::drivers
