#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers {

std::int64_t CounterUnwrapper::peek(std::uint64_t raw) const noexcept {
  const std::uint64_t mask = (std::uint64_t{1} << bits_) - 1;
  const std::uint64_t value = raw & mask;
  if (!started_) return static_cast<std::int64_t>(value);
  // Step modulo 2^bits, then sign-extended from `bits` to 64 bits.
  const std::uint64_t step = (value - static_cast<std::uint64_t>(newest_)) & mask;
  const std::uint64_t half = std::uint64_t{1} << (bits_ - 1);
  const std::int64_t signed_step =
      step >= half ? -static_cast<std::int64_t>(mask + 1 - step) : static_cast<std::int64_t>(step);
  return newest_ + signed_step;
}

std::int64_t CounterUnwrapper::update(std::uint64_t raw) noexcept {
  const std::int64_t value = peek(raw);
  if (!started_ || value > newest_) newest_ = value;
  started_ = true;
  return value;
}

std::int64_t ticks_to_ns(std::int64_t ticks, TickPeriod period) noexcept {
  if (period.ticks_den <= 0) return 0;
  // Split into whole periods and a remainder so ticks * ns_num never overflows.
  std::int64_t whole = ticks / period.ticks_den;
  std::int64_t rest = ticks % period.ticks_den;
  if (rest < 0) {  // floor for negative tick counts
    rest += period.ticks_den;
    whole -= 1;
  }
  return whole * period.ns_num + rest * period.ns_num / period.ticks_den;
}

SeqStep SequenceTracker::peek(std::uint64_t raw) const noexcept {
  SeqStep step;
  step.seq = counter_.peek(raw);
  if (!counter_.started()) {
    step.is_new = true;
    return step;
  }
  step.is_new = step.seq > counter_.newest();
  if (step.is_new) step.lost = static_cast<std::uint64_t>(step.seq - counter_.newest() - 1);
  return step;
}

SeqStep SequenceTracker::accept(std::uint64_t raw) noexcept {
  const SeqStep step = peek(raw);
  if (step.is_new) counter_.update(raw);
  return step;
}

}  // namespace proprio::drivers
