// Defaults, device selectors and error formatting of the configuration.
#include "proprio/daemon/config.hpp"

#include <charconv>
#include <cstdlib>

#include "proprio/daemon/control.hpp"

namespace proprio::daemon {

namespace {
std::string first_env_dir(const char* name) {
  // systemd passes several directories separated by ':' when the unit lists several.
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return {};
  const std::string_view all(value);
  return std::string(all.substr(0, all.find(':')));
}

bool parse_hex16(std::string_view text, std::uint16_t& out) {
  if (text.size() != 4) return false;
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (ec != std::errc() || end != text.data() + text.size()) return false;
  out = static_cast<std::uint16_t>(value);
  return true;
}

char hex_digit(unsigned v) { return "0123456789abcdef"[v & 0xFu]; }

std::string hex16(std::uint16_t v) {
  return {hex_digit(v >> 12u), hex_digit(v >> 8u), hex_digit(v >> 4u), hex_digit(v)};
}
}  // namespace

Config default_config() {
  Config c;
  c.paths.state_dir = first_env_dir("STATE_DIRECTORY");
  if (c.paths.state_dir.empty()) c.paths.state_dir = "/var/lib/proprio";
  c.paths.profile_dir = c.paths.state_dir + "/profiles";
  c.control.socket = default_control_socket_path();
  return c;
}

std::optional<DeviceSelector> parse_device_selector(std::string_view text, std::string& error) {
  DeviceSelector s;
  if (text.starts_with("serial:") || text.starts_with("name:")) {
    const bool serial = text.starts_with("serial:");
    s.kind = serial ? DeviceSelector::Kind::serial : DeviceSelector::Kind::name;
    s.text = std::string(text.substr(text.find(':') + 1));
    if (s.text.empty()) {
      error = "device selector '" + std::string(text) + "' has nothing after the ':'";
      return std::nullopt;
    }
    return s;
  }
  const auto colon = text.find(':');
  if (colon != std::string_view::npos && parse_hex16(text.substr(0, colon), s.vid) &&
      parse_hex16(text.substr(colon + 1), s.pid)) {
    s.kind = DeviceSelector::Kind::vid_pid;
    return s;
  }
  error = "device selector '" + std::string(text) +
          "' is not VID:PID in hex (\"28de:2000\"), \"serial:<serial>\" or \"name:<device name>\"";
  return std::nullopt;
}

bool DeviceSelector::matches(const drivers::DeviceIdentity& device) const {
  switch (kind) {
    case Kind::vid_pid: return device.vid == vid && device.pid == pid;
    case Kind::serial: return device.serial == text;
    case Kind::name: return device.name == text || device.product == text;
  }
  return false;
}

std::string DeviceSelector::to_string() const {
  switch (kind) {
    case Kind::vid_pid: return hex16(vid) + ":" + hex16(pid);
    case Kind::serial: return "serial:" + text;
    case Kind::name: return "name:" + text;
  }
  return {};
}

bool DeviceFilter::accepts(const drivers::DeviceIdentity& device) const {
  for (const auto& s : ignore) {
    if (s.matches(device)) return false;
  }
  if (use.empty()) return true;
  for (const auto& s : use) {
    if (s.matches(device)) return true;
  }
  return false;
}

std::string ConfigError::to_string() const {
  std::string out = file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": " + message;
  return out;
}

}  // namespace proprio::daemon
