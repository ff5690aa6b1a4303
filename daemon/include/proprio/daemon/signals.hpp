// SIGTERM/SIGINT (stop) and SIGHUP (reload the configuration) as events on a file descriptor
// (signalfd), so the main loop poll()s them instead of doing work in a signal handler.
#pragma once

#include <csignal>
#include <optional>

namespace proprio::daemon {

enum class SignalEvent { stop, reload };

class SignalEvents {
 public:
  // Blocks SIGTERM, SIGINT and SIGHUP in the calling thread. Create it in main() before any
  // other thread starts, so every thread inherits the mask and only the fd sees the signals.
  SignalEvents();
  ~SignalEvents();  // restores the previous mask of the creating thread
  SignalEvents(const SignalEvents&) = delete;
  SignalEvents& operator=(const SignalEvents&) = delete;

  [[nodiscard]] bool valid() const { return fd_ >= 0; }
  [[nodiscard]] int fd() const { return fd_; }  // readable when a signal is pending

  // The next pending event, waiting at most timeout_ms (0: just look, -1: forever).
  [[nodiscard]] std::optional<SignalEvent> wait(int timeout_ms);

 private:
  int fd_ = -1;
  sigset_t saved_mask_{};
};

}  // namespace proprio::daemon
