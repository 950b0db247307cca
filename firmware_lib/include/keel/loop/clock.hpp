// Keel loop: the Clock + Wait policy of LoopRunner, and ManualClock (a deterministic fake).
//
// A Clock policy is any class with two members (static dispatch only):
//
//   Nanos now();                 // monotonic time [ns]; never decreases
//   void  waitUntil(Nanos t);    // returns no earlier than now() ≥ t (absolute deadline);
//                                // returns at once if t is already past
//
// Absolute deadlines (rather than "sleep for T") keep the release times on the grid
// t0 + k·T whatever the tick took, so errors do not accumulate (no drift).
//
// Provided policies:
//   PosixClock         clock_gettime + clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)
//                      (clock_posix.hpp, Linux/POSIX only)
//   CycleCounterClock  bare metal: a free-running 32-bit cycle counter (Cortex-M DWT CYCCNT,
//                      or a SysTick-extended counter) + a polling wait with an idle hook
//                      (clock_cycle_counter.hpp; compiles on the host with a fake counter)
//   ManualClock        (below) time advances only when told: deterministic tests, and a
//                      plant stepped lock-step with the controller in simulation.
#pragma once

#include "keel/loop/histogram.hpp"

namespace keel::loop {

/// Deterministic fake clock: now() is a variable; waitUntil(t) jumps to t (never back).
/// Tests advance it from inside the phases to inject a phase duration.
class ManualClock {
 public:
  explicit ManualClock(Nanos t0 = 0) : t_(t0) {}
  /// Current time [ns].
  Nanos now() const { return t_; }
  /// Jumps to t [ns] if t is in the future (a wait takes no real time).
  void waitUntil(Nanos t) {
    ++waits_;
    if (t > t_) t_ = t;
  }
  /// Advances the time by dt ≥ 0 [ns] (simulates work).
  void advance(Nanos dt) {
    if (dt > 0) t_ += dt;
  }
  /// Sets the time [ns]; ignored if it would go backwards (the clock is monotonic).
  void set(Nanos t) {
    if (t > t_) t_ = t;
  }
  /// Number of waitUntil calls so far.
  long waits() const { return waits_; }

 private:
  Nanos t_;
  long waits_ = 0;
};

}  // namespace keel::loop
