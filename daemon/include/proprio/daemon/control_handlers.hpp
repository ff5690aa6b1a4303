// What propriod answers on its control socket besides "status": devices, calibrate,
// recenter, profile and record (docs/control.md). Handlers run on the control server's
// thread and reach the solver only through SolverCommands (lock-free queues).
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "proprio/daemon/commands.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/daemon/profile_store.hpp"
#include "proprio/daemon/runtime.hpp"

namespace proprio::daemon {

struct ControlHandlersOptions {
  std::string profile_dir;      // empty: profiles are not kept
  std::string startup_profile;  // [paths] profile: used when <profile_dir>/active names none
  int solver_timeout_ms = 1000;  // how long a handler waits for the solver's reply
};

class ControlHandlers {
 public:
  ControlHandlers(Runtime& runtime, SolverCommands& commands, ControlHandlersOptions options);
  ~ControlHandlers();
  ControlHandlers(const ControlHandlers&) = delete;
  ControlHandlers& operator=(const ControlHandlers&) = delete;

  // Queues the active profile for the solver's first tick, if its file exists (one log line).
  // Fire and forget: the solver sends no reply, so none is left for a later command to meet.
  void apply_startup_profile(std::FILE* log);
  // devices, calibrate, recenter, profile, record.
  void register_with(ControlServer& server);
  // The solver loop has ended (any thread): recordings finish, waits give up.
  void runtime_stopped() noexcept { stopped_.store(true); }

  struct Recording;  // one `proprio record` in progress

 private:
  nlohmann::json devices() const;
  std::variant<nlohmann::json, DeferredReply> calibrate(ControlRequest& request);
  nlohmann::json recenter();
  nlohmann::json profile(const nlohmann::json& request);
  std::variant<nlohmann::json, DeferredReply> record(ControlRequest& request);
  std::optional<CommandReply> solver_call(const Command& command, std::string& error);

  Runtime& runtime_;
  SolverCommands& commands_;
  ControlHandlersOptions options_;
  ProfileStore store_;
  std::string active_;  // the profile name in use ("" before any is applied)
  std::atomic<bool> stopped_{false};
  std::shared_ptr<Recording> recording_;
};

}  // namespace proprio::daemon
