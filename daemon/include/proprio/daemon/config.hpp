// propriod's configuration: what the TOML file may say, its defaults, and the loader that
// either returns a complete Config or every problem it found (never a half-built one).
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/drivers/device.hpp"

namespace proprio::daemon {

// One entry of [devices] use/ignore: "28de:2000" (VID:PID, hex), "serial:ABC" or "name:index-hmd".
struct DeviceSelector {
  enum class Kind : std::uint8_t { vid_pid, serial, name };
  Kind kind = Kind::vid_pid;
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  std::string text;  // serial or name (matches DeviceIdentity::name or ::product)

  [[nodiscard]] bool matches(const drivers::DeviceIdentity& device) const;
  [[nodiscard]] std::string to_string() const;
};

// Parses one selector; on failure returns nullopt and says why in `error`.
[[nodiscard]] std::optional<DeviceSelector> parse_device_selector(std::string_view text,
                                                                  std::string& error);

struct DeviceFilter {
  std::vector<DeviceSelector> use;     // empty: every supported device
  std::vector<DeviceSelector> ignore;  // wins over `use`

  [[nodiscard]] bool accepts(const drivers::DeviceIdentity& device) const;
};

struct SolverConfig {
  int rate_hz = 500;
  bool realtime = false;      // ask for SCHED_FIFO on the hot threads (needs CAP_SYS_NICE/RLIMIT_RTPRIO)
  int realtime_priority = 10; // 1..99, only used when realtime
};

struct ShmConfig {
  std::string name = "proprio";  // POSIX shm name without the leading '/'
  std::uint32_t mode = 0644;     // file mode of /dev/shm/<name>
  std::string group;             // owning group of the segment; empty: the daemon's group
};

struct PathsConfig {
  std::string state_dir;    // gyro biases etc.; default $STATE_DIRECTORY or /var/lib/proprio
  std::string profile_dir;  // calibration profiles; default <state_dir>/profiles
  std::string profile = "default";  // profile loaded at start
};

struct ControlConfig {
  std::string socket;        // default: see default_control_socket_path()
  std::string group;         // members may use the socket besides root and the daemon's user
  std::uint32_t mode = 0660; // file mode of the socket
};

struct FakeConfig {
  bool enabled = false;
  std::string scenario;     // built-in fake motion (exclusive with replay)
  std::string replay;       // BVH clip to replay through the fake transport
  std::uint64_t seed = 0;
  bool deterministic = false;  // as fast as possible, seeded, no wall-clock pacing
};

struct Config {
  DeviceFilter devices;
  SolverConfig solver;
  ShmConfig shm;
  PathsConfig paths;
  ControlConfig control;
  FakeConfig fake;
};

// The defaults, with the environment-dependent paths filled in (STATE_DIRECTORY,
// RUNTIME_DIRECTORY, XDG_RUNTIME_DIR, effective uid).
[[nodiscard]] Config default_config();

struct ConfigError {
  std::string file;
  int line = 0;    // 1-based; 0 when the problem is the file itself
  int column = 0;  // 1-based; 0 when unknown
  std::string message;

  // "file:line:column: message" (or "file: message").
  [[nodiscard]] std::string to_string() const;
};

struct ConfigResult {
  std::optional<Config> config;     // set only when errors is empty
  std::vector<ConfigError> errors;  // in file order

  [[nodiscard]] bool ok() const { return config.has_value(); }
};

[[nodiscard]] ConfigResult load_config(const std::string& path);
[[nodiscard]] ConfigResult parse_config(std::string_view text, const std::string& name_for_errors);

// `propriod --check-config FILE`: prints "FILE: OK" to out, or every error to err.
// Returns 0 when valid, 2 otherwise.
int check_config(const std::string& path, std::FILE* out, std::FILE* err);
int check_config_main(const std::string& path);

}  // namespace proprio::daemon
