#include "proprio/daemon/signals.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

namespace proprio::daemon {
namespace {
sigset_t handled() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}
}  // namespace

SignalEvents::SignalEvents() {
  const sigset_t set = handled();
  if (pthread_sigmask(SIG_BLOCK, &set, &saved_mask_) != 0) return;
  fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
}

SignalEvents::~SignalEvents() {
  if (fd_ >= 0) ::close(fd_);
  pthread_sigmask(SIG_SETMASK, &saved_mask_, nullptr);
}

std::optional<SignalEvent> SignalEvents::wait(int timeout_ms) {
  if (fd_ < 0) return std::nullopt;
  for (;;) {
    signalfd_siginfo info{};
    const ssize_t n = ::read(fd_, &info, sizeof info);
    if (n == static_cast<ssize_t>(sizeof info)) {
      return info.ssi_signo == SIGHUP ? SignalEvent::reload : SignalEvent::stop;
    }
    if (n < 0 && errno == EINTR) continue;
    if (timeout_ms == 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    timeout_ms = 0;  // something is pending now; read it once more
  }
}

}  // namespace proprio::daemon
