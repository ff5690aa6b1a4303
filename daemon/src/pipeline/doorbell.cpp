#include "proprio/daemon/doorbell.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <climits>

namespace proprio::daemon {

namespace {

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

void Doorbell::ring() noexcept {
  seq_.fetch_add(1, std::memory_order_seq_cst);
  // Dekker with wait(): either the waiter sees the new seq before sleeping, or we see it waiting.
  if (waiting_.load(std::memory_order_seq_cst) != 0) {
    ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&seq_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
  }
}

bool Doorbell::wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  for (;;) {
    waiting_.store(1, std::memory_order_seq_cst);
    const std::uint32_t s = seq_.load(std::memory_order_seq_cst);
    if (s != seen) {
      waiting_.store(0, std::memory_order_relaxed);
      return true;
    }
    if (now_ns() >= deadline_ns) {
      waiting_.store(0, std::memory_order_relaxed);
      return false;
    }
    // FUTEX_WAIT_BITSET takes an absolute CLOCK_MONOTONIC deadline; it returns at once when
    // seq_ no longer holds `s` (a ring slipped in between).
    ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&seq_), FUTEX_WAIT_BITSET_PRIVATE, s, &deadline, nullptr,
              FUTEX_BITSET_MATCH_ANY);
  }
}

}  // namespace proprio::daemon
