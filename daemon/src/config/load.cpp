// The TOML loader: walks the document against the schema below, collects every problem with
// its line and column and a fix, and only then hands out a Config.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <span>
#include <toml++/toml.h>

#include "proprio/daemon/config.hpp"
#include "suggest.hpp"

namespace proprio::daemon {
namespace {

using namespace std::string_view_literals;

constexpr std::array kSections = {"devices"sv, "solver"sv, "shm"sv, "paths"sv, "control"sv, "fake"sv};
constexpr std::array kDevicesKeys = {"use"sv, "ignore"sv};
constexpr std::array kSolverKeys = {"rate_hz"sv, "realtime"sv, "realtime_priority"sv};
constexpr std::array kShmKeys = {"name"sv, "mode"sv, "group"sv};
constexpr std::array kPathsKeys = {"state_dir"sv, "profile_dir"sv, "profile"sv};
constexpr std::array kControlKeys = {"socket"sv, "group"sv, "mode"sv};
constexpr std::array kFakeKeys = {"enabled"sv, "scenario"sv, "replay"sv, "seed"sv, "deterministic"sv};

std::span<const std::string_view> keys_of(std::string_view section) {
  if (section == "devices") return kDevicesKeys;
  if (section == "solver") return kSolverKeys;
  if (section == "shm") return kShmKeys;
  if (section == "paths") return kPathsKeys;
  if (section == "control") return kControlKeys;
  return kFakeKeys;
}

std::string_view type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (const auto w : words) out += (out.empty() ? "" : ", ") + std::string(w);
  return out;
}

class Reader {
 public:
  Reader(std::string file, std::vector<ConfigError>& errors) : file_(std::move(file)), errors_(errors) {}

  void error(const toml::source_region& where, std::string message) {
    errors_.push_back({file_, static_cast<int>(where.begin.line), static_cast<int>(where.begin.column),
                       std::move(message)});
  }

  // Unknown keys are errors: a misspelt key silently ignored is a setting silently lost.
  void check_keys(const toml::table& table, std::string_view section) {
    const auto known = keys_of(section);
    for (auto&& [key, node] : table) {
      const std::string_view k = key.str();
      if (std::find(known.begin(), known.end(), k) != known.end()) continue;
      std::string msg = "unknown key '" + std::string(k) + "' in [" + std::string(section) + "]";
      const std::string guess = config_detail::closest_key(k, section, known);
      if (!guess.empty()) {
        msg += "; did you mean '" + guess + "'?";
      } else {
        msg += "; valid keys are " + join(known);
      }
      error(key.source(), std::move(msg));
    }
  }

  void check_sections(const toml::table& root) {
    for (auto&& [key, node] : root) {
      const std::string_view k = key.str();
      if (std::find(kSections.begin(), kSections.end(), k) != kSections.end()) {
        if (!node.is_table()) {
          error(key.source(), "'" + std::string(k) + "' must be a section ([" + std::string(k) +
                                  "]), not " + std::string(type_name(node.type())));
        }
        continue;
      }
      std::string msg = "unknown key '" + std::string(k) + "' at the top level";
      if (const std::string home = section_holding(k); !home.empty()) {
        msg += "; it belongs in [" + home + "]";
      } else if (const std::string guess = config_detail::closest_key(k, "", kSections); !guess.empty()) {
        msg += "; did you mean [" + guess + "]?";
      } else {
        msg += "; valid sections are " + join(kSections);
      }
      error(key.source(), std::move(msg));
    }
  }

  const toml::table* section(const toml::table& root, std::string_view name) {
    const toml::table* t = root.get_as<toml::table>(name);
    if (t != nullptr) check_keys(*t, name);
    return t;
  }

  // Each reader leaves `out` untouched when the key is absent or wrong.
  void get_bool(const toml::table* t, std::string_view sec, std::string_view key, bool& out) {
    const toml::node* n = find(t, key);
    if (n == nullptr) return;
    if (const auto* b = n->as_boolean()) {
      out = b->get();
      return;
    }
    wrong_type(*n, sec, key, "a boolean", std::string(key) + " = true");
  }

  void get_int(const toml::table* t, std::string_view sec, std::string_view key, std::int64_t lo,
               std::int64_t hi, std::int64_t example, std::int64_t& out) {
    const toml::node* n = find(t, key);
    if (n == nullptr) return;
    const auto* i = n->as_integer();
    if (i == nullptr) {
      wrong_type(*n, sec, key, "an integer", std::string(key) + " = " + std::to_string(example));
      return;
    }
    if (i->get() < lo || i->get() > hi) {
      error(n->source(), "'" + std::string(key) + "' in [" + std::string(sec) + "] is " +
                             std::to_string(i->get()) + ", outside " + std::to_string(lo) + ".." +
                             std::to_string(hi) + "; e.g. " + std::string(key) + " = " +
                             std::to_string(example));
      return;
    }
    out = i->get();
  }

  // Returns the node so callers can point at it when validating the value further.
  const toml::node* get_string(const toml::table* t, std::string_view sec, std::string_view key,
                               std::string_view example, std::string& out) {
    const toml::node* n = find(t, key);
    if (n == nullptr) return nullptr;
    if (const auto* s = n->as_string()) {
      out = s->get();
      return n;
    }
    wrong_type(*n, sec, key, "a string", std::string(key) + " = \"" + std::string(example) + "\"");
    return nullptr;
  }

  // File modes: 0o644 (TOML octal) or "0644". A decimal 644 is caught by the range check.
  void get_mode(const toml::table* t, std::string_view sec, std::string_view key, std::uint32_t& out) {
    const toml::node* n = find(t, key);
    if (n == nullptr) return;
    std::int64_t value = -1;
    if (const auto* i = n->as_integer()) {
      value = i->get();
    } else if (const auto* s = n->as_string()) {
      const std::string& text = s->get();
      const bool octal = !text.empty() && text.size() <= 4 &&
                         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '7'; });
      value = octal ? std::stoll(text, nullptr, 8) : -1;
    } else {
      wrong_type(*n, sec, key, "a file mode", std::string(key) + " = 0o644");
      return;
    }
    if (value < 0 || value > 0777) {
      error(n->source(), "'" + std::string(key) + "' in [" + std::string(sec) +
                             "] is not a file mode; write it in octal, e.g. " + std::string(key) +
                             " = 0o644 or " + std::string(key) + " = \"0644\"");
      return;
    }
    if ((value & 0600) != 0600) {
      error(n->source(), "'" + std::string(key) + "' in [" + std::string(sec) +
                             "] must let the owner read and write (0o600 bits), e.g. 0o644");
      return;
    }
    out = static_cast<std::uint32_t>(value);
  }

  void get_selectors(const toml::table* t, std::string_view sec, std::string_view key,
                     std::vector<DeviceSelector>& out) {
    const toml::node* n = find(t, key);
    if (n == nullptr) return;
    const auto* array = n->as_array();
    if (array == nullptr) {
      wrong_type(*n, sec, key, "an array of strings", std::string(key) + " = [\"28de:2000\"]");
      return;
    }
    for (const toml::node& item : *array) {
      const auto* s = item.as_string();
      if (s == nullptr) {
        error(item.source(), "entries of '" + std::string(key) + "' in [" + std::string(sec) +
                                 "] must be strings, not " + std::string(type_name(item.type())) +
                                 "; e.g. \"28de:2000\", \"serial:LHR-1234\" or \"name:index-hmd\"");
        continue;
      }
      std::string why;
      if (auto selector = parse_device_selector(s->get(), why)) {
        out.push_back(std::move(*selector));
      } else {
        error(item.source(), why);
      }
    }
  }

 private:
  static const toml::node* find(const toml::table* t, std::string_view key) {
    return t == nullptr ? nullptr : t->get(key);
  }

  void wrong_type(const toml::node& n, std::string_view sec, std::string_view key, std::string_view want,
                  const std::string& example) {
    error(n.source(), "'" + std::string(key) + "' in [" + std::string(sec) + "] must be " +
                          std::string(want) + ", not " + std::string(type_name(n.type())) + "; e.g. " +
                          example);
  }

  static std::string section_holding(std::string_view key) {
    for (const auto sec : kSections) {
      const auto keys = keys_of(sec);
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) return std::string(sec);
    }
    return {};
  }

  std::string file_;
  std::vector<ConfigError>& errors_;
};

bool valid_shm_name(std::string_view name) {
  return !name.empty() && name.size() <= 200 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  }) && name != "." && name != "..";
}

void read_document(const toml::table& root, Reader& r, Config& c) {
  r.check_sections(root);

  const toml::table* dev = r.section(root, "devices");
  r.get_selectors(dev, "devices", "use", c.devices.use);
  r.get_selectors(dev, "devices", "ignore", c.devices.ignore);

  const toml::table* solver = r.section(root, "solver");
  std::int64_t rate = c.solver.rate_hz;
  r.get_int(solver, "solver", "rate_hz", 10, 4000, 500, rate);
  c.solver.rate_hz = static_cast<int>(rate);
  r.get_bool(solver, "solver", "realtime", c.solver.realtime);
  std::int64_t prio = c.solver.realtime_priority;
  r.get_int(solver, "solver", "realtime_priority", 1, 99, 10, prio);
  c.solver.realtime_priority = static_cast<int>(prio);

  const toml::table* shm = r.section(root, "shm");
  if (const auto* n = r.get_string(shm, "shm", "name", "proprio", c.shm.name);
      n != nullptr && !valid_shm_name(c.shm.name)) {
    r.error(n->source(), "'name' in [shm] must be 1..200 characters of A-Z a-z 0-9 . _ - "
                         "(no '/'); e.g. name = \"proprio\"");
  }
  r.get_mode(shm, "shm", "mode", c.shm.mode);
  if (const auto* n = shm == nullptr ? nullptr : shm->get("mode"); n != nullptr && (c.shm.mode & 0002) != 0) {
    r.error(n->source(), "'mode' in [shm] must not be world-writable: any process could corrupt the "
                         "ring; e.g. mode = 0o644");
  }
  r.get_string(shm, "shm", "group", "proprio", c.shm.group);

  const toml::table* paths = r.section(root, "paths");
  for (const auto key : {"state_dir"sv, "profile_dir"sv}) {
    std::string& out = key == "state_dir" ? c.paths.state_dir : c.paths.profile_dir;
    if (const auto* n = r.get_string(paths, "paths", key, "/var/lib/proprio", out);
        n != nullptr && !out.starts_with('/')) {
      r.error(n->source(), "'" + std::string(key) + "' in [paths] must be an absolute path, e.g. \"/var/lib/proprio\"");
    }
  }
  if (paths != nullptr && paths->get("state_dir") != nullptr && paths->get("profile_dir") == nullptr) {
    c.paths.profile_dir = c.paths.state_dir + "/profiles";
  }
  if (const auto* n = r.get_string(paths, "paths", "profile", "default", c.paths.profile);
      n != nullptr && (c.paths.profile.empty() || c.paths.profile.find('/') != std::string::npos ||
                       c.paths.profile.starts_with('.'))) {
    r.error(n->source(), "'profile' in [paths] is a profile name, not a path (no '/', not empty, "
                         "no leading '.'); e.g. profile = \"default\"");
  }

  const toml::table* control = r.section(root, "control");
  if (const auto* n = r.get_string(control, "control", "socket", "/run/proprio/control", c.control.socket)) {
    if (!c.control.socket.starts_with('/')) {
      r.error(n->source(), "'socket' in [control] must be an absolute path, e.g. \"/run/proprio/control\"");
    } else if (c.control.socket.size() >= sizeof(sockaddr_un::sun_path)) {
      r.error(n->source(), "'socket' in [control] is " + std::to_string(c.control.socket.size()) +
                               " bytes; Unix socket paths must be shorter than " +
                               std::to_string(sizeof(sockaddr_un::sun_path)));
    }
  }
  r.get_string(control, "control", "group", "proprio", c.control.group);
  r.get_mode(control, "control", "mode", c.control.mode);

  const toml::table* fake = r.section(root, "fake");
  r.get_bool(fake, "fake", "enabled", c.fake.enabled);
  r.get_string(fake, "fake", "scenario", "walk", c.fake.scenario);
  const toml::node* replay = r.get_string(fake, "fake", "replay", "/path/to/clip.bvh", c.fake.replay);
  std::int64_t seed = 0;
  r.get_int(fake, "fake", "seed", 0, INT64_MAX, 1, seed);
  c.fake.seed = static_cast<std::uint64_t>(seed);
  r.get_bool(fake, "fake", "deterministic", c.fake.deterministic);
  if (replay != nullptr && !c.fake.replay.empty()) {
    if (!c.fake.scenario.empty()) {
      r.error(replay->source(), "[fake] sets both 'scenario' and 'replay'; keep one of them");
    } else if (::access(c.fake.replay.c_str(), R_OK) != 0) {
      r.error(replay->source(), "cannot read replay clip '" + c.fake.replay + "': " + std::strerror(errno));
    }
  }
}

}  // namespace

ConfigResult parse_config(std::string_view text, const std::string& name_for_errors) {
  ConfigResult result;
  toml::table root;
  try {
    root = toml::parse(text, name_for_errors);
  } catch (const toml::parse_error& e) {
    // toml++ stops at the first syntax error; there is nothing sound to check after it.
    result.errors.push_back({name_for_errors, static_cast<int>(e.source().begin.line),
                             static_cast<int>(e.source().begin.column),
                             "syntax error: " + std::string(e.description())});
    return result;
  }
  Config config = default_config();
  Reader reader(name_for_errors, result.errors);
  read_document(root, reader, config);
  std::stable_sort(result.errors.begin(), result.errors.end(), [](const ConfigError& a, const ConfigError& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (result.errors.empty()) result.config = std::move(config);
  return result;
}

ConfigResult load_config(const std::string& path) {
  ConfigResult result;
  const auto fail = [&](int why) {
    result.errors.push_back({path, 0, 0, std::string("cannot read the configuration file: ") + std::strerror(why) +
                                             "; check the path and its permissions (propriod --config FILE)"});
    return result;
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int why = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
    ::close(fd);
    return fail(why);
  }
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int why = errno;
      ::close(fd);
      return fail(why);
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return parse_config(text, path);
}

}  // namespace proprio::daemon
