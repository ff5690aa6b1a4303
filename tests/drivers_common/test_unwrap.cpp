#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "proprio/drivers/unwrap.hpp"

namespace pd = proprio::drivers;

TEST(CounterUnwrapper, FirstValueMapsToItself) {
  pd::CounterUnwrapper u(16);
  EXPECT_FALSE(u.started());
  EXPECT_EQ(u.update(0x1234), 0x1234);
  EXPECT_TRUE(u.started());
  EXPECT_EQ(u.newest(), 0x1234);
}

TEST(CounterUnwrapper, CountsAcrossManyWrapsOf8Bits) {
  pd::CounterUnwrapper u(8);
  std::int64_t expected = 250;
  u.update(250);
  for (int i = 0; i < 1000; ++i) {
    expected += 7;
    EXPECT_EQ(u.update(static_cast<std::uint64_t>(expected) & 0xff), expected);
  }
}

TEST(CounterUnwrapper, U32WrapIsMonotonic) {
  pd::CounterUnwrapper u(32);
  EXPECT_EQ(u.update(0xffff'ff00u), 0xffff'ff00);
  EXPECT_EQ(u.update(0x0000'0100u), std::int64_t{0x1'0000'0100});
}

TEST(CounterUnwrapper, SlightlyOlderValueMapsBelowNewestAndDoesNotMoveIt) {
  pd::CounterUnwrapper u(32);
  u.update(0x10);                 // newest = 0x10
  EXPECT_EQ(u.update(0xffff'fff0u), -0x10);  // just before 0 on the previous wrap, not 4e9 ahead
  EXPECT_EQ(u.newest(), 0x10);
  // Older than newest across a wrap boundary.
  pd::CounterUnwrapper w(32);
  w.update(0xffff'fff0u);
  w.update(0x20);  // wraps: 0x1'0000'0020
  EXPECT_EQ(w.peek(0xffff'fff8u), std::int64_t{0xffff'fff8});
  EXPECT_EQ(w.newest(), std::int64_t{0x1'0000'0020});
}

TEST(CounterUnwrapper, PeekDoesNotChangeState) {
  pd::CounterUnwrapper u(4);
  u.update(14);
  EXPECT_EQ(u.peek(1), 17);
  EXPECT_EQ(u.newest(), 14);
  EXPECT_EQ(u.update(1), 17);
  EXPECT_EQ(u.newest(), 17);
}

TEST(CounterUnwrapper, IgnoresBitsAboveWidthAndClampsWidth) {
  pd::CounterUnwrapper u(8);
  EXPECT_EQ(u.update(0xab12), 0x12);
  pd::CounterUnwrapper zero(0);  // clamped to 1 bit
  EXPECT_EQ(zero.bits(), 1u);
  pd::CounterUnwrapper wide(64);  // clamped to 63 bits
  EXPECT_EQ(wide.bits(), 63u);
  EXPECT_EQ(wide.update(std::numeric_limits<std::uint64_t>::max()),
            std::numeric_limits<std::int64_t>::max());
}

TEST(CounterUnwrapper, ResetStartsOver) {
  pd::CounterUnwrapper u(8);
  u.update(200);
  u.update(10);  // 266
  u.reset();
  EXPECT_FALSE(u.started());
  EXPECT_EQ(u.update(10), 10);
}

TEST(TicksToNs, ExactFractions) {
  const auto valve = pd::TickPeriod::from_hz(48'000'000);
  EXPECT_EQ(pd::ticks_to_ns(48'000, valve), 1'000'000);
  EXPECT_EQ(pd::ticks_to_ns(1, valve), 20);  // 20.83 ns floored
  EXPECT_EQ(pd::ticks_to_ns(0, valve), 0);
  const pd::TickPeriod ds4{16'000, 3};  // 16/3 us
  EXPECT_EQ(pd::ticks_to_ns(3, ds4), 16'000);
  EXPECT_EQ(pd::ticks_to_ns(1, ds4), 5'333);
}

TEST(TicksToNs, NoOverflowForLongRuns) {
  // A 48 MHz clock after 100 days: naive ticks * 1e9 would overflow int64.
  const std::int64_t ticks = std::int64_t{48'000'000} * 86'400 * 100;
  EXPECT_EQ(pd::ticks_to_ns(ticks, pd::TickPeriod::from_hz(48'000'000)),
            std::int64_t{86'400} * 100 * 1'000'000'000);
}

TEST(TicksToNs, NegativeTicksFloorAndDegeneratePeriod) {
  const auto valve = pd::TickPeriod::from_hz(48'000'000);
  EXPECT_EQ(pd::ticks_to_ns(-48'000, valve), -1'000'000);
  EXPECT_EQ(pd::ticks_to_ns(-1, valve), -21);
  EXPECT_EQ(pd::ticks_to_ns(100, pd::TickPeriod{1, 0}), 0);
  EXPECT_EQ(pd::TickPeriod::from_hz(0).ticks_den, 1);
}

TEST(TickUnwrapper, ValveU32WrapGivesMonotonicNs) {
  pd::TickUnwrapper clock(32, pd::TickPeriod::from_hz(48'000'000));
  const std::int64_t t0 = clock.update_ns(0xffff'0000u);
  const std::int64_t t1 = clock.update_ns(0xffff'0000u + 48'000u);  // wraps past 2^32
  EXPECT_EQ(t1 - t0, 1'000'000);
  EXPECT_GT(t1, t0);
}

TEST(SequenceTracker, NewDuplicateAndLost) {
  pd::SequenceTracker seq(8);
  auto s = seq.accept(254);
  EXPECT_TRUE(s.is_new);
  EXPECT_EQ(s.lost, 0u);
  s = seq.accept(254);  // repeated ring slot
  EXPECT_FALSE(s.is_new);
  s = seq.accept(253);  // older ring slot
  EXPECT_FALSE(s.is_new);
  s = seq.accept(255);
  EXPECT_TRUE(s.is_new);
  EXPECT_EQ(s.lost, 0u);
  s = seq.accept(3);  // wraps, skipping 0, 1, 2
  EXPECT_TRUE(s.is_new);
  EXPECT_EQ(s.lost, 3u);
  EXPECT_EQ(s.seq, 256 + 3);
  EXPECT_EQ(seq.newest(), 259);
}

TEST(SequenceTracker, PeekDoesNotAccept) {
  pd::SequenceTracker seq(4);
  seq.accept(5);
  const auto p = seq.peek(7);
  EXPECT_TRUE(p.is_new);
  EXPECT_EQ(p.lost, 1u);
  EXPECT_EQ(seq.newest(), 5);
  EXPECT_TRUE(seq.peek(7).is_new);  // still new: peek did not accept it
}
