// CycleCounterClock (the bare-metal policy) on the host with a fake 32-bit counter:
// wrap-around extension, exact ns conversion, the polling wait and its hard cap.
#include "keel/loop/clock_cycle_counter.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using keel::loop::CycleCounterClock;
using keel::loop::Nanos;

/// Fake DWT CYCCNT: a 32-bit register; every idle() (one poll of a wait) advances it.
struct FakeCounter {
  static std::uint32_t value;
  static std::uint32_t per_idle;
  static std::uint32_t read() { return value; }
  static void idle() { value += per_idle; }
};
std::uint32_t FakeCounter::value = 0;
std::uint32_t FakeCounter::per_idle = 0;

constexpr std::uint32_t kHz = 480000000u;  // a 480 MHz Cortex-M7
using Clock = CycleCounterClock<FakeCounter, kHz, 100000u>;

TEST(CycleCounterClock, ExactConversion) {
  // 480 cycles = 1 µs; 1 cycle = 2.0833 ns -> floor 2; 2^40 cycles = 2290.649224533 s.
  EXPECT_EQ(Clock::toNanos(480), 1000);
  EXPECT_EQ(Clock::toNanos(1), 2);
  EXPECT_EQ(Clock::toNanos(kHz), 1000000000);
  const std::uint64_t c = 1ull << 40;
  // floor(2^40 * 1e9 / 4.8e8) computed by hand: 2^40 = 1099511627776; * 1e9 / 4.8e8 =
  // 1099511627776 * 25 / 12 = 2290649224533.33…
  EXPECT_EQ(Clock::toNanos(c), 2290649224533);
}

TEST(CycleCounterClock, ExtendsAcrossWraps) {
  FakeCounter::value = 0xFFFFFF00u;  // 256 cycles before the wrap
  Clock clock;
  EXPECT_EQ(clock.now(), 0);
  FakeCounter::value += 256 + 480;  // wraps past zero
  EXPECT_EQ(clock.cycles(), 0u);
  EXPECT_EQ(clock.now(), Clock::toNanos(736));
  // Three more whole 2^32 wraps observed in steps of 2^31 (the update rule needs < 2^32
  // between calls).
  for (int i = 0; i < 6; ++i) {
    FakeCounter::value += 0x80000000u;
    clock.now();
  }
  EXPECT_EQ(clock.cycles(), 736u + 3ull * (1ull << 32));
}

TEST(CycleCounterClock, WaitPollsUntilDeadline) {
  FakeCounter::value = 12345;
  FakeCounter::per_idle = 48;  // 100 ns per poll
  Clock clock;
  const Nanos deadline = 1000000;  // 1 ms
  clock.waitUntil(deadline);
  const Nanos t = clock.now();
  EXPECT_GE(t, deadline);
  EXPECT_LT(t, deadline + 100);  // within one poll
  // A deadline in the past returns at once (no poll).
  const std::uint32_t before = FakeCounter::value;
  clock.waitUntil(0);
  EXPECT_EQ(FakeCounter::value, before);
}

TEST(CycleCounterClock, StoppedCounterCannotHangTheWait) {
  FakeCounter::value = 0;
  FakeCounter::per_idle = 0;  // the counter never moves
  Clock clock;
  clock.waitUntil(1000000);  // returns after kMaxPolls = 100000 polls
  EXPECT_EQ(clock.now(), 0);
}

}  // namespace
