#include "proprio/daemon/control_handlers.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>

#include "proprio/daemon/config.hpp"
#include "proprio/shm.h"

namespace proprio::daemon {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kRadToDeg = 57.29577951308232;

json flag_names(std::uint32_t status) {
  static const std::pair<std::uint32_t, const char*> kFlags[] = {
      {PROPRIO_SHM_DEV_CONNECTED, "connected"},         {PROPRIO_SHM_DEV_ORIENTATION_TRACKED, "orientation"},
      {PROPRIO_SHM_DEV_POSITION_TRACKED, "position"},   {PROPRIO_SHM_DEV_POSITION_INFERRED, "position_inferred"},
      {PROPRIO_SHM_DEV_AT_REST, "at_rest"},             {PROPRIO_SHM_DEV_MAG_DISTURBED, "mag_disturbed"},
      {PROPRIO_SHM_DEV_BIAS_CONVERGED, "bias_converged"}, {PROPRIO_SHM_DEV_FAKE, "fake"}};
  json names = json::array();
  for (const auto& [bit, name] : kFlags) {
    if ((status & bit) != 0) names.push_back(name);
  }
  return names;
}

int role_slot(const std::string& role) {
  if (role == "head") return 0;
  if (role == "left hand" || role == "left") return 1;
  if (role == "right hand" || role == "right") return 2;
  return -1;
}

json profile_json(const CommandReply& r) {
  return json{{"height_m", r.height_m},
              {"arm_span_m", r.arm_span_m},
              {"measured_height_m", r.profile.measured_height_m},
              {"measured_wrist_span_m", r.profile.measured_wrist_span_m},
              {"manual_height_m", r.profile.manual_height_m},
              {"manual_wrist_span_m", r.profile.manual_wrist_span_m},
              {"calibrations", r.profile.generation}};
}

// A finite number in [lo, hi] from an optional request field: true and `out` set when present
// and valid, true and `out` untouched when absent, false with `error` = `hint` when bad.
template <typename T>
bool ranged_field(const json& request, const char* key, double lo, double hi, const char* hint, T& out,
                  std::string& error) {
  if (!request.contains(key)) return true;
  const json& v = request[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi) {
    error = std::string("'") + key + "' must be " + hint;
    return false;
  }
  out = v.get<T>();
  return true;
}

bool length_field(const json& request, const char* key, float& out, std::string& error) {
  return ranged_field(request, key, 0.5, 2.6, "a length in metres between 0.5 and 2.6, e.g. 1.75", out, error);
}

bool seconds_field(const json& request, const char* key, double fallback, double& out, std::string& error) {
  out = fallback;
  return ranged_field(request, key, 0.0, 86400.0, "a number of seconds between 0 and 86400", out, error);
}

}  // namespace

struct ControlHandlers::Recording {
  enum class Phase { attaching, recording, detaching, finishing };
  std::unique_ptr<Recorder> recorder;
  Phase phase = Phase::attaching;
  std::uint32_t command_id = 0;  // the attach/detach in flight (0: not submitted yet)
  bool stop_requested = false;
  std::string format;
  Clock::time_point started = Clock::now();
};

ControlHandlers::ControlHandlers(Runtime& runtime, SolverCommands& commands, ControlHandlersOptions options)
    : runtime_(runtime), commands_(commands), options_(std::move(options)), store_(options_.profile_dir) {}

ControlHandlers::~ControlHandlers() = default;

std::optional<CommandReply> ControlHandlers::solver_call(const Command& command, std::string& error) {
  if (stopped_.load()) {
    error = "propriod is stopping; the solver takes no more commands";
    return std::nullopt;
  }
  auto reply = commands_.channel().call(command, options_.solver_timeout_ms);
  if (!reply) {
    error = "the solver did not take the command within " + std::to_string(options_.solver_timeout_ms) +
            " ms (is propriod still starting?)";
  }
  return reply;
}

void ControlHandlers::apply_startup_profile(std::FILE* log) {
  std::string name = store_.active();
  if (name.empty()) name = options_.startup_profile;
  if (name.empty() || store_.dir().empty() || !store_.exists(name)) return;
  std::string error;
  const auto profile = store_.load(name, error);
  if (!profile) {
    std::fprintf(log, "propriod: not applying profile '%s': %s\n", name.c_str(), error.c_str());
    return;
  }
  Command c;
  c.type = CommandType::set_profile;
  c.profile = *profile;
  c.wants_reply = false;  // nobody waits for it: a reply would be parked in the channel for ever
  if (!commands_.channel().submit(c)) return;
  active_ = name;
  std::fprintf(log, "propriod: applying profile '%s' from %s (height %.2f m, wrist span %.2f m)\n", name.c_str(),
               store_.path_of(name).c_str(), static_cast<double>(profile->height_m()),
               static_cast<double>(profile->wrist_span_m()));
}

void ControlHandlers::register_with(ControlServer& server) {
  server.on("devices", [this](const json&) { return devices(); });
  server.on_call("calibrate", [this](ControlRequest& r) { return calibrate(r); });
  server.on("recenter", [this](const json&) { return recenter(); });
  server.on("profile", [this](const json& r) { return profile(r); });
  server.on_call("record", [this](ControlRequest& r) { return record(r); });
}

json ControlHandlers::devices() const {
  const auto status = runtime_.status();
  json list = json::array();
  for (const DeviceInfo& d : runtime_.devices()) {
    const int slot = role_slot(d.role);
    const std::uint32_t flags = slot >= 0 ? status.device_status[static_cast<std::size_t>(slot)] : 0u;
    list.push_back({{"slot", d.slot},
                    {"name", d.name},
                    {"product", d.product},
                    {"serial", d.serial},
                    {"path", d.path},
                    {"role", d.role},
                    {"state", d.state},
                    {"reports", d.reports},
                    {"rejected", d.rejected},
                    {"rate_hz", std::round(d.rate_hz * 10.0) / 10.0},
                    {"connects", d.connects},
                    {"flags", flag_names(flags)},
                    {"last_error", d.last_error}});
  }
  return json{{"devices", list}};
}

std::variant<json, DeferredReply> ControlHandlers::calibrate(ControlRequest& request) {
  const json& r = request.json;
  const std::string kind = r.contains("kind") && r["kind"].is_string() ? r["kind"].get<std::string>() : "tpose";
  std::string error;
  if (kind != "tpose" && kind != "gyro") {
    return control_error("calibrate kind '" + kind + "' is not 'tpose' or 'gyro'");
  }
  double timeout_s = 0;
  if (!seconds_field(r, "timeout_s", kind == "tpose" ? 20.0 : 10.0, timeout_s, error)) return control_error(error);
  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<std::int64_t>(timeout_s * 1000.0));

  if (kind == "gyro") {
    std::optional<DeviceSelector> selector;
    if (r.contains("device")) {
      if (!r["device"].is_string()) return control_error("'device' must be a selector string, e.g. serial:LHR-1");
      selector = parse_device_selector(r["device"].get<std::string>(), error);
      if (!selector) return control_error(error);
    }
    // Which slots count: every connected one, or the one the selector names.
    std::array<bool, 3> wanted{};
    std::size_t matched = 0;
    for (const DeviceInfo& d : runtime_.devices()) {
      const int slot = role_slot(d.role);
      if (slot < 0) continue;
      drivers::DeviceIdentity id;
      id.name = d.name;
      id.product = d.product;
      id.serial = d.serial;
      if (selector && !selector->matches(id)) continue;
      wanted[static_cast<std::size_t>(slot)] = true;
      ++matched;
    }
    if (selector && matched == 0) {
      return control_error("no device matches '" + selector->to_string() + "' (see proprio devices)");
    }
    return DeferredReply{[this, wanted, selector = selector.has_value(), deadline, timeout_s](bool) -> std::optional<json> {
      const auto st = runtime_.status();
      bool all = true;
      std::size_t counted = 0;
      json devices = json::array();
      for (std::size_t i = 0; i < st.device_status.size(); ++i) {
        const std::uint32_t s = st.device_status[i];
        if (selector ? !wanted[i] : (s & PROPRIO_SHM_DEV_CONNECTED) == 0) continue;
        ++counted;
        const bool ready = (s & PROPRIO_SHM_DEV_AT_REST) != 0 && (s & PROPRIO_SHM_DEV_BIAS_CONVERGED) != 0;
        all = all && ready;
        static const char* const kRole[] = {"head", "left hand", "right hand"};
        const auto& b = st.gyro_bias_radps[i];
        devices.push_back({{"role", kRole[i]}, {"at_rest", (s & PROPRIO_SHM_DEV_AT_REST) != 0},
                           {"bias_converged", (s & PROPRIO_SHM_DEV_BIAS_CONVERGED) != 0},
                           {"gyro_bias_dps", {b[0] * kRadToDeg, b[1] * kRadToDeg, b[2] * kRadToDeg}}});
      }
      if (counted > 0 && all) {
        return json{{"kind", "gyro"}, {"devices", devices},
                    {"note", "the learned biases are kept per serial in the state directory at stop"}};
      }
      if (stopped_.load()) return control_error("propriod stopped before the devices were at rest");
      if (Clock::now() >= deadline) {
        char text[160];
        std::snprintf(text, sizeof text, "devices not at rest within %.0f s: put them down and keep them still",
                      timeout_s);
        return control_error(text);
      }
      return std::nullopt;
    }};
  }

  // tpose with manual values: set the profile directly.
  float height = 0.0f, span = 0.0f;
  if (!length_field(r, "height_m", height, error) || !length_field(r, "arm_span_m", span, error)) {
    return control_error(error);
  }
  if (height > 0.0f || span > 0.0f) {
    Command get;
    get.type = CommandType::get_profile;
    auto now = solver_call(get, error);
    if (!now) return control_error(error);
    Command set;
    set.type = CommandType::set_profile;
    set.profile = now->profile;
    if (height > 0.0f) set.profile.manual_height_m = height;
    if (span > 0.0f) set.profile.manual_wrist_span_m = span;
    auto done = solver_call(set, error);
    if (!done) return control_error(error);
    std::fprintf(stderr, "propriod: body set by hand: height %.2f m, arm span %.2f m\n",
                 static_cast<double>(done->height_m), static_cast<double>(done->arm_span_m));
    json reply = profile_json(*done);
    reply["kind"] = "tpose";
    reply["manual"] = true;
    return reply;
  }

  // The next held T-pose: wait for the solver's calibration count to move.
  CalibrationNews before;
  commands_.calibrations.load(before);
  const std::uint64_t baseline = before.count;
  return DeferredReply{[this, baseline, deadline, timeout_s](bool) -> std::optional<json> {
    CalibrationNews news;
    if (commands_.calibrations.load(news) && news.count > baseline) {
      std::fprintf(stderr, "propriod: T-pose calibration: height %.2f m, arm span %.2f m\n",
                   static_cast<double>(news.model_height_m), static_cast<double>(news.model_arm_span_m));
      return json{{"kind", "tpose"},
                  {"height_m", news.model_height_m},
                  {"arm_span_m", news.model_arm_span_m},
                  {"measured_height_m", news.height_m},
                  {"measured_wrist_span_m", news.wrist_span_m}};
    }
    if (stopped_.load()) return control_error("propriod stopped before a T-pose was held");
    if (Clock::now() >= deadline) {
      char text[160];
      std::snprintf(text, sizeof text, "no T-pose held within %.0f s: stand straight, arms out, still for 1 s",
                    timeout_s);
      return control_error(text);
    }
    return std::nullopt;
  }};
}

json ControlHandlers::recenter() {
  Command c;
  c.type = CommandType::recenter;
  std::string error;
  const auto reply = solver_call(c, error);
  if (!reply) return control_error(error);
  if (!reply->ok) return control_error("no headset pose yet: recenter needs the headset tracked (see proprio devices)");
  std::fprintf(stderr, "propriod: recentered: heading %.1f deg is now forward, floor point %.2f %.2f m is the origin\n",
               static_cast<double>(reply->yaw_rad) * kRadToDeg, static_cast<double>(reply->origin_m.x),
               static_cast<double>(reply->origin_m.z));
  return json{{"yaw_deg", static_cast<double>(reply->yaw_rad) * kRadToDeg},
              {"origin_m", {reply->origin_m.x, reply->origin_m.y, reply->origin_m.z}}};
}

json ControlHandlers::profile(const json& r) {
  const std::string action = r.contains("action") && r["action"].is_string() ? r["action"].get<std::string>() : "get";
  const bool named = action == "set" || action == "save";
  std::string name, error;
  if (named) {
    if (!r.contains("name") || !r["name"].is_string()) return control_error("profile " + action + " needs a name");
    name = r["name"].get<std::string>();
    if (!ProfileStore::valid_name(name, error)) return control_error(error);
  }
  if (action == "list") {
    json out{{"profiles", store_.list()}, {"active", active_}, {"dir", store_.dir()}};
    if (store_.dir().empty()) out["note"] = "profiles are not kept: propriod runs without a state directory";
    return out;
  }
  if (action == "get") {
    Command c;
    c.type = CommandType::get_profile;
    const auto reply = solver_call(c, error);
    if (!reply) return control_error(error);
    json out = profile_json(*reply);
    out["profile"] = active_.empty() ? std::string("(none saved)") : active_;
    return out;
  }
  if (action == "save") {
    Command c;
    c.type = CommandType::get_profile;
    const auto reply = solver_call(c, error);
    if (!reply) return control_error(error);
    if (!store_.save(name, reply->profile, error) || !store_.set_active(name, error)) return control_error(error);
    active_ = name;
    std::fprintf(stderr, "propriod: profile '%s' saved to %s\n", name.c_str(), store_.path_of(name).c_str());
    json out = profile_json(*reply);
    out["profile"] = name;
    out["saved"] = store_.path_of(name);
    return out;
  }
  if (action == "set") {
    const auto loaded = store_.load(name, error);
    if (!loaded) return control_error(error);
    Command c;
    c.type = CommandType::set_profile;
    c.profile = *loaded;
    const auto reply = solver_call(c, error);
    if (!reply) return control_error(error);
    if (!store_.set_active(name, error)) return control_error(error);
    active_ = name;
    std::fprintf(stderr, "propriod: profile '%s' applied (height %.2f m, arm span %.2f m)\n", name.c_str(),
                 static_cast<double>(reply->height_m), static_cast<double>(reply->arm_span_m));
    json out = profile_json(*reply);
    out["profile"] = name;
    return out;
  }
  return control_error("profile action '" + action + "' is not one of: get, list, set NAME, save NAME");
}

std::variant<json, DeferredReply> ControlHandlers::record(ControlRequest& request) {
  const json& r = request.json;
  const std::string action = r.contains("action") && r["action"].is_string() ? r["action"].get<std::string>() : "start";
  if (action == "stop") {
    if (!recording_) return control_error("no recording is running");
    recording_->stop_requested = true;
    return json{{"stopping", true}};
  }
  if (action != "start") return control_error("record action '" + action + "' is not 'start' or 'stop'");
  const int fd = request.take_fd();
  const auto refuse = [&](const std::string& why) {
    if (fd >= 0) ::close(fd);
    return control_error(why);
  };
  if (recording_) return refuse("a recording is already running; stop it first (proprio record --stop)");
  if (stopped_.load()) return refuse("propriod is stopping; nothing more to record");
  const std::string format =
      r.contains("format") && r["format"].is_string() ? r["format"].get<std::string>() : "joints-csv";
  RecordFormat fmt{};
  if (!parse_record_format(format, fmt)) return refuse("record format '" + format + "' is not 'bvh' or 'joints-csv'");
  double seconds = 0;
  std::string error;
  if (!seconds_field(r, "seconds", 0.0, seconds, error)) return refuse(error);
  auto opened = Recorder::open(fd, fmt, seconds, error);  // owns fd from here
  if (!opened) return control_error(error);
  auto rec = std::make_shared<Recording>();
  rec->recorder = std::move(opened);
  rec->format = format;
  recording_ = rec;
  std::fprintf(stderr, "propriod: recording %s for pid %d\n", format.c_str(), static_cast<int>(request.peer_pid));

  return DeferredReply{[this, rec](bool client_gone) -> std::optional<json> {
    using Phase = Recording::Phase;
    Recorder& recorder = *rec->recorder;
    const bool stopped = stopped_.load();
    if (rec->phase == Phase::attaching) {
      if (stopped) {
        rec->phase = Phase::finishing;  // the solver is gone: nothing holds the recorder
      } else if (rec->command_id == 0) {
        Command c;
        c.type = CommandType::attach_recorder;
        c.recorder = &recorder;
        if (auto id = commands_.channel().submit(c)) rec->command_id = *id;
      } else if (commands_.channel().take(rec->command_id)) {
        rec->command_id = 0;
        rec->phase = Phase::recording;
      }
    }
    if (rec->phase == Phase::recording) {
      if (stopped) {
        rec->phase = Phase::finishing;
      } else if (client_gone || rec->stop_requested || recorder.duration_reached()) {
        rec->phase = Phase::detaching;
      }
    }
    if (rec->phase == Phase::detaching) {
      if (stopped) {
        rec->phase = Phase::finishing;
      } else if (rec->command_id == 0) {
        Command c;
        c.type = CommandType::detach_recorder;
        if (auto id = commands_.channel().submit(c)) rec->command_id = *id;
      } else if (commands_.channel().take(rec->command_id)) {
        rec->phase = Phase::finishing;  // the solver let go: the recorder is ours alone
      }
    }
    if (rec->phase != Phase::finishing) return std::nullopt;
    recorder.finish();
    if (!recorder.done()) return std::nullopt;
    if (recording_ == rec) recording_.reset();
    const auto frames = recorder.frames_written();
    const auto dropped = recorder.dropped();
    std::fprintf(stderr, "propriod: recording ended: %llu frames (%llu dropped)%s%s\n",
                 static_cast<unsigned long long>(frames), static_cast<unsigned long long>(dropped),
                 recorder.error().empty() ? "" : ": ", recorder.error().c_str());
    if (!recorder.error().empty()) {
      json failed = control_error("recording failed after " + std::to_string(frames) + " frames: " + recorder.error());
      failed["frames"] = frames;  // the file keeps what was written
      failed["dropped"] = dropped;
      return failed;
    }
    return json{{"frames", frames}, {"dropped", dropped}, {"format", rec->format},
                {"ended", stopped ? "propriod's source ended" : rec->stop_requested ? "stopped" : "duration reached"}};
  }};
}

}  // namespace proprio::daemon
