// One-line diagnoses for `proprio devices`. Access advice follows the xr-hardware
// convention (../shared/docs/devices.md "udev"): TAG+="uaccess" serves the local-seat user,
// GROUP="proprio" serves the system service and remote logins.
#include "proprio/drivers/diagnose.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace proprio::drivers {

namespace {

std::string node_name(const HidrawInfo& info) {
  const auto slash = info.devnode.rfind('/');
  return slash == std::string::npos ? info.devnode : info.devnode.substr(slash + 1);
}

std::string ids(const HidrawInfo& info) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04x:%04x %s", static_cast<unsigned>(info.vid),
                static_cast<unsigned>(info.pid), bus_name(info.bus));
  std::string s = buf;
  if (info.interface_number >= 0) s += " interface " + std::to_string(info.interface_number);
  return s;
}

// "a Valve Index HMD" / "an Index ..." reads better than "a Index".
std::string with_article(std::string_view product) {
  const bool vowel = !product.empty() && std::strchr("AEIOUaeiou", product.front()) != nullptr;
  return std::string(vowel ? "an " : "a ") + std::string(product);
}

// The product an unmatched function belongs to, without the function suffix
// ("Sony PS VR headset (sensors)" -> "Sony PS VR headset").
std::string_view product_for_ids(const HidrawInfo& info) {
  for (const DeviceTableEntry& e : device_table()) {
    if (e.vid != info.vid || e.pid != info.pid) continue;
    if (!e.product_match.empty() && info.hid_name.find(e.product_match) == std::string::npos) continue;
    std::string_view p = e.product;
    const auto paren = p.find(" (");
    return paren == std::string_view::npos ? p : p.substr(0, paren);
  }
  return {};
}

std::string permission_advice(const RuleCheck& rules) {
  if (rules.installed_path.empty()) {
    return "install udev/" + std::string(kRulesFileName) +
           " (sudo cp udev/70-proprio.rules /etc/udev/rules.d/ && sudo udevadm control --reload && "
           "sudo udevadm trigger)";
  }
  return std::string(kRulesFileName) + " is installed (" + rules.installed_path +
         ") but not applied: replug the device or run 'sudo udevadm trigger'; off the local seat, "
         "add yourself to group proprio";
}

}  // namespace

Diagnosis diagnose(const EnumeratedDevice& device, const AccessCheck& access, const RuleCheck& rules,
                   unsigned uid) {
  const HidrawInfo& info = device.info;
  const std::string node = node_name(info);
  Diagnosis d;
  if (device.entry == nullptr) {
    const std::string_view known = product_for_ids(info);
    if (!known.empty()) {
      d.verdict = Verdict::other_function;
      d.line = node + " is another function of " + with_article(known) + " (" + ids(info) +
               "); proprio does not read this one";
    } else {
      d.verdict = Verdict::unsupported;
      const std::string name = info.hid_name.empty() ? std::string("unnamed HID device") : info.hid_name;
      d.line = node + " is " + name + " (" + ids(info) + "), not a supported device";
    }
    return d;
  }
  const DeviceTableEntry& e = *device.entry;
  const std::string what = node + " is " + with_article(e.product);
  if (e.parser.empty()) {
    d.verdict = Verdict::no_decoder;
    d.line = what + " (" + ids(info) + ") but proprio does not stream from it: " + std::string(e.note);
    return d;
  }
  if (access.open_errno == ENOENT || access.open_errno == ENODEV || access.open_errno == ENXIO) {
    d.verdict = Verdict::gone;
    d.line = what + " but it disappeared while being checked: replug it";
    return d;
  }
  const std::string uid_s = "uid " + std::to_string(uid);
  if (!access.can_read) {
    d.verdict = Verdict::no_permission;
    d.line = what + " but " + uid_s + " cannot open it: " + permission_advice(rules);
    return d;
  }
  if (!access.can_write) {
    d.verdict = Verdict::no_permission;
    d.line = what + " but " + uid_s + " can only read it (start-up commands need write access): " +
             permission_advice(rules);
    return d;
  }
  d.verdict = Verdict::ready;
  d.line = what + " (" + std::string(e.parser) + ", " + bus_name(info.bus) + ", serial " +
           (info.serial.empty() ? std::string("unknown") : info.serial) + "): ready";
  return d;
}

std::string no_supported_device_line(std::size_t hidraw_nodes_seen) {
  if (hidraw_nodes_seen == 0) return "no supported device found (no hidraw devices at all: is anything plugged in?)";
  return "no supported device found (" + std::to_string(hidraw_nodes_seen) +
         " other HID devices; proprio devices --all lists them)";
}

AccessCheck check_access(const std::string& devnode) noexcept {
  AccessCheck out;
  const int fd = ::open(devnode.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd >= 0) {
    ::close(fd);
    out.can_read = out.can_write = true;
    return out;
  }
  out.open_errno = errno;
  const int ro = ::open(devnode.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (ro >= 0) {
    ::close(ro);
    out.can_read = true;
  }
  return out;
}

std::span<const std::string_view> default_rule_dirs() noexcept {
  // udev reads /etc first (it overrides), then /run, then the packaged locations.
  static constexpr std::array<std::string_view, 4> kDirs{"/etc/udev/rules.d", "/run/udev/rules.d",
                                                         "/usr/lib/udev/rules.d", "/lib/udev/rules.d"};
  return kDirs;
}

RuleCheck find_rules(std::span<const std::string_view> dirs) {
  RuleCheck out;
  for (std::string_view dir : dirs) {
    const std::filesystem::path p = std::filesystem::path(dir) / kRulesFileName;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) {
      out.installed_path = p.string();
      break;
    }
  }
  return out;
}

}  // namespace proprio::drivers
