// LoopRunner on a deterministic fake clock: schedule, overrun policy, holds, re-anchoring,
// statistics. Phases "take time" by advancing the ManualClock, so every number is exact.
#include "keel/loop/loop_runner.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "keel/loop/clock.hpp"

namespace {

using keel::loop::LateResult;
using keel::loop::LoopConfig;
using keel::loop::LoopRunner;
using keel::loop::ManualClock;
using keel::loop::Nanos;
using keel::loop::TickInfo;
using keel::loop::TickOutcome;

constexpr Nanos kUs = 1000;
constexpr Nanos kT = 1000 * kUs;  // 1 kHz
constexpr Nanos kT0 = 5 * kT;

struct State {
  std::int64_t seq = -1;  ///< index of the read that produced it
};
struct Command {
  std::int64_t source_seq = -100;  ///< the state the command was computed from
  double tau[2] = {0, 0};
};

/// Per-tick script of what each phase does; defaults: read 1 µs, step 20 µs, write 2 µs.
struct Script {
  std::vector<Nanos> read_ns, step_ns, write_ns, oversleep_ns;
  std::vector<bool> fresh, valid;
  Nanos at(const std::vector<Nanos>& v, std::size_t i, Nanos dflt) const {
    return i < v.size() ? v[i] : dflt;
  }
  bool at(const std::vector<bool>& v, std::size_t i) const { return i < v.size() ? v[i] : true; }
};

/// A ManualClock whose k-th wait oversleeps by script.oversleep_ns[k].
struct ScriptedClock {
  ManualClock clock;
  const Script* script = nullptr;
  std::size_t waits = 0;
  Nanos now() const { return clock.now(); }
  void waitUntil(Nanos t) {
    clock.waitUntil(t);
    clock.advance(script->at(script->oversleep_ns, waits++, 0));
  }
};

struct Io {
  using State = ::State;
  using Command = ::Command;
  ScriptedClock* clock;
  const Script* script;
  std::size_t reads = 0;
  std::vector<Command> written;
  std::vector<Nanos> write_times;
  bool read(State& s) {
    const std::size_t i = reads++;
    clock->clock.advance(script->at(script->read_ns, i, 1 * kUs));
    if (!script->at(script->fresh, i)) return false;
    s.seq = static_cast<std::int64_t>(i);
    return true;
  }
  void write(const Command& c) {
    written.push_back(c);
    write_times.push_back(clock->now());
    clock->clock.advance(script->at(script->write_ns, written.size() - 1, 2 * kUs));
  }
};

struct Controller {
  ScriptedClock* clock;
  const Script* script;
  std::size_t calls = 0;
  bool operator()(const State& s, Command& out) {
    ++calls;
    const std::size_t i = static_cast<std::size_t>(s.seq);
    clock->clock.advance(script->at(script->step_ns, i, 20 * kUs));
    out.source_seq = s.seq;
    out.tau[0] = 0.5 * static_cast<double>(s.seq);
    out.tau[1] = -1.0;
    return script->at(script->valid, i);
  }
};

struct Rig {
  Script script;
  ScriptedClock clock;
  Io io{&clock, &script};
  Controller ctrl{&clock, &script};
  LoopConfig config;
  Command initial;
  Rig() {
    clock.script = &script;
    initial.source_seq = -1;
    initial.tau[0] = initial.tau[1] = 0.0;
  }
  LoopRunner<ScriptedClock, Io, Controller> make() {
    LoopRunner<ScriptedClock, Io, Controller> r(clock, io, ctrl, config, initial);
    r.start(kT0);
    return r;
  }
};

void expectInvariant(const LoopRunner<ScriptedClock, Io, Controller>& r) {
  EXPECT_EQ((r.nextRelease() - r.anchor()) % kT, 0);
  EXPECT_EQ(r.counters().ticks + r.counters().missed_slots,
            static_cast<std::uint64_t>((r.nextRelease() - r.anchor()) / kT));
}

TEST(LoopRunner, NominalScheduleIsOnTheGrid) {
  Rig rig;
  auto loop = rig.make();
  for (int k = 0; k < 10; ++k) {
    const TickInfo t = loop.tick();
    EXPECT_EQ(t.index, static_cast<std::uint64_t>(k));
    EXPECT_EQ(t.release, kT0 + k * kT);
    EXPECT_EQ(t.wake, t.release);
    EXPECT_EQ(t.ready, t.release + 21 * kUs);
    EXPECT_EQ(t.done, t.release + 23 * kUs);
    EXPECT_EQ(t.outcome, TickOutcome::kFresh);
    EXPECT_FALSE(t.overrun);
    EXPECT_EQ(rig.io.written.back().source_seq, k);
  }
  const auto& c = loop.counters();
  EXPECT_EQ(c.ticks, 10u);
  EXPECT_EQ(c.fresh, 10u);
  EXPECT_EQ(c.overruns, 0u);
  EXPECT_EQ(c.missed_slots, 0u);
  EXPECT_EQ(c.deadline_misses, 0u);
  expectInvariant(loop);
  const auto& tm = loop.timing();
  EXPECT_EQ(tm.latency.max(), 0);
  EXPECT_EQ(tm.period.count(), 9u);
  EXPECT_EQ(tm.period.min(), kT);
  EXPECT_EQ(tm.period.max(), kT);
  EXPECT_EQ(tm.read.min(), 1 * kUs);
  EXPECT_EQ(tm.step.max(), 20 * kUs);
  EXPECT_EQ(tm.write.mean(), 2.0 * kUs);
  EXPECT_EQ(tm.busy.percentile(0.5), 23 * kUs);  // bin [23, 23.25) µs, clamped to max = 23 µs
}

// A controller step of 2.5 periods at tick 3. Ready at r3 + 1 + 2500 µs, done 2 µs later:
// releases r3 + T and r3 + 2T pass during the tick -> 2 missed slots, next release r3 + 3T.
void slowStepScenario(LateResult policy) {
  Rig rig;
  rig.config.late_result = policy;
  rig.script.step_ns = {20 * kUs, 20 * kUs, 20 * kUs, 2500 * kUs};
  auto loop = rig.make();
  std::vector<TickInfo> ticks;
  for (int k = 0; k < 6; ++k) ticks.push_back(loop.tick());
  const Nanos r3 = kT0 + 3 * kT;
  EXPECT_EQ(ticks[3].release, r3);
  EXPECT_TRUE(ticks[3].overrun);
  EXPECT_EQ(ticks[3].ready, r3 + 2501 * kUs);
  EXPECT_EQ(ticks[3].missed_after, 2u);
  // No burst: the next tick runs on the grid, after the slow tick ended.
  EXPECT_EQ(ticks[4].release, r3 + 3 * kT);
  EXPECT_EQ(ticks[4].wake, r3 + 3 * kT);
  EXPECT_GE(ticks[4].wake, ticks[3].done);
  EXPECT_EQ(ticks[4].missed_before, 0u);
  EXPECT_EQ(ticks[5].release, r3 + 4 * kT);
  EXPECT_EQ(ticks[4].outcome, TickOutcome::kFresh);
  // The write phase ran in every tick (6 writes), the slow one included, once the step ended.
  ASSERT_EQ(rig.io.written.size(), 6u);
  EXPECT_EQ(rig.io.write_times[3], r3 + 2501 * kUs);
  const auto& c = loop.counters();
  EXPECT_EQ(c.overruns, 1u);
  EXPECT_EQ(c.missed_slots, 2u);
  EXPECT_EQ(c.deadline_misses, 1u);  // one slow tick, two slots lost
  EXPECT_EQ(c.ticks, 6u);
  expectInvariant(loop);
  // The period histogram sees the gap: 3 T between wakes 3 and 4.
  EXPECT_EQ(loop.timing().period.max(), 3 * kT);
  if (policy == LateResult::kWrite) {
    EXPECT_EQ(ticks[3].outcome, TickOutcome::kLate);
    EXPECT_EQ(rig.io.written[3].source_seq, 3);  // the late, freshest command
    EXPECT_EQ(c.late, 1u);
    EXPECT_EQ(c.held_late, 0u);
    EXPECT_EQ(c.max_consecutive_held, 0u);
  } else {
    EXPECT_EQ(ticks[3].outcome, TickOutcome::kHeldLate);
    EXPECT_EQ(rig.io.written[3].source_seq, 2);  // held: tick 2's command, bit for bit
    EXPECT_EQ(rig.io.written[3].tau[0], rig.io.written[2].tau[0]);
    EXPECT_EQ(rig.io.written[3].tau[1], rig.io.written[2].tau[1]);
    EXPECT_EQ(c.held_late, 1u);
    EXPECT_EQ(c.late, 0u);
    EXPECT_EQ(c.max_consecutive_held, 1u);
    EXPECT_EQ(c.consecutive_held, 0u);
  }
  EXPECT_EQ(rig.io.written[4].source_seq, 4);
  EXPECT_EQ(loop.lastValidCommand().source_seq, 5);
}

TEST(LoopRunner, SlowStepWritesLateCommandAndSkipsMissedSlots) { slowStepScenario(LateResult::kWrite); }
TEST(LoopRunner, SlowStepHoldsLastValidCommandWhenConfigured) { slowStepScenario(LateResult::kHold); }

TEST(LoopRunner, BudgetShorterThanPeriod) {
  // Budget 500 µs: a 600 µs step is an overrun but no release is missed (done at r + 603 µs).
  Rig rig;
  rig.config.budget = 500 * kUs;
  rig.config.late_result = LateResult::kHold;
  rig.script.step_ns = {20 * kUs, 20 * kUs, 600 * kUs, 498 * kUs};
  auto loop = rig.make();
  std::vector<TickInfo> t;
  for (int k = 0; k < 5; ++k) t.push_back(loop.tick());
  EXPECT_EQ(t[2].outcome, TickOutcome::kHeldLate);
  EXPECT_EQ(t[2].missed_after, 0u);
  EXPECT_EQ(rig.io.written[2].source_seq, 1);
  // 1 + 498 = 499 µs: ready before r + 500 µs, on time.
  EXPECT_EQ(t[3].outcome, TickOutcome::kFresh);
  EXPECT_EQ(t[3].release, kT0 + 3 * kT);
  EXPECT_EQ(loop.counters().overruns, 1u);
  EXPECT_EQ(loop.counters().missed_slots, 0u);
  EXPECT_EQ(loop.counters().deadline_misses, 1u);
  EXPECT_EQ(loop.config().budget, 500 * kUs);
  expectInvariant(loop);
  // A budget above the period is clamped to the period.
  Rig rig2;
  rig2.config.budget = 3 * kT;
  auto loop2 = rig2.make();
  EXPECT_EQ(loop2.config().budget, kT);
}

TEST(LoopRunner, OversleptWaitRunsLatestGridPointAndCountsSkippedSlots) {
  Rig rig;
  // Wait 0 (tick 0) on time; wait 2 (tick 2) wakes 3.4 periods late.
  rig.script.oversleep_ns = {0, 0, 3400 * kUs};
  auto loop = rig.make();
  std::vector<TickInfo> t;
  for (int k = 0; k < 4; ++k) t.push_back(loop.tick());
  const Nanos r2 = kT0 + 2 * kT;
  EXPECT_EQ(t[2].wake, r2 + 3400 * kUs);
  EXPECT_EQ(t[2].missed_before, 3u);
  EXPECT_EQ(t[2].release, r2 + 3 * kT);  // latest grid point <= wake
  EXPECT_FALSE(t[2].overrun);            // ready 0.4 T + 21 µs after its release < T
  EXPECT_EQ(t[2].outcome, TickOutcome::kFresh);
  EXPECT_EQ(t[3].release, r2 + 4 * kT);
  EXPECT_EQ(loop.counters().missed_slots, 3u);
  EXPECT_EQ(loop.counters().deadline_misses, 1u);
  EXPECT_EQ(loop.timing().latency.max(), 400 * kUs);
  expectInvariant(loop);
}

TEST(LoopRunner, HoldsOnNoStateAndOnControllerFailure) {
  Rig rig;
  // Tick 0: controller fails -> the initial command is written.
  // Tick 2: no fresh state -> controller not called, tick 1's command held.
  // Ticks 4, 5, 6: controller fails -> tick 3's command held three times.
  rig.script.valid = {false, true, true, true, false, false, false, true};
  rig.script.fresh = {true, true, false, true, true, true, true, true};
  auto loop = rig.make();
  std::vector<TickInfo> t;
  for (int k = 0; k < 8; ++k) t.push_back(loop.tick());
  EXPECT_EQ(t[0].outcome, TickOutcome::kHeldInvalid);
  EXPECT_EQ(rig.io.written[0].source_seq, -1);
  EXPECT_EQ(t[1].outcome, TickOutcome::kFresh);
  EXPECT_EQ(t[2].outcome, TickOutcome::kHeldNoState);
  EXPECT_EQ(rig.io.written[2].source_seq, 1);
  EXPECT_EQ(t[2].ready, t[2].wake + 1 * kUs);  // no step phase
  EXPECT_EQ(rig.ctrl.calls, 7u);
  for (int k = 4; k <= 6; ++k) {
    EXPECT_EQ(t[k].outcome, TickOutcome::kHeldInvalid);
    EXPECT_EQ(rig.io.written[k].source_seq, 3);
  }
  EXPECT_EQ(rig.io.written[7].source_seq, 7);
  const auto& c = loop.counters();
  EXPECT_EQ(c.held_invalid, 4u);
  EXPECT_EQ(c.held_no_state, 1u);
  EXPECT_EQ(c.fresh, 3u);
  EXPECT_EQ(c.max_consecutive_held, 3u);
  EXPECT_EQ(c.consecutive_held, 0u);
  EXPECT_EQ(c.overruns, 0u);
  EXPECT_EQ(loop.timing().step.count(), 7u);
}

TEST(LoopRunner, RandomScriptKeepsGridInvariantAndExactStatistics) {
  // 5000 ticks with random phase durations (some far beyond the period) and oversleeps; the
  // invariant, the no-burst property and the histogram of step durations are checked against
  // an independent recomputation from the scripted values.
  Rig rig;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pct(0, 99);
  std::uniform_int_distribution<Nanos> normal(5 * kUs, 300 * kUs), slow(900 * kUs, 3700 * kUs);
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    rig.script.step_ns.push_back(pct(rng) < 3 ? slow(rng) : normal(rng));
    rig.script.oversleep_ns.push_back(pct(rng) < 2 ? slow(rng) : 0);
  }
  auto loop = rig.make();
  TickInfo prev;
  std::uint64_t overruns = 0, missed = 0, misses = 0;
  std::vector<Nanos> steps;
  for (int k = 0; k < n; ++k) {
    const TickInfo t = loop.tick();
    EXPECT_EQ((t.release - kT0) % kT, 0);
    EXPECT_LE(t.release, t.wake);
    EXPECT_LT(t.wake - t.release, kT);
    if (k > 0) {
      EXPECT_GE(t.release, prev.done);  // never released before the previous tick ended
      EXPECT_GT(t.release, prev.release);
    }
    const Nanos step = rig.script.step_ns[static_cast<std::size_t>(k)];
    steps.push_back(step);
    EXPECT_EQ(t.ready - t.wake, 1 * kUs + step);
    const bool overrun = t.ready > t.release + kT;
    EXPECT_EQ(t.overrun, overrun);
    overruns += overrun;
    missed += t.missed_before + t.missed_after;
    misses += (t.missed_before + t.missed_after > 0 || overrun) ? 1 : 0;
    prev = t;
  }
  EXPECT_EQ(loop.counters().overruns, overruns);
  EXPECT_EQ(loop.counters().missed_slots, missed);
  EXPECT_EQ(loop.counters().deadline_misses, misses);
  EXPECT_GT(missed, misses);  // multi-slot stalls happened
  EXPECT_EQ(loop.counters().late, overruns);
  EXPECT_GT(overruns, 50u);
  expectInvariant(loop);
  std::sort(steps.begin(), steps.end());
  const auto& h = loop.timing().step;  // 0.25 µs bins up to 512 µs: the slow ones overflow
  EXPECT_EQ(h.min(), steps.front());
  EXPECT_EQ(h.max(), steps.back());
  for (double p : {0.1, 0.5, 0.9}) {
    const Nanos exact = steps[keel::loop::TimingHistogram<1>::rank(p, steps.size()) - 1];
    EXPECT_LE(exact, h.percentile(p));
    EXPECT_LE(h.percentile(p), exact + h.binWidth() - 1);
  }
}

TEST(LoopRunner, FunctionPointerController) {
  // The controller may be a plain function pointer (no std::function, no heap).
  struct PlainIo {
    using State = ::State;
    using Command = ::Command;
    int reads = 0;
    Command last;
    bool read(State& s) { s.seq = reads++; return true; }
    void write(const Command& c) { last = c; }
  };
  using Fn = bool (*)(const State&, Command&);
  Fn fn = [](const State& s, Command& c) {
    c.source_seq = s.seq * 10;
    return true;
  };
  ManualClock clock;
  PlainIo io;
  LoopRunner loop(clock, io, fn, LoopConfig{}, Command{});  // CTAD
  loop.start(0);
  loop.run(3);
  EXPECT_EQ(io.last.source_seq, 20);
  EXPECT_EQ(clock.now(), 2 * kT);
  EXPECT_EQ(loop.counters().fresh, 3u);
}

}  // namespace
