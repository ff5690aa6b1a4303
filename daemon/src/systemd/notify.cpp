#include "proprio/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <string>

namespace proprio::daemon {
namespace {
bool send(const std::string& message) {
  // sd_notify: > 0 sent, 0 no $NOTIFY_SOCKET, < 0 error. Keep the variables for child restarts.
  return sd_notify(0, message.c_str()) > 0;
}
}  // namespace

bool Notifier::ready() { return send("READY=1"); }
bool Notifier::stopping() { return send("STOPPING=1"); }
bool Notifier::reloading() { return send("RELOADING=1"); }
bool Notifier::watchdog() { return send("WATCHDOG=1"); }

bool Notifier::status(std::string_view text) {
  std::string line = "STATUS=";
  for (const char c : text) line += (c == '\n' || c == '\r') ? ' ' : c;
  return send(line);
}

std::optional<std::int64_t> Notifier::watchdog_interval_ns() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return std::nullopt;
  return static_cast<std::int64_t>(usec) * 1000 / 2;
}

}  // namespace proprio::daemon
