// keel_loop_bench — cost of the loop machinery itself (not the controller):
//   a tick on ManualClock (4 clock reads, 6 histogram records, double buffer, counters),
//   a tick on PosixClock with the deadline already past (adds clock_gettime ×4 and one
//   clock_nanosleep syscall that returns at once), a histogram record, an SPSC push+pop.
// Run pinned and short on the shared machines:
//   taskset -c 1 build/host_tests/timing/keel_loop_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include "keel/loop/clock.hpp"
#include "keel/loop/clock_posix.hpp"
#include "keel/loop/histogram.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/spsc_channel.hpp"

namespace {

using namespace keel::loop;

struct State {
  double q[36], v[35];
};
struct Command {
  double tau[29];
};
struct NullIo {
  using State = ::State;
  using Command = ::Command;
  State s{};
  bool read(State& out) {
    out = s;
    return true;
  }
  void write(const Command& c) { benchmark::DoNotOptimize(c.tau[0]); }
};
struct NullController {
  bool operator()(const State& s, Command& c) {
    c.tau[0] = s.q[0];
    return true;
  }
};

template <class Clock>
void tickBench(benchmark::State& st, Nanos period) {
  Clock clock;
  NullIo io;
  NullController ctrl;
  LoopConfig cfg;
  cfg.period = period;
  using Loop = LoopRunner<Clock, NullIo, NullController>;
  auto loop = std::make_unique<Loop>(clock, io, ctrl, cfg, Command{});
  loop->start(0);  // anchored in the past for PosixClock: every wait returns at once
  for (auto _ : st) benchmark::DoNotOptimize(loop->tick().done);
}

void BM_TickManualClock(benchmark::State& st) { tickBench<ManualClock>(st, 1000000); }
// Period 1 ns, anchor 0: every release is in the past; each tick skips the missed slots.
void BM_TickPosixClockNoSleep(benchmark::State& st) { tickBench<PosixClock>(st, 1); }

void BM_HistogramRecord(benchmark::State& st) {
  TimingHistogram<2048> h(HistogramRange{0, 1000});
  Nanos x = 12345;
  for (auto _ : st) {
    h.record(x);
    x = (x * 1103515245 + 12345) & 0x1FFFFF;
  }
  benchmark::DoNotOptimize(h.count());
}

void BM_SpscPushPop(benchmark::State& st) {
  auto ch = std::make_unique<SpscChannel<State, 8>>();
  State in{}, out{};
  for (auto _ : st) {
    ch->tryPush(in);
    ch->tryPop(out);
    benchmark::DoNotOptimize(out.q[0]);
  }
}

BENCHMARK(BM_TickManualClock);
BENCHMARK(BM_TickPosixClockNoSleep);
BENCHMARK(BM_HistogramRecord);
BENCHMARK(BM_SpscPushPop);

}  // namespace

BENCHMARK_MAIN();
