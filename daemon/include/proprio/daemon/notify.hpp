// The service manager's side channel (sd_notify): READY=1 once devices are enumerated and the
// ring is live, STATUS= for `systemctl status`, STOPPING=1 on shutdown, WATCHDOG=1 pings.
// Every call is a no-op returning false when not run by systemd (no $NOTIFY_SOCKET).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace proprio::daemon {

class Notifier {
 public:
  bool ready();
  bool status(std::string_view text);  // one line; newlines are replaced by spaces
  bool stopping();
  bool reloading();                    // RELOADING=1; call ready() again when the reload is done
  bool watchdog();

  // How often to ping: half of WatchdogSec= (what systemd recommends), or nullopt when the
  // unit has no watchdog or it is meant for another process.
  [[nodiscard]] static std::optional<std::int64_t> watchdog_interval_ns();
};

// Pings the watchdog from a periodic loop (the solver tick) at most once per interval, so the
// loop itself proves the daemon is alive. Not copyable: one per loop.
class WatchdogPinger {
 public:
  explicit WatchdogPinger(std::optional<std::int64_t> interval_ns = Notifier::watchdog_interval_ns())
      : interval_ns_(interval_ns) {}

  // Cheap when no ping is due: a compare. Returns true when it pinged.
  bool tick(std::int64_t now_ns) {
    if (!interval_ns_ || now_ns < next_ns_) return false;
    next_ns_ = now_ns + *interval_ns_;
    return notifier_.watchdog();
  }
  [[nodiscard]] bool enabled() const { return interval_ns_.has_value(); }

 private:
  std::optional<std::int64_t> interval_ns_;
  std::int64_t next_ns_ = 0;
  Notifier notifier_;
};

}  // namespace proprio::daemon
