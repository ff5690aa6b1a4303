// When the solver publishes: one frame per period on a fixed grid of due times (so the
// average rate is exactly rate_hz), but as soon as fresh device data arrives inside the
// window before the due time, not at the due time itself. A report then waits for the
// solver's wake-up only, not for half a period. Pure arithmetic, no clock: testable.
#pragma once

#include <cstdint>

namespace proprio::daemon {

class SolverSchedule {
 public:
  // First due time start_ns + period_ns; window_ns <= period_ns (0: strict fixed rate).
  SolverSchedule(std::int64_t start_ns, std::int64_t period_ns, std::int64_t window_ns) noexcept
      : period_ns_(period_ns > 0 ? period_ns : 1),
        window_ns_(window_ns < 0 ? 0 : (window_ns > period_ns_ ? period_ns_ : window_ns)),
        due_ns_(start_ns + period_ns_) {}

  [[nodiscard]] std::int64_t due_ns() const noexcept { return due_ns_; }
  // From here on a doorbell ring publishes at once.
  [[nodiscard]] std::int64_t window_open_ns() const noexcept { return due_ns_ - window_ns_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }

  // The frame for the current due time was published at now_ns: move to the next grid
  // point. Far behind (suspend, debugger: more than 10 periods) the grid restarts after
  // now_ns instead of publishing a burst of catch-up frames.
  void advance(std::int64_t now_ns) noexcept {
    due_ns_ += period_ns_;
    if (due_ns_ < now_ns - 10 * period_ns_) {
      due_ns_ += ((now_ns - due_ns_) / period_ns_ + 1) * period_ns_;
    }
  }

 private:
  std::int64_t period_ns_;
  std::int64_t window_ns_;
  std::int64_t due_ns_;
};

}  // namespace proprio::daemon
