// udev/70-proprio.rules grants access to every device in the table, on its bus, with the
// xr-hardware conventions (../shared/docs/devices.md "udev"): ATTRS ids lower-case for USB,
// KERNELS=="0005:VVVV:PPPP.*" upper-case for Bluetooth, TAG+="uaccess" + GROUP + MODE.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "proprio/drivers/device_table.hpp"

namespace pd = proprio::drivers;

namespace {

// One rule line as key/operator/value triples, e.g. {"ATTRS{idVendor}", "==", "28de"}.
struct Rule {
  std::multimap<std::string, std::pair<std::string, std::string>> fields;
  int line = 0;
  bool has(const std::string& key, const std::string& op, const std::string& value) const {
    auto [a, b] = fields.equal_range(key);
    for (auto it = a; it != b; ++it) {
      if (it->second.first == op && it->second.second == value) return true;
    }
    return false;
  }
};

// Minimal udev rule syntax: comma-separated KEY OP "VALUE" with OP in == != = += :=.
bool parse_rule(const std::string& text, Rule& rule, std::string& error) {
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i >= text.size()) break;
    const std::size_t key_start = i;
    while (i < text.size() && std::string_view("=!+:-").find(text[i]) == std::string_view::npos) ++i;
    const std::string key = text.substr(key_start, i - key_start);
    const std::size_t op_start = i;
    while (i < text.size() && text[i] != '"') ++i;
    const std::string op = text.substr(op_start, i - op_start);
    if (key.empty() || (op != "==" && op != "!=" && op != "=" && op != "+=" && op != ":=")) {
      error = "bad key/operator near '" + text.substr(key_start, 20) + "'";
      return false;
    }
    const std::size_t close = text.find('"', i + 1);
    if (i >= text.size() || close == std::string::npos) {
      error = "unterminated value for " + key;
      return false;
    }
    rule.fields.emplace(key, std::pair(op, text.substr(i + 1, close - i - 1)));
    i = close + 1;
  }
  return true;
}

std::vector<Rule> load_rules(std::string& error) {
  std::ifstream in(std::string(PROPRIO_SOURCE_DIR) + "/udev/70-proprio.rules");
  std::vector<Rule> rules;
  if (!in) {
    error = "cannot read udev/70-proprio.rules";
    return rules;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    Rule r;
    r.line = n;
    if (!parse_rule(line, r, error)) {
      error = "line " + std::to_string(n) + ": " + error;
      return {};
    }
    rules.push_back(std::move(r));
  }
  return rules;
}

std::string hex4(unsigned v, bool upper) {
  char buf[8];
  std::snprintf(buf, sizeof buf, upper ? "%04X" : "%04x", v);
  return buf;
}

bool grants_access(const Rule& r) {
  return r.has("TAG", "+=", "uaccess") && r.has("GROUP", "=", "proprio") && r.has("MODE", "=", "0660");
}

}  // namespace

TEST(UdevRules, FileParsesAndSkipsRemoveEvents) {
  std::string error;
  const std::vector<Rule> rules = load_rules(error);
  ASSERT_TRUE(error.empty()) << error;
  ASSERT_FALSE(rules.empty());
  EXPECT_TRUE(rules.front().has("ACTION", "==", "remove") && rules.front().has("GOTO", "=", "proprio_end"));
  EXPECT_TRUE(rules.back().has("LABEL", "=", "proprio_end"));
}

TEST(UdevRules, EveryTableEntryHasARuleOnItsBus) {
  std::string error;
  const std::vector<Rule> rules = load_rules(error);
  ASSERT_TRUE(error.empty()) << error;
  for (const pd::DeviceTableEntry& e : pd::device_table()) {
    bool hidraw = false, usb_node = false;
    for (const Rule& r : rules) {
      if (!grants_access(r)) continue;
      if (e.bus == pd::Bus::usb && r.has("ATTRS{idVendor}", "==", hex4(e.vid, false)) &&
          r.has("ATTRS{idProduct}", "==", hex4(e.pid, false))) {
        hidraw |= r.has("SUBSYSTEM", "==", "hidraw");
        usb_node |= r.has("SUBSYSTEM", "==", "usb");
      }
      if (e.bus == pd::Bus::bluetooth &&
          r.has("KERNELS", "==", "0005:" + hex4(e.vid, true) + ":" + hex4(e.pid, true) + ".*")) {
        hidraw |= r.has("SUBSYSTEM", "==", "hidraw");
      }
    }
    EXPECT_TRUE(hidraw) << e.product << " (" << hex4(e.vid, false) << ":" << hex4(e.pid, false) << " "
                        << pd::bus_name(e.bus) << ") has no hidraw rule";
    if (e.bus == pd::Bus::usb) {
      EXPECT_TRUE(usb_node) << e.product << " has no usb-device rule (libusb)";
    }
  }
}

TEST(UdevRules, EveryRuleBelongsToATableEntry) {
  // A rule for a device proprio does not support would widen access for no reason.
  std::string error;
  const std::vector<Rule> rules = load_rules(error);
  ASSERT_TRUE(error.empty()) << error;
  std::size_t granting = 0;
  for (const Rule& r : rules) {
    if (!grants_access(r)) continue;
    ++granting;
    bool known = false;
    for (const pd::DeviceTableEntry& e : pd::device_table()) {
      known |= e.bus == pd::Bus::usb && r.has("ATTRS{idVendor}", "==", hex4(e.vid, false)) &&
               r.has("ATTRS{idProduct}", "==", hex4(e.pid, false));
      known |= e.bus == pd::Bus::bluetooth &&
               r.has("KERNELS", "==", "0005:" + hex4(e.vid, true) + ":" + hex4(e.pid, true) + ".*");
    }
    EXPECT_TRUE(known) << "rule on line " << r.line << " matches no device-table entry";
  }
  EXPECT_GT(granting, 0u) << "no rule grants access: nothing was checked";
}
