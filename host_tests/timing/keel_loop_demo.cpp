// keel_loop_demo — the two-core loop architecture with a dummy controller.
//
//   control core (default CPU 1): LoopRunner<PosixClock> at 1 kHz, SCHED_FIFO 80 if permitted,
//       memory locked, stack prefaulted; read = newest state from the state channel,
//       step = dummy PD controller, write = torques to the torque channel, plus one log
//       record per tick to the log channel.
//   other core (CPU 0): a "plant" thread publishing states at 2 kHz, consuming torques and log
//       records.
// At the end it prints the real-time setup report, the counters, the per-phase percentiles and
// a text histogram of the wake-up latency (the jitter).
//
// Usage: keel_loop_demo [seconds=3] [control_cpu=1]
#include <pthread.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "cli_number.hpp"
#include "keel/loop/clock_posix.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/rt_setup.hpp"
#include "keel/loop/spsc_channel.hpp"

namespace {

using namespace keel::loop;

constexpr int kNj = 29;  // G1 joints

struct State {
  double q[kNj], v[kNj];
  std::uint64_t seq;
};
struct Command {
  double tau[kNj];
  std::uint64_t seq;
};
struct LogRecord {
  std::uint64_t tick;
  Nanos release, wake, done;
  TickOutcome outcome;
};

struct Channels {
  SpscChannel<State, 8> state_in;
  SpscChannel<Command, 8> torque_out;
  SpscChannel<LogRecord, 1024> log_out;
};

struct ChannelIo {
  using State = ::State;
  using Command = ::Command;
  Channels* ch;
  bool read(State& s) { return ch->state_in.tryPopLatest(s); }
  void write(const Command& c) { ch->torque_out.tryPush(c); }
};

/// Dummy controller: joint PD towards zero plus a dense 29×29 coupling (≈ 1 µs of work).
struct DummyController {
  double K[kNj][kNj];
  DummyController() {
    for (int i = 0; i < kNj; ++i)
      for (int j = 0; j < kNj; ++j) K[i][j] = (i == j ? 40.0 : 0.1 / (1 + i + j));
  }
  bool operator()(const State& s, Command& c) {
    for (int i = 0; i < kNj; ++i) {
      double t = -2.0 * s.v[i];
      for (int j = 0; j < kNj; ++j) t -= K[i][j] * s.q[j];
      c.tau[i] = t;
    }
    c.seq = s.seq;
    return true;
  }
};

void pinSelf(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

void printStats(const char* name, const TimingHistogram<2048>& h) {
  // Percentiles are upper bounds within one bin; a rank beyond the range reports max.
  std::printf("  %-8s n=%-6llu min %7.1f  p50 %7.1f  p99 %7.1f  p99.9 %7.1f  max %8.1f  mean %7.1f us"
              "  (bin %.2f us, %llu above %.0f us)\n",
              name, static_cast<unsigned long long>(h.count()), h.min() * 1e-3,
              h.percentile(0.5) * 1e-3, h.percentile(0.99) * 1e-3, h.percentile(0.999) * 1e-3,
              h.max() * 1e-3, h.mean() * 1e-3, h.binWidth() * 1e-3,
              static_cast<unsigned long long>(h.overflow()), h.hi() * 1e-3);
}

/// Text histogram: the 1 µs bins grouped into display rows with a log-scaled bar.
void printJitter(const TimingHistogram<2048>& h) {
  std::printf("wake-up latency histogram (count per row, bar ~ log10(count)):\n");
  const Nanos edges[] = {0, 5000, 10000, 20000, 50000, 100000, 200000, 500000, 1000000, 2048000};
  const int rows = sizeof(edges) / sizeof(edges[0]) - 1;
  for (int r = 0; r < rows; ++r) {
    std::uint64_t n = 0;
    for (int i = 0; i < h.numBins(); ++i)
      if (h.binLo(i) >= edges[r] && h.binLo(i) < edges[r + 1]) n += h.bin(i);
    const int bar = n ? 1 + static_cast<int>(6.0 * std::log10(static_cast<double>(n))) : 0;
    std::printf("  [%6.0f, %6.0f) us %7llu  ", edges[r] * 1e-3, edges[r + 1] * 1e-3,
                static_cast<unsigned long long>(n));
    for (int b = 0; b < bar; ++b) std::putchar('#');
    std::putchar('\n');
  }
  std::printf("  >= %.0f us        %7llu\n", h.hi() * 1e-3,
              static_cast<unsigned long long>(h.overflow()));
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3.0;
  int control_cpu = 1;
  if (argc > 3) {
    std::fprintf(stderr, "usage: keel_loop_demo [seconds] [control CPU]\n");
    return 2;
  }
  if ((argc > 1 && !keel::test::realArg("keel_loop_demo", "seconds", argv[1], 1e-3, 86400, seconds)) ||
      (argc > 2 && !keel::test::wholeArg("keel_loop_demo", "the control CPU", argv[2], 0, 1023, control_cpu)))
    return 2;
  const int other_cpu = control_cpu == 0 ? 1 : 0;
  auto ch = std::make_unique<Channels>();
  std::atomic<bool> stop{false};
  std::uint64_t plant_commands = 0, plant_logs = 0, plant_held = 0;

  std::thread plant([&] {
    pinSelf(other_cpu);
    State s{};
    Command c{};
    LogRecord rec{};
    for (std::uint64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
      for (int i = 0; i < kNj; ++i) {
        s.q[i] = 0.1 * std::sin(1e-3 * static_cast<double>(k) + i);
        s.v[i] = 0.1 * std::cos(1e-3 * static_cast<double>(k) + i);
      }
      s.seq = k;
      ch->state_in.tryPush(s);
      while (ch->torque_out.tryPop(c)) ++plant_commands;
      while (ch->log_out.tryPop(rec)) {
        ++plant_logs;
        if (rec.outcome != TickOutcome::kFresh) ++plant_held;
      }
      const timespec ts{0, 500000};  // ~2 kHz
      nanosleep(&ts, nullptr);
    }
  });

  RtReport rt;
  LoopCounters counters;
  auto timing = std::make_unique<LoopTimingStats<2048>>();
  std::thread control([&] {
    RtRequest req;
    req.cpu = control_cpu;
    req.fifo_priority = 80;
    req.lock_memory = true;
    req.prefault_stack_kib = 256;
    rt = applyRealtimeSetup(req);
    PosixClock clock;
    ChannelIo io{ch.get()};
    DummyController ctrl;
    LoopConfig cfg;  // 1 kHz, budget = period, write late results
    using Loop = LoopRunner<PosixClock, ChannelIo, DummyController>;
    auto loop = std::make_unique<Loop>(clock, io, ctrl, cfg, Command{});
    loop->start();
    const Nanos run = static_cast<Nanos>(seconds * 1e9);
    while (loop->nextRelease() - loop->anchor() < run) {
      const TickInfo t = loop->tick();
      ch->log_out.tryPush(LogRecord{t.index, t.release, t.wake, t.done, t.outcome});
    }
    counters = loop->counters();
    *timing = loop->timing();
  });
  control.join();
  stop.store(true);
  plant.join();

  char text[1024];
  rt.format(text, sizeof(text));
  std::printf("keel_loop_demo: %.1f s at 1 kHz, control on CPU %d, plant on CPU %d\n", seconds,
              control_cpu, other_cpu);
  std::printf("real-time setup:\n%s", text);
  const std::uint64_t slots = counters.ticks + counters.missed_slots;
  std::printf("slots %llu  ticks %llu  missed slots %llu (%.3f %%)  deadline misses %llu  "
              "overruns %llu  held %llu\n",
              static_cast<unsigned long long>(slots),
              static_cast<unsigned long long>(counters.ticks),
              static_cast<unsigned long long>(counters.missed_slots),
              slots ? 100.0 * static_cast<double>(counters.missed_slots) / static_cast<double>(slots) : 0.0,
              static_cast<unsigned long long>(counters.deadline_misses),
              static_cast<unsigned long long>(counters.overruns),
              static_cast<unsigned long long>(counters.held_no_state + counters.held_invalid +
                                              counters.held_late));
  std::printf("channels: torques received %llu, log records %llu (non-fresh %llu), state "
              "superseded %u, drops: state %u torque %u log %u\n",
              static_cast<unsigned long long>(plant_commands),
              static_cast<unsigned long long>(plant_logs),
              static_cast<unsigned long long>(plant_held), ch->state_in.superseded(),
              ch->state_in.dropped(), ch->torque_out.dropped(), ch->log_out.dropped());
  std::printf("per-phase timing:\n");
  printStats("latency", timing->latency);
  printStats("read", timing->read);
  printStats("step", timing->step);
  printStats("write", timing->write);
  printStats("busy", timing->busy);
  printStats("period", timing->period);
  printJitter(timing->latency);
  return 0;
}
