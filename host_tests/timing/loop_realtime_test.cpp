// LoopRunner on the real clock (PosixClock, absolute-deadline sleeping) at 1 kHz for 2 s.
//
// These machines are shared, 2-core VMs with measured wake-up spikes of 4–19 ms
// (../shared/NOTES.md) and, at load ≈ 5 (four parallel builds), single stalls of a
// SCHED_FIFO 80 thread of up to 103 ms (no RT competitor, no steal reported: the vCPU).
// So the gates are statistical and generous, never one maximum:
//   median period within 1 % of 1 ms          (absolute deadlines: no drift even when loaded)
//   deadline misses < 5 % of the ticks        (a tick that woke >= T late, overran or ended
//                                              past the next release: one stall = one miss)
//   missed slots < 15 % of the slots          (downtime: one 100 ms stall costs 5 % alone)
//   median wake latency < 500 µs              (typical here: 40 µs FIFO, 90 µs SCHED_OTHER)
// Measured at load ≈ 5 with SCHED_FIFO: 1.5–3.3 % of the slots missed (once 7.8 %, the
// 103 ms stall), 0 overruns.
// The loop thread is pinned to the last allowed CPU and made SCHED_FIFO 80 when permitted
// (root); the report printed says which took effect. Numbers are printed for the record.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <thread>

#include "keel/loop/clock_posix.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/rt_setup.hpp"

namespace {

using namespace keel::loop;

struct State {
  double q[12];
  std::uint64_t seq;
};
struct Command {
  double tau[12];
};

/// Sensor stand-in: a deterministic signal.
struct SignalIo {
  using State = ::State;
  using Command = ::Command;
  std::uint64_t n = 0;
  double sink = 0;
  bool read(State& s) {
    for (int i = 0; i < 12; ++i) s.q[i] = std::sin(1e-3 * static_cast<double>(n) + i);
    s.seq = n++;
    return true;
  }
  void write(const Command& c) { sink += c.tau[0]; }
};

/// A few µs of arithmetic: PD on 12 joints iterated 50 times.
struct PdController {
  bool operator()(const State& s, Command& c) {
    for (int i = 0; i < 12; ++i) c.tau[i] = 0;
    for (int k = 0; k < 50; ++k)
      for (int i = 0; i < 12; ++i) c.tau[i] = 0.99 * c.tau[i] - 40.0 * s.q[i] + 1e-3 * k;
    return true;
  }
};

void printHistogram(const char* name, const TimingHistogram<2048>& h) {
  std::printf("[ loop ] %-8s n=%llu min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  mean %.1f us"
              " (bin %.2f us, overflow %llu)\n",
              name, static_cast<unsigned long long>(h.count()), h.min() * 1e-3,
              h.percentile(0.5) * 1e-3, h.percentile(0.99) * 1e-3, h.percentile(0.999) * 1e-3,
              h.max() * 1e-3, h.mean() * 1e-3, h.binWidth() * 1e-3,
              static_cast<unsigned long long>(h.overflow()));
}

TEST(PosixClock, NeverWakesBeforeTheDeadlineAndIsMonotonic) {
  // 200 absolute waits of 0–300 µs (and some already past): the wait may be late, never early.
  Nanos prev = PosixClock::now();
  for (int i = 0; i < 200; ++i) {
    const Nanos deadline = prev + (i % 7 == 0 ? -50000 : (i * 1543) % 300000);
    PosixClock::waitUntil(deadline);
    const Nanos t = PosixClock::now();
    EXPECT_GE(t, deadline);
    EXPECT_GE(t, prev);
    prev = t;
  }
}

TEST(PosixSpinClock, NeverWakesBeforeTheDeadlineAndPollsOnlyTheLastSpin) {
  // The same waits with 100 µs of polling: never early; a wait whose deadline is past returns
  // at once; and a wait of 1 ms with spin 100 µs spends most of it asleep (thread CPU time far
  // below the wall time), while spin ≥ the wait polls it all (CPU ≈ wall).
  const PosixSpinClock spin100(100000);
  Nanos prev = PosixSpinClock::now();
  for (int i = 0; i < 200; ++i) {
    const Nanos deadline = prev + (i % 7 == 0 ? -50000 : (i * 1543) % 300000);
    spin100.waitUntil(deadline);
    const Nanos t = PosixSpinClock::now();
    EXPECT_GE(t, deadline);
    EXPECT_GE(t, prev);
    prev = t;
  }
  auto cpuNs = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<Nanos>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  };
  auto cpuShare = [&](const PosixSpinClock& c) {  // thread CPU / wall over 20 waits of 1 ms
    const Nanos c0 = cpuNs(), w0 = PosixSpinClock::now();
    for (int i = 0; i < 20; ++i) c.waitUntil(PosixSpinClock::now() + 1000000);
    return double(cpuNs() - c0) / double(PosixSpinClock::now() - w0);
  };
  const double sleepy = cpuShare(spin100), busy = cpuShare(PosixSpinClock(2000000));
  std::printf("[ spin ] thread CPU / wall: spin 100 us of 1 ms waits %.2f, spin 2 ms %.2f\n", sleepy, busy);
  EXPECT_LT(sleepy, 0.6);  // ≈ 0.1 expected; generous for a preempted VM
  EXPECT_GT(busy, 0.5);    // ≈ 1 expected; generous for a vCPU descheduled while polling
  const Nanos w0 = PosixSpinClock::now();
  spin100.waitUntil(w0 - 1000000);
  EXPECT_LT(PosixSpinClock::now() - w0, 1000000) << "a past deadline must not wait";
}

TEST(LoopRealtime, OneKilohertzForTwoSeconds) {
  constexpr Nanos kT = 1000000;
  constexpr Nanos kRun = 2000 * kT;
  LoopCounters c;
  TimingHistogram<2048> latency, period, busy;
  RtReport rt;
  Nanos span = 0;  // nextRelease() − anchor() at the end
  std::thread t([&] {
    RtRequest req;
    req.cpu = std::thread::hardware_concurrency() > 1 ? 1 : 0;
    req.fifo_priority = 80;
    req.prefault_stack_kib = 128;
    rt = applyRealtimeSetup(req);
    PosixClock clock;
    SignalIo io;
    PdController ctrl;
    LoopConfig cfg;
    cfg.period = kT;
    LoopRunner<PosixClock, SignalIo, PdController> loop(clock, io, ctrl, cfg, Command{});
    loop.start();
    while (loop.nextRelease() - loop.anchor() < kRun) loop.tick();
    c = loop.counters();
    span = loop.nextRelease() - loop.anchor();
    latency = loop.timing().latency;
    period = loop.timing().period;
    busy = loop.timing().busy;
  });
  t.join();
  char text[1024];
  rt.format(text, sizeof(text));
  std::printf("[ loop ] real-time setup:\n%s", text);
  const std::uint64_t slots = c.ticks + c.missed_slots;
  std::printf("[ loop ] slots %llu, ticks %llu, missed slots %llu, deadline misses %llu, "
              "overruns %llu\n",
              static_cast<unsigned long long>(slots), static_cast<unsigned long long>(c.ticks),
              static_cast<unsigned long long>(c.missed_slots),
              static_cast<unsigned long long>(c.deadline_misses),
              static_cast<unsigned long long>(c.overruns));
  printHistogram("latency", latency);
  printHistogram("period", period);
  printHistogram("busy", busy);

  // Every grid slot is either a tick or a counted miss (the last tick may skip past 2 s).
  EXPECT_EQ(slots, static_cast<std::uint64_t>(span / kT));
  EXPECT_GE(slots, static_cast<std::uint64_t>(kRun / kT));
  EXPECT_NEAR(static_cast<double>(period.percentile(0.5)), static_cast<double>(kT), 0.01 * kT);
  EXPECT_LT(static_cast<double>(c.deadline_misses), 0.05 * static_cast<double>(c.ticks));
  EXPECT_LT(static_cast<double>(c.missed_slots), 0.15 * static_cast<double>(slots));
  EXPECT_LT(latency.percentile(0.5), 500000);
  EXPECT_EQ(c.fresh + c.late, c.ticks);  // the controller never fails here
}

}  // namespace
