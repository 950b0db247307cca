// Keel loop: CycleCounterClock — the bare-metal Clock + Wait policy.
//
// Time comes from a free-running 32-bit up-counter at a fixed frequency kHz [Hz], e.g. the
// Cortex-M DWT cycle counter CYCCNT at the core clock (below), or a SysTick-driven counter.
// It is extended to 64 bits in software: every now() adds the wrapped difference
// (uint32 arithmetic), so now() must be called at least once per 2^32 counts
// (8.9 s at 480 MHz) — LoopRunner calls it several times per tick.
// Conversion to ns is exact integer arithmetic (no FP, no overflow for kHz < 2^32):
//   t = ⌊c / f⌋·10⁹ + ⌊(c mod f)·10⁹ / f⌋.
// waitUntil polls now() and calls Counter::idle() between polls (a no-op, or __WFE / __WFI
// when a periodic interrupt such as SysTick wakes the core); it gives up after kMaxPolls
// polls so a stopped counter cannot hang the loop (choose kMaxPolls ≫ polls per period).
//
// The Counter policy is a class with two static functions:
//   static std::uint32_t read();   // current count
//   static void idle();            // called between polls of a wait
// On the host, tests supply a fake counter (host_tests/timing/cycle_counter_clock_test.cpp).
#pragma once

#include <cstdint>

#include "keel/loop/histogram.hpp"

namespace keel::loop {

template <class Counter, std::uint32_t kHz, std::uint32_t kMaxPolls = (1u << 26)>
class CycleCounterClock {
  static_assert(kHz > 0, "counter frequency must be positive");

 public:
  CycleCounterClock() : last_(Counter::read()) {}

  /// Time since construction [ns] (monotonic).
  Nanos now() {
    const std::uint32_t c = Counter::read();
    cycles_ += static_cast<std::uint32_t>(c - last_);  // modulo-2^32 difference
    last_ = c;
    return toNanos(cycles_);
  }

  /// Polls until now() ≥ t [ns], at most kMaxPolls polls.
  void waitUntil(Nanos t) {
    for (std::uint32_t i = 0; i < kMaxPolls; ++i) {
      if (now() >= t) return;
      Counter::idle();
    }
  }

  /// Extended 64-bit count since construction.
  std::uint64_t cycles() const { return cycles_; }

  /// Exact conversion of a count to ns (see the file comment).
  static Nanos toNanos(std::uint64_t c) {
    const std::uint64_t f = kHz;
    return static_cast<Nanos>((c / f) * 1000000000ull + ((c % f) * 1000000000ull) / f);
  }

 private:
  std::uint32_t last_;
  std::uint64_t cycles_ = 0;
};

#if defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_8M_MAIN__)
/// Cortex-M DWT cycle counter (ARMv7-M Architecture Reference Manual, DDI 0403E:
/// C1.6.5 DEMCR.TRCENA, C1.8.7 DWT_CTRL.CYCCNTENA, C1.8.8 DWT_CYCCNT). The Cortex-M7 also
/// needs the CoreSight lock access register unlocked (DWT_LAR = 0xC5ACCE55).
/// Use as CycleCounterClock<DwtCycleCounter, SystemCoreClock-in-Hz>; call enable() once.
struct DwtCycleCounter {
  static void enable() {
    reg(0xE000EDFCu) |= (1u << 24);  // DEMCR.TRCENA: enable DWT and ITM
    reg(0xE0001FB0u) = 0xC5ACCE55u;  // DWT_LAR unlock (Cortex-M7; ignored where absent)
    reg(0xE0001004u) = 0u;           // DWT_CYCCNT
    reg(0xE0001000u) |= 1u;          // DWT_CTRL.CYCCNTENA
  }
  static std::uint32_t read() { return reg(0xE0001004u); }
  static void idle() {}  // busy poll: the control core has nothing else to do

 private:
  static volatile std::uint32_t& reg(std::uint32_t address) {
    return *reinterpret_cast<volatile std::uint32_t*>(static_cast<std::uintptr_t>(address));
  }
};
#endif

}  // namespace keel::loop
