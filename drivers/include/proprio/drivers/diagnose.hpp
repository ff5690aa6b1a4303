// What is wrong with a plugged-in device, as one line a person can act on. diagnose() is
// pure (enumerated info + access result + rule presence in, text out) so every message is
// unit-tested without hardware; check_access()/find_rules() gather its inputs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/drivers/enumerate.hpp"

namespace proprio::drivers {

// Result of trying to open the node the way a session would (O_RDWR).
struct AccessCheck {
  bool can_read = false;
  bool can_write = false;
  int open_errno = 0;  // errno of the failed O_RDWR open; 0 when it succeeded
};

// Where the udev rule file was found (empty when nowhere).
struct RuleCheck {
  std::string installed_path;
};

enum class Verdict : std::uint8_t {
  ready,           // supported, decodable, openable
  no_permission,   // supported but this user cannot open it read/write
  gone,            // the node vanished while being checked
  no_decoder,      // recognised device/function that proprio does not stream from
  other_function,  // a known device's interface that is not the one proprio reads
  unsupported,     // not in the device table
};

struct Diagnosis {
  Verdict verdict = Verdict::unsupported;
  std::string line;  // one line, starts with the node name ("hidraw3 ...")
};

inline constexpr std::string_view kRulesFileName = "70-proprio.rules";

Diagnosis diagnose(const EnumeratedDevice& device, const AccessCheck& access, const RuleCheck& rules,
                   unsigned uid);

// The line printed when no supported device is plugged in.
std::string no_supported_device_line(std::size_t hidraw_nodes_seen);

// Opens `devnode` O_RDWR (then closes it), falling back to a read-only probe.
AccessCheck check_access(const std::string& devnode) noexcept;

// The standard udev rule directories, in udev's priority order.
std::span<const std::string_view> default_rule_dirs() noexcept;
// Looks for kRulesFileName in `dirs`.
RuleCheck find_rules(std::span<const std::string_view> dirs);

}  // namespace proprio::drivers
