// Keel loop: LoopRunner — the fixed-period control loop (1 kHz by default).
//
// Schedule. Release times lie on the grid r_k = t0 + k·T (T = period). Each tick:
//   wait   Clock::waitUntil(r_k)                          (absolute deadline, no drift)
//   read   ok_state = io.read(state)                      (sensors / the state channel)
//   step   ok_cmd   = controller(state, candidate)        (the user's controller)
//   write  io.write(command)                              (drives / the torque channel)
// The command becomes ready at the end of the step; its deadline is r_k + B (the budget,
// B ≤ T, default B = T).
//
// Overrun policy (what a robot needs from a late or failed tick):
//  1. The write phase runs every tick, whatever happened, so the drives always receive a
//     command (their watchdogs expect one per cycle).
//  2. A command is *valid* if the controller ran on a fresh state and returned true. Otherwise
//     (no fresh state, controller failure, e.g. an infeasible QP) the write phase emits the
//     last valid command — hold — and counters().consecutive_held grows; a supervisor should
//     switch to a safe mode (damping) when it exceeds its limit.
//  3. Overrun = the command was ready after r_k + B. It is counted. What is written is set by
//     LoopConfig::late_result:
//       kWrite (default): the late command is written. It was computed from the newest state;
//         holding would re-send a command computed from an even older state, which the drives
//         are already applying (they hold their last set-point), so holding a *valid* result
//         only adds latency to the feedback loop.
//       kHold: the late command is discarded and the last on-time valid command is written.
//         This reproduces a deadline-driven write (a timer ISR / DMA at the deadline emits
//         whatever is ready), so a host or lock-step simulation run matches a bare-metal
//         target whose write is triggered by hardware.
//  4. Missed slots are skipped, never caught up: after a tick that ended at time d, the next
//     release is the first grid point ≥ d; a thread that wakes at w ≥ r_k + T (overslept,
//     e.g. preempted) runs at the latest grid point ≤ w. Each skipped release is counted in
//     counters().missed_slots. Catching up would burst several ticks back-to-back on stale
//     state (their commands would be overwritten within microseconds anyway) and push the
//     next deadlines further back; re-anchoring on the *original* grid keeps the phase with
//     any bus synchronised to the same clock (EtherCAT DC, the drives' cycle) and keeps the
//     long-run rate exact. Invariant after every tick:
//       ticks + missed_slots = (nextRelease() − t0) / T.
//
// Timing statistics (fixed-size histograms, no heap; see histogram.hpp for the resolution):
//   latency  wake − release          (scheduling jitter of the wait)
//   read     read phase duration
//   step     controller duration     (only ticks where it ran)
//   write    write phase duration
//   busy     wake → end of write
//   period   wake-to-wake interval   (from the second tick on)
//
// The Io policy (static dispatch only):
//   using State = …;  using Command = …;        // default-constructible, copy-assignable
//   bool read(State& out);                      // false: no fresh state this tick
//   void write(const Command& cmd);
// The controller: any callable  bool(const State&, Command&)  (a functor, a lambda, a function
// pointer); it must write every field of the Command it is given (the buffer holds an older
// command). Clock: see clock.hpp. Both are held by reference and must outlive the runner.
#pragma once

#include <cstdint>

#include "keel/loop/clock.hpp"
#include "keel/loop/histogram.hpp"

namespace keel::loop {

/// What to write when a valid command is ready after its deadline (see loop_runner.hpp).
enum class LateResult : std::uint8_t {
  kWrite = 0,  ///< write the late command (default)
  kHold = 1,   ///< discard it, write the last on-time valid command
};

struct LoopConfig {
  Nanos period = 1000000;  ///< T [ns], > 0 (1 kHz)
  Nanos budget = 0;        ///< B [ns]: command deadline after the release; ≤ 0 or > T means T
  LateResult late_result = LateResult::kWrite;
  HistogramRange latency_range{0, 1000};  ///< wake latency bins [ns] (1 µs)
  HistogramRange phase_range{0, 250};     ///< read/step/write/busy bins [ns] (0.25 µs)
  HistogramRange period_range{0, 1000};   ///< period bins [ns] (1 µs)
};

/// What the write phase of one tick emitted.
enum class TickOutcome : std::uint8_t {
  kFresh = 0,     ///< this tick's command, on time
  kLate,          ///< this tick's command, after the deadline (overrun, LateResult::kWrite)
  kHeldLate,      ///< overrun with LateResult::kHold: the last valid command
  kHeldNoState,   ///< read() reported no fresh state: controller skipped, last valid command
  kHeldInvalid,   ///< controller returned false: last valid command
};

/// Static name of an outcome.
inline const char* toString(TickOutcome o) {
  switch (o) {
    case TickOutcome::kFresh: return "fresh";
    case TickOutcome::kLate: return "late";
    case TickOutcome::kHeldLate: return "held-late";
    case TickOutcome::kHeldNoState: return "held-no-state";
    case TickOutcome::kHeldInvalid: return "held-invalid";
  }
  return "?";
}

/// Record of one tick (all times in ns on the loop's clock).
struct TickInfo {
  TickOutcome outcome = TickOutcome::kFresh;
  std::uint64_t index = 0;  ///< 0-based tick number
  Nanos release = 0;        ///< the grid release time the tick ran for
  Nanos wake = 0;           ///< when the wait returned
  Nanos ready = 0;          ///< end of the step phase (command ready)
  Nanos done = 0;           ///< end of the write phase
  std::uint32_t missed_before = 0;  ///< slots skipped because the wait overslept
  std::uint32_t missed_after = 0;   ///< slots skipped because this tick ended late
  bool overrun = false;             ///< ready > release + budget
};

struct LoopCounters {
  std::uint64_t ticks = 0;          ///< ticks run
  std::uint64_t fresh = 0;          ///< TickOutcome::kFresh
  std::uint64_t late = 0;           ///< TickOutcome::kLate
  std::uint64_t held_late = 0;      ///< TickOutcome::kHeldLate
  std::uint64_t held_no_state = 0;  ///< TickOutcome::kHeldNoState
  std::uint64_t held_invalid = 0;   ///< TickOutcome::kHeldInvalid
  std::uint64_t overruns = 0;       ///< ticks whose command was ready after the deadline
  std::uint64_t missed_slots = 0;   ///< grid releases in which no tick started
  /// Ticks that missed a deadline: woke ≥ T late, overran, or ended after the next release
  /// (one long stall is one event here but many missed_slots).
  std::uint64_t deadline_misses = 0;
  std::uint32_t consecutive_held = 0;      ///< current run of held ticks
  std::uint32_t max_consecutive_held = 0;  ///< longest run of held ticks
};

template <int NBins>
struct LoopTimingStats {
  TimingHistogram<NBins> latency, read, step, write, busy, period;
};

template <class Clock, class Io, class Controller, int NBins = 2048>
class LoopRunner {
 public:
  using State = typename Io::State;
  using Command = typename Io::Command;

  /// initial_command is what the write phase emits until the first valid command (e.g. zero
  /// torque or a damping set-point).
  LoopRunner(Clock& clock, Io& io, Controller& controller, const LoopConfig& config,
             const Command& initial_command)
      : clock_(clock), io_(io), controller_(controller), config_(config) {
    if (config_.period <= 0) config_.period = 1000000;
    if (config_.budget <= 0 || config_.budget > config_.period) config_.budget = config_.period;
    commands_[0] = initial_command;
    commands_[1] = initial_command;
    resetStatistics();
  }

  /// Anchors the grid: the first release is at t0 [ns]. Resets counters and histograms.
  void start(Nanos t0) {
    t0_ = t0;
    release_ = t0;
    started_ = true;
    have_wake_ = false;
    resetStatistics();
  }
  /// Anchors the grid one period from now.
  void start() { start(clock_.now() + config_.period); }

  /// Waits for the next release and runs one tick (starts the loop if needed).
  TickInfo tick() {
    if (!started_) start();
    const Nanos T = config_.period;
    TickInfo info;
    clock_.waitUntil(release_);
    info.wake = clock_.now();
    if (info.wake - release_ >= T) {  // overslept: run for the latest grid point ≤ wake
      const Nanos m = (info.wake - release_) / T;
      release_ += m * T;
      info.missed_before = static_cast<std::uint32_t>(m);
      counters_.missed_slots += static_cast<std::uint64_t>(m);
    }
    info.release = release_;
    info.index = counters_.ticks;

    const bool fresh_state = io_.read(state_);
    const Nanos t_read = clock_.now();
    bool valid = false;
    info.ready = t_read;
    const int candidate = 1 - valid_;
    if (fresh_state) {
      valid = controller_(static_cast<const State&>(state_), commands_[candidate]);
      info.ready = clock_.now();
    }
    info.overrun = info.ready > release_ + config_.budget;

    if (!fresh_state) {
      info.outcome = TickOutcome::kHeldNoState;
    } else if (!valid) {
      info.outcome = TickOutcome::kHeldInvalid;
    } else if (info.overrun && config_.late_result == LateResult::kHold) {
      info.outcome = TickOutcome::kHeldLate;
    } else {
      valid_ = candidate;  // double buffer: this command becomes the last valid one
      info.outcome = info.overrun ? TickOutcome::kLate : TickOutcome::kFresh;
    }
    io_.write(static_cast<const Command&>(commands_[valid_]));
    info.done = clock_.now();

    // Statistics.
    timing_.latency.record(info.wake - info.release);
    if (have_wake_) timing_.period.record(info.wake - last_wake_);
    last_wake_ = info.wake;
    have_wake_ = true;
    timing_.read.record(t_read - info.wake);
    if (fresh_state) timing_.step.record(info.ready - t_read);
    timing_.write.record(info.done - info.ready);
    timing_.busy.record(info.done - info.wake);
    count(info);

    // Next release: the first grid point ≥ done (skip, never burst).
    Nanos next = release_ + T;
    if (info.done > next) {
      const Nanos m = (info.done - next + T - 1) / T;
      next += m * T;
      info.missed_after = static_cast<std::uint32_t>(m);
      counters_.missed_slots += static_cast<std::uint64_t>(m);
    }
    release_ = next;
    if (info.missed_before > 0 || info.missed_after > 0 || info.overrun) ++counters_.deadline_misses;
    return info;
  }

  /// Runs n ticks.
  void run(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) tick();
  }

  const LoopCounters& counters() const { return counters_; }
  const LoopTimingStats<NBins>& timing() const { return timing_; }
  const LoopConfig& config() const { return config_; }
  /// The command the write phase emits when it holds.
  const Command& lastValidCommand() const { return commands_[valid_]; }
  /// The most recent state read (valid after a successful read).
  const State& state() const { return state_; }
  Nanos anchor() const { return t0_; }           ///< t0 [ns]
  Nanos nextRelease() const { return release_; } ///< the next grid release [ns]

  /// Clears counters and histograms (keeps the schedule).
  void resetStatistics() {
    counters_ = LoopCounters{};
    timing_.latency.setRange(config_.latency_range);
    timing_.read.setRange(config_.phase_range);
    timing_.step.setRange(config_.phase_range);
    timing_.write.setRange(config_.phase_range);
    timing_.busy.setRange(config_.phase_range);
    timing_.period.setRange(config_.period_range);
  }

 private:
  void count(const TickInfo& info) {
    LoopCounters& c = counters_;
    ++c.ticks;
    if (info.overrun) ++c.overruns;
    bool held = true;
    switch (info.outcome) {
      case TickOutcome::kFresh: ++c.fresh; held = false; break;
      case TickOutcome::kLate: ++c.late; held = false; break;
      case TickOutcome::kHeldLate: ++c.held_late; break;
      case TickOutcome::kHeldNoState: ++c.held_no_state; break;
      case TickOutcome::kHeldInvalid: ++c.held_invalid; break;
    }
    c.consecutive_held = held ? c.consecutive_held + 1u : 0u;
    if (c.consecutive_held > c.max_consecutive_held) c.max_consecutive_held = c.consecutive_held;
  }

  Clock& clock_;
  Io& io_;
  Controller& controller_;
  LoopConfig config_;
  State state_{};
  Command commands_[2];
  int valid_ = 0;
  Nanos t0_ = 0, release_ = 0, last_wake_ = 0;
  bool started_ = false, have_wake_ = false;
  LoopCounters counters_;
  LoopTimingStats<NBins> timing_;
};

}  // namespace keel::loop
