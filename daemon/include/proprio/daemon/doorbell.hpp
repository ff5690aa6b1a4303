// The wake-up from device threads to the solver: a device thread rings after storing a new
// state; the solver waits for a ring or an absolute deadline. Lock-free (an atomic counter
// and a futex on it); ring() makes a system call only while the solver is actually waiting.
#pragma once

#include <atomic>
#include <cstdint>

namespace proprio::daemon {

class Doorbell {
 public:
  // Any thread, any number of them. Never blocks.
  void ring() noexcept;
  // The same, but ignored before the time given to arm(): a ring outside the solver's window
  // would only wake it to go back to sleep (each wake-up costs a context switch).
  void ring(std::int64_t now_ns) noexcept {
    if (now_ns >= armed_from_ns_.load(std::memory_order_relaxed)) ring();
  }
  // Solver side: rings count from `from_ns` (CLOCK_MONOTONIC) on.
  void arm(std::int64_t from_ns) noexcept { armed_from_ns_.store(from_ns, std::memory_order_relaxed); }
  // What wait() compares against: take it, look at the data, then wait(seen, ...).
  [[nodiscard]] std::uint32_t seq() const noexcept { return seq_.load(std::memory_order_acquire); }
  // One waiter: returns true as soon as seq() != seen, false when CLOCK_MONOTONIC reaches
  // deadline_ns first.
  bool wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept;

 private:
  std::atomic<std::uint32_t> seq_{0};
  std::atomic<std::uint32_t> waiting_{0};
  std::atomic<std::int64_t> armed_from_ns_{0};
};

}  // namespace proprio::daemon
