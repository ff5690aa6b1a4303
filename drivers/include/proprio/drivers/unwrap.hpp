// Shared helpers every parser uses at the protocol boundary: extending a device's N-bit
// free-running counter (tick clock or sequence number) to 64 bits, converting ticks to
// nanoseconds exactly, and telling new samples from repeated ones by their sequence number.
// Plain values with no allocation; a parser copies or updates them only after a report
// validated, so a rejected report never moves them.
#pragma once

#include <cstdint>

namespace proprio::drivers {

// Extends an N-bit wrapping counter (1 <= bits <= 63) to a signed 64-bit count.
// The step from the newest value seen is taken modulo 2^bits and read as *signed*, so a
// value slightly older than the newest (a repeated ring slot, a reordered sample) maps just
// below it instead of a whole wrap ahead. Steps must stay under half the range (2^(bits-1)).
// The first value maps to itself (0 .. 2^bits-1).
class CounterUnwrapper {
 public:
  // bits outside 1..63 are clamped into that range (a programming error, not a crash).
  constexpr explicit CounterUnwrapper(unsigned bits) noexcept
      : bits_(bits < 1 ? 1u : (bits > 63 ? 63u : bits)) {}

  // Unwrapped value of `raw` (only its low `bits` are used); does not change the state.
  [[nodiscard]] std::int64_t peek(std::uint64_t raw) const noexcept;
  // Same as peek, and advances the newest value when the result is newer.
  std::int64_t update(std::uint64_t raw) noexcept;

  [[nodiscard]] bool started() const noexcept { return started_; }
  [[nodiscard]] std::int64_t newest() const noexcept { return newest_; }
  [[nodiscard]] unsigned bits() const noexcept { return bits_; }
  void reset() noexcept { started_ = false; newest_ = 0; }

 private:
  unsigned bits_;
  bool started_ = false;
  std::int64_t newest_ = 0;
};

// A tick clock's period as an exact fraction: one tick lasts ns_num / ticks_den ns.
// 48 MHz (Valve) = {1'000'000'000, 48'000'000}; DS4's 16/3 us = {16'000, 3}.
struct TickPeriod {
  std::int64_t ns_num = 1;
  std::int64_t ticks_den = 1;

  [[nodiscard]] static constexpr TickPeriod from_hz(std::int64_t ticks_per_second) noexcept {
    return TickPeriod{1'000'000'000, ticks_per_second > 0 ? ticks_per_second : 1};
  }
};

// ticks * period in ns, floored, without overflow for any tick count whose result fits in
// int64 (as long as ns_num * ticks_den < 2^63). A non-positive denominator yields 0.
[[nodiscard]] std::int64_t ticks_to_ns(std::int64_t ticks, TickPeriod period) noexcept;

// A device tick counter -> 64-bit nanoseconds on the device clock, in one object.
class TickUnwrapper {
 public:
  constexpr TickUnwrapper(unsigned bits, TickPeriod period) noexcept : counter_(bits), period_(period) {}

  [[nodiscard]] std::int64_t peek_ns(std::uint64_t raw) const noexcept {
    return ticks_to_ns(counter_.peek(raw), period_);
  }
  std::int64_t update_ns(std::uint64_t raw) noexcept { return ticks_to_ns(counter_.update(raw), period_); }
  [[nodiscard]] std::int64_t peek_ticks(std::uint64_t raw) const noexcept { return counter_.peek(raw); }
  std::int64_t update_ticks(std::uint64_t raw) noexcept { return counter_.update(raw); }

  [[nodiscard]] bool started() const noexcept { return counter_.started(); }
  [[nodiscard]] TickPeriod period() const noexcept { return period_; }
  void reset() noexcept { counter_.reset(); }

 private:
  CounterUnwrapper counter_;
  TickPeriod period_;
};

// What one sequence number means for the stream.
struct SeqStep {
  std::int64_t seq = 0;     // unwrapped sequence number
  bool is_new = false;      // newer than every sequence number accepted so far
  std::uint64_t lost = 0;   // numbers skipped between the newest accepted and this one (when new)
};

// Sequence de-duplication: a sample is new only when its (unwrapped) sequence number is
// newer than the newest accepted one; repeats (ring slots re-sent in the next report) and
// older numbers are not. Gaps are counted as lost samples.
class SequenceTracker {
 public:
  constexpr explicit SequenceTracker(unsigned bits) noexcept : counter_(bits) {}

  // Classifies `raw` without accepting it.
  [[nodiscard]] SeqStep peek(std::uint64_t raw) const noexcept;
  // Classifies `raw` and, when new, accepts it as the newest.
  SeqStep accept(std::uint64_t raw) noexcept;

  [[nodiscard]] bool started() const noexcept { return counter_.started(); }
  [[nodiscard]] std::int64_t newest() const noexcept { return counter_.newest(); }
  void reset() noexcept { counter_.reset(); }

 private:
  CounterUnwrapper counter_;
};

}  // namespace proprio::drivers
