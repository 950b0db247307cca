// Keel loop: PosixClock — CLOCK_MONOTONIC time and absolute-deadline sleeping (Linux, POSIX).
//
// waitUntil uses clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): the kernel wakes the thread
// at the deadline itself, so a preemption between computing the deadline and going to sleep
// cannot shift the schedule (unlike a relative nanosleep). EINTR (a signal) restarts the
// sleep with the same absolute deadline, at most kMaxRestarts times.
// A deadline already past returns without the syscall: clock_nanosleep on an expired absolute
// time still goes through the scheduler and, on a loaded machine, can hand the CPU to another
// task for tens of µs (measured with keel_loop_bench: 22 µs CPU, 120 µs wall per call at load
// ≈ 4), which would make a late tick later still.
// Cost here: clock_gettime ≈ 30–40 ns (vDSO, ../shared/NOTES.md "Timing on these machines").
//
// PosixSpinClock: the same clock, but the last `spin` ns before each deadline are spent polling
// the clock instead of asleep (spin ≥ the period: the core never sleeps). For a control core that
// has nothing else to do (isolated, pinned): the thread is already running at the deadline (no
// wake-up path), and the core does not idle between ticks, so its caches, TLB and — on a VM —
// its physical CPU stay with the controller. Measured on this project's 2-core VM
// (host_tests/timing/README.md §1): sleeping between ticks made the tick itself ~2× slower than
// back to back on 2026-12-16, ~1.16× on 2026-12-18 (`keel_g1_tick_bench … paced`, §5). The
// price is a core at 100 % (on a laptop: power and heat).
#pragma once

#include <cerrno>
#include <ctime>

#include "keel/loop/histogram.hpp"

namespace keel::loop {

class PosixClock {
 public:
  /// Bound on EINTR restarts of one wait (a signal storm cannot keep the loop asleep).
  static constexpr int kMaxRestarts = 64;

  /// CLOCK_MONOTONIC time [ns].
  static Nanos now() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<Nanos>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  }

  /// Sleeps until CLOCK_MONOTONIC ≥ t [ns] (absolute); returns at once if t is past.
  static void waitUntil(Nanos t) {
    if (now() >= t) return;
    timespec ts;
    ts.tv_sec = static_cast<time_t>(t / 1000000000);
    ts.tv_nsec = static_cast<long>(t % 1000000000);
    for (int i = 0; i < kMaxRestarts; ++i) {
      if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != EINTR) return;
    }
  }
};

class PosixSpinClock {
 public:
  /// spin: how long before each deadline to stop sleeping and poll [ns] (≥ 0).
  explicit PosixSpinClock(Nanos spin) : spin_(spin > 0 ? spin : 0) {}

  static Nanos now() { return PosixClock::now(); }

  /// Sleeps until t − spin (absolute, PosixClock), then polls now() until t; returns at once if
  /// t is past. The poll is bounded by the deadline: it ends when the clock passes t.
  void waitUntil(Nanos t) const {
    if (t - spin_ > now()) PosixClock::waitUntil(t - spin_);
    while (now() < t) relax();
  }

 private:
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();  // spin-wait hint: frees resources for the other hyper-thread
#elif defined(__aarch64__) || defined(__arm__)
    __asm__ __volatile__("yield");
#endif
  }
  Nanos spin_;
};

}  // namespace keel::loop
