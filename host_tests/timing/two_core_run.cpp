// The two-core run (issue 5): the G1 controller in keel::loop::LoopRunner at 1 kHz, pinned to
// one core, fed from a recorded keel-sim closed loop by a thread on the other core, through
// SPSC channels (state in, torques out, log records out).
//
//   keel_g1_two_core_run <recording> [seconds = 60] [log file = two_core_log.bin] [spin µs = 0]
//                        [mode = replay | capped]
//
// mode capped: every tick at the QP's iteration cap, in the loop as it runs (cold caches after
// each sleep, the other core busy feeding and logging): the controller's QP made infeasible after
// configureG1 (makeQpInfeasible, g1_workload.hpp: μ = 0, torque limits at 0.5 %, cold), so each
// QP runs to the controller's cap and the tick takes the fallback. It measures the worst-case
// tick of the deadline bound (README "Timing", host_tests/timing/README.md) where it counts, in
// the loop. The fidelity check and the status gate do not apply there (every tick is a fallback
// by construction); instead every tick must be a fallback whose QP stopped at the cap (or was
// certified infeasible sooner, which happens around a contact switch), at the cap in ≥ 95 %. CTest
// keel_timing_two_core_run_capped runs 5 s of it.
// spin > 0: the control loop uses PosixSpinClock (clock_posix.hpp) — it sleeps until `spin` µs
// before each release and polls the clock from there (spin ≥ 1000: never sleeps). The CTest
// runs the default, spin 0 (clock_nanosleep up to the deadline).
//
// Input. The recording is made at test time by keel-sim (CTest fixture keel_timing_record:
// single_leg with a 30 %-of-LIP-bound pelvis push at 0.25 s — stand, push, weight shift,
// lift-off ramp, single support, touch-down ramp, shift back; G1RecordedTick per tick, see
// g1_workload.hpp). Simbody runs slower than real time under load, so the plant is not in the
// loop: the feeder replays what the controller read in closed loop at real-time pace, wrapping
// around at the end (the sequence starts and ends in the same stance, so the wrap is a small
// state jump). Only the controller is measured; the plant's torques are not fed back.
// Fidelity check (before the real-time part, off the clock): a fresh controller fed the
// recording tick by tick sees exactly what keel-sim's controller saw, so its torques must equal
// the recorded ones bit for bit (same configuration, g1_workload.hpp configureG1): the replayed
// input is the recorded closed loop. (In real time an input can be skipped, after which the
// controller's history — warm start, ramp timing — legitimately differs from the recording.)
//
// Threads. Control: CPU = last allowed, SCHED_FIFO 80 when permitted, mlockall, 256 KiB stack
// pre-faulted; LoopRunner<PosixClock> (absolute deadlines, skip-never-catch-up overrun policy,
// loop_runner.hpp) whose read phase takes the newest input (tryPopLatest: the references are
// levels, so a skipped input loses no contact switch), whose step is applyRefs + tick(), and
// whose write phase pushes the torques; the step also pushes one log record. Feeder/logger:
// the first allowed CPU, SCHED_FIFO 70 when permitted; on its own 1 kHz grid half a period
// before the control releases it pushes input k, drains the torques (fidelity check) and the
// log records (written to the log file with write(2), per-kind tick-time histograms).
//
// Allocation: a counting malloc/operator new replacement (ALLOC_COUNTER) counts every
// allocation of every thread from the moment both threads finished their set-up to the end of
// the run; the count must be 0. Each tick also records the counter before and after tick():
// ticks_with_alloc must be 0.
//
// Gates (generous: shared 2-core VMs with 4–19 ms wake-up spikes, up to 100 ms stalls under
// load, ../shared/NOTES.md; never a single wall-clock maximum):
//   every grid slot accounted:     ticks + missed slots = run length / T
//   deadline misses                < 5 % of the ticks
//   missed slots                   < 15 % of the slots
//   median period                  within 1 % of 1 ms
//   median controller step         < 500 µs (typ. 40–60 µs)
//   allocations                    = 0 (whole run, all threads), ticks with an allocation = 0
//   controller status ok           in ≥ 99 % of the ticks (the recorded run itself has ~12
//                                  fallback ticks per pass: joint-limit input check during the
//                                  shift back, host_tests/sim/README.md "Not met yet")
//   fidelity                       every recorded tick reproduced bit for bit (off the clock)
//   log records lost               < 1 %
// Exit 0 when all hold. Everything is printed (latency/period/step histograms, per kind).
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

#include "cli_number.hpp"
#include "alloc_counter.hpp"
#include "g1_workload.hpp"
#include "keel/loop/clock_posix.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/rt_setup.hpp"
#include "keel/loop/spsc_channel.hpp"

namespace {

using namespace keel::loop;
using namespace keel::timing;

using Ctrl = G1Controller<keel::test::MonotonicClock>;  // CLOCK_MONOTONIC, as PosixClock

struct StateMsg {
  std::uint64_t seq;
  G1Input in;
};
struct CommandMsg {
  std::uint64_t seq;
  double tau[kNj];
  std::uint8_t status;
};
struct LogRecord {
  std::uint64_t seq;
  std::int64_t t_total_ns, t_update_ns, t_assemble_ns, t_solve_ns;
  std::int32_t qp_iterations;
  std::uint8_t status, kind;
};
using StateChannel = SpscChannel<StateMsg, 8>;
using CommandChannel = SpscChannel<CommandMsg, 64>;
using LogChannel = SpscChannel<LogRecord, 4096>;

struct ChannelIo {
  using State = StateMsg;
  using Command = CommandMsg;
  StateChannel* state_in;
  CommandChannel* torque_out;
  bool read(State& s) { return state_in->tryPopLatest(s); }
  void write(const Command& c) { torque_out->tryPush(c); }
};

struct ControlStep {
  Ctrl* ctrl;
  LogChannel* log;
  static constexpr int kQpStatuses = static_cast<int>(keel::qp::Status::kBadInput) + 1;
  std::uint64_t steps = 0, ticks_with_alloc = 0, not_ok = 0, at_cap = 0;
  std::uint64_t qp_status[kQpStatuses] = {};  // ticks per keel::qp::Status
  bool operator()(const StateMsg& s, CommandMsg& c) {
    const std::size_t a0 = keel::test::allocationCount();
    ++steps;
    applyRefs(*ctrl, s.in.r);
    const TickKind kind = classify(*ctrl);
    const Eigen::Map<const Eigen::Matrix<double, kNq, 1>> q(s.in.q);
    const Eigen::Map<const Eigen::Matrix<double, kNv, 1>> v(s.in.v);
    const auto& out = ctrl->tick(q, v);
    if (keel::test::allocationCount() != a0) ++ticks_with_alloc;
    c.seq = s.seq;
    std::memcpy(c.tau, out.tau.data(), sizeof c.tau);
    c.status = static_cast<std::uint8_t>(out.status);
    if (out.status != keel::wbc::ControllerStatus::kOk) ++not_ok;
    if (qpStoppedAtCap(*ctrl, out)) ++at_cap;
    ++qp_status[static_cast<int>(out.qp_status)];
    LogRecord r;
    r.seq = s.seq;
    r.t_total_ns = out.t_total_ns;
    r.t_update_ns = out.t_update_ns;
    r.t_assemble_ns = out.t_assemble_ns;
    r.t_solve_ns = out.t_solve_ns;
    r.qp_iterations = out.qp_iterations;
    r.status = c.status;
    r.kind = static_cast<std::uint8_t>(kind);
    log->tryPush(r);
    return true;  // a fallback tick's torques are still the controller's command
  }
};

template <typename ClockT>
using Runner = LoopRunner<ClockT, ChannelIo, ControlStep>;

void printHistogram(const char* name, const TimingHistogram<2048>& h) {
  std::printf("  %-22s n=%-7" PRIu64 " min %8.1f  p50 %8.1f  p99 %8.1f  p99.9 %8.1f  max %9.1f  mean %7.1f us (overflow %" PRIu64
              ")\n",
              name, h.count(), h.min() * 1e-3, h.percentile(0.5) * 1e-3, h.percentile(0.99) * 1e-3,
              h.percentile(0.999) * 1e-3, h.max() * 1e-3, h.mean() * 1e-3, h.overflow());
}

/// Jitter histogram: counts per latency band [µs].
void printBands(const char* name, const TimingHistogram<2048>& h) {
  const double edges_us[] = {0, 10, 20, 50, 100, 200, 500, 1000, 2000};
  std::printf("  %s histogram (us):", name);
  const int nb = sizeof(edges_us) / sizeof(edges_us[0]);
  for (int b = 0; b < nb; ++b) {
    const Nanos lo = Nanos(edges_us[b] * 1000), hi = b + 1 < nb ? Nanos(edges_us[b + 1] * 1000) : h.hi();
    std::uint64_t n = 0;
    for (int i = 0; i < h.numBins(); ++i)
      if (h.binLo(i) >= lo && h.binLo(i) < hi) n += h.bin(i);
    if (b + 1 < nb)
      std::printf("  [%g,%g) %" PRIu64, edges_us[b], edges_us[b + 1], n);
    else
      std::printf("  [%g,%g) %" PRIu64, edges_us[b], h.hi() * 1e-3, n);
  }
  std::printf("  >=%g %" PRIu64 "\n", h.hi() * 1e-3, h.overflow());
}

bool readRecording(const char* path, std::vector<G1RecordedTick>* out) {
  FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  char magic[8];
  std::int64_t per = 0, n = 0;
  bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, kRecordingMagic, 8) == 0 &&
            std::fread(&per, 8, 1, f) == 1 && std::fread(&n, 8, 1, f) == 1 &&
            per == std::int64_t(sizeof(G1RecordedTick) / sizeof(double)) && n > 0 && n < 100000000;
  if (ok) {
    out->resize(std::size_t(n));
    ok = std::fread(out->data(), sizeof(G1RecordedTick), out->size(), f) == out->size();
  }
  std::fclose(f);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 6) {
    std::fprintf(stderr, "usage: keel_g1_two_core_run <recording> [seconds] [log file] [spin us] [replay|capped]\n");
    return 2;
  }
  const bool capped = argc > 5 && std::strcmp(argv[5], "capped") == 0;
  if (argc > 5 && !capped && std::strcmp(argv[5], "replay") != 0) {
    std::fprintf(stderr, "keel_g1_two_core_run: mode must be replay or capped, not '%s'\n", argv[5]);
    return 2;
  }
  double seconds = 60.0, spin_us = 0.0;
  const char* log_path = argc > 3 ? argv[3] : "two_core_log.bin";
  if ((argc > 2 && !keel::test::realArg("keel_g1_two_core_run", "seconds", argv[2], 1e-3, 86400, seconds)) ||
      (argc > 4 && !keel::test::realArg("keel_g1_two_core_run", "spin us", argv[4], 0, 1000, spin_us)))
    return 2;
  std::vector<G1RecordedTick> rec;
  if (!readRecording(argv[1], &rec)) {
    std::fprintf(stderr, "cannot read the recording %s\n", argv[1]);
    return 2;
  }
  // Fidelity, off the clock (replay mode only: a capped controller's torques are the fallback's).
  std::uint64_t compared = 0, mismatched = 0, replay_not_ok = 0;
  if (capped) {
    std::printf("mode capped: every tick's QP made infeasible and run to the controller's cap; fidelity check "
                "skipped\n");
  } else {
    auto c = std::make_unique<Ctrl>();
    g1::Data<double> d;
    configureG1(*c, nominalStance(d));
    for (const G1RecordedTick& t : rec) {
      const auto& out = tickFromInput(*c, t.in);
      ++compared;
      if (std::memcmp(out.tau.data(), t.tau, sizeof t.tau) != 0) ++mismatched;
      if (out.status != keel::wbc::ControllerStatus::kOk) ++replay_not_ok;
    }
    std::printf("fidelity: %" PRIu64 " recorded ticks replayed off the clock, %" PRIu64 " torque vectors differ from "
                "keel-sim's (bitwise); %" PRIu64 " not-ok (fallback) ticks in one pass\n",
                compared, mismatched, replay_not_ok);
  }
#ifdef KEEL_SANITIZE
  // The counting malloc replacement conflicts with ASan's allocator: not linked, gates skipped.
  constexpr bool kCountAllocations = false;
  std::printf("KEEL_SANITIZE build: allocation gates SKIPPED (no counting malloc replacement)\n");
#else
  constexpr bool kCountAllocations = true;
  if (!keel::test::allocCounterLinked()) {
    std::fprintf(stderr, "the allocation counter is not linked\n");
    return 2;
  }
#endif
  const long n_rec = long(rec.size());
  const int ncpu = int(std::thread::hardware_concurrency());
  const int cpu_ctrl = ncpu > 1 ? ncpu - 1 : 0, cpu_feed = 0;
  std::printf("recording %s: %ld ticks (%.2f s); run %.1f s; control CPU %d, feeder CPU %d; wait: %s\n", argv[1],
              n_rec, n_rec * 1e-3, seconds, cpu_ctrl, cpu_feed,
              spin_us > 0 ? "sleep, then poll the clock for the last spin us (PosixSpinClock)" : "clock_nanosleep");
  if (spin_us > 0) std::printf("spin: %.0f us before each release\n", spin_us);

  auto state_in = std::make_unique<StateChannel>();
  auto torque_out = std::make_unique<CommandChannel>();
  auto log_ch = std::make_unique<LogChannel>();
  auto ctrl = std::make_unique<Ctrl>();
  {
    g1::Data<double> d;
    configureG1(*ctrl, nominalStance(d));
  }
  if (capped) makeQpInfeasible(*ctrl);
  const int fd = ::open(log_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    std::fprintf(stderr, "cannot open %s\n", log_path);
    return 2;
  }

  constexpr Nanos kT = 1000000;
  const Nanos run_ns = Nanos(seconds * 1e9);
  std::atomic<int> ready{0};
  std::atomic<bool> go{false}, control_done{false}, feeder_done{false};
  std::atomic<Nanos> t0{0};
  // results
  RtReport rt_ctrl, rt_feed;
  LoopCounters counters;
  Nanos span = 0;
  auto timing = std::make_unique<LoopTimingStats<2048>>();
  ControlStep step{ctrl.get(), log_ch.get()};
  // feeder/logger results
  std::uint64_t commands = 0, records = 0, log_bytes = 0, seq_gaps = 0;
  auto by_kind = std::make_unique<TimingHistogram<2048>[]>(3);
  auto parts = std::make_unique<TimingHistogram<2048>[]>(3);  // update, assemble, solve
  // 0.25 µs bins up to 512 µs; 0.5 µs up to 1 024 µs in capped mode (ticks of 0.1–0.5 ms)
  const HistogramRange phase_range{0, capped ? 500 : 250};
  for (int k = 0; k < 3; ++k) {
    by_kind[k].setRange(phase_range);
    parts[k].setRange(phase_range);
  }
  std::uint64_t kind_count[3] = {0, 0, 0}, max_iter_kind[3] = {0, 0, 0};

  std::thread control([&] {
    RtRequest req;
    req.cpu = cpu_ctrl;
    req.fifo_priority = 80;
    req.lock_memory = true;
    req.prefault_stack_kib = 256;
    rt_ctrl = applyRealtimeSetup(req);
    ChannelIo io{state_in.get(), torque_out.get()};
    LoopConfig cfg;
    cfg.period = kT;
    cfg.phase_range = phase_range;
    auto run = [&](auto& clock) {
      using ClockT = std::remove_reference_t<decltype(clock)>;
      auto loop = std::make_unique<Runner<ClockT>>(clock, io, step, cfg, CommandMsg{});
      ready.fetch_add(1);
      while (!go.load(std::memory_order_acquire)) PosixClock::waitUntil(PosixClock::now() + 100000);
      loop->start(t0.load());
      while (loop->nextRelease() - loop->anchor() < run_ns) loop->tick();
      counters = loop->counters();
      span = loop->nextRelease() - loop->anchor();
      *timing = loop->timing();
    };
    if (spin_us > 0) {
      PosixSpinClock clock(Nanos(spin_us * 1e3));
      run(clock);
    } else {
      PosixClock clock;
      run(clock);
    }
    control_done.store(true, std::memory_order_release);
  });

  std::thread feeder([&] {
    RtRequest req;
    req.cpu = cpu_feed;
    req.fifo_priority = 70;
    req.prefault_stack_kib = 128;
    rt_feed = applyRealtimeSetup(req);
    static LogRecord buf[256];
    int nbuf = 0;
    std::uint64_t last_seq = 0;
    bool first = true;
    ready.fetch_add(1);
    while (!go.load(std::memory_order_acquire)) PosixClock::waitUntil(PosixClock::now() + 100000);
    const Nanos base = t0.load() - kT / 2;
    StateMsg msg;
    CommandMsg cmd;
    LogRecord lr;
    for (std::uint64_t k = 0;; ++k) {
      const Nanos release = base + Nanos(k) * kT;
      PosixClock::waitUntil(release);
      // a late feeder catches up on its grid: skip inputs it could not send in time
      const Nanos now = PosixClock::now();
      if (now - release >= kT) k += std::uint64_t((now - release) / kT);
      msg.seq = k;
      msg.in = rec[std::size_t(k % std::uint64_t(n_rec))].in;
      state_in->tryPush(msg);
      while (torque_out->tryPop(cmd)) {
        ++commands;
        if (!first && cmd.seq != last_seq + 1) ++seq_gaps;  // inputs the controller never saw
        first = false;
        last_seq = cmd.seq;
      }
      while (log_ch->tryPop(lr)) {
        ++records;
        const int kd = lr.kind < 3 ? lr.kind : 0;
        ++kind_count[kd];
        by_kind[kd].record(lr.t_total_ns);
        parts[0].record(lr.t_update_ns);
        parts[1].record(lr.t_assemble_ns);
        parts[2].record(lr.t_solve_ns);
        if (std::uint64_t(lr.qp_iterations) > max_iter_kind[kd]) max_iter_kind[kd] = std::uint64_t(lr.qp_iterations);
        buf[nbuf++] = lr;
        if (nbuf == 256) {
          const ssize_t w = ::write(fd, buf, sizeof buf);
          if (w > 0) log_bytes += std::uint64_t(w);
          nbuf = 0;
        }
      }
      if (control_done.load(std::memory_order_acquire)) break;
    }
    if (nbuf > 0) {
      const ssize_t w = ::write(fd, buf, sizeof(LogRecord) * std::size_t(nbuf));
      if (w > 0) log_bytes += std::uint64_t(w);
    }
    feeder_done.store(true, std::memory_order_release);
  });

  while (ready.load() < 2) PosixClock::waitUntil(PosixClock::now() + 1000000);
  std::size_t allocs = 0;
  {
    keel::test::AllocationGuard guard;  // armed from here to the end of the run, all threads
    t0.store(PosixClock::now() + 5 * kT);
    go.store(true, std::memory_order_release);
    while (!feeder_done.load(std::memory_order_acquire)) PosixClock::waitUntil(PosixClock::now() + 10000000);
    allocs = guard.count();
  }
  control.join();
  feeder.join();
  ::close(fd);

  char text[1024];
  rt_ctrl.format(text, sizeof text);
  std::printf("control thread real-time setup:\n%s", text);
  rt_feed.format(text, sizeof text);
  std::printf("feeder thread real-time setup:\n%s", text);
  const std::uint64_t slots = counters.ticks + counters.missed_slots;
  std::printf("\nslots %" PRIu64 ", ticks %" PRIu64 ", missed slots %" PRIu64 " (%.3f %%), deadline misses %" PRIu64
              " (%.3f %%), overruns %" PRIu64 ", held (no fresh state) %" PRIu64 "\n",
              slots, counters.ticks, counters.missed_slots, 100.0 * double(counters.missed_slots) / double(slots),
              counters.deadline_misses, 100.0 * double(counters.deadline_misses) / double(counters.ticks),
              counters.overruns, counters.held_no_state);
  printHistogram("wake latency", timing->latency);
  printBands("wake latency (jitter)", timing->latency);
  printHistogram("period", timing->period);
  printHistogram("step (controller)", timing->step);
  printHistogram("busy (wake->written)", timing->busy);
  const char* pn[3] = {"  of which update", "  of which assembly", "  of which QP"};
  for (int k = 0; k < 3; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "tick %s", toString(static_cast<TickKind>(k)));
    printHistogram(name, by_kind[k]);
    std::printf("    (%" PRIu64 " ticks, max QP iterations %" PRIu64 ")\n", kind_count[k], max_iter_kind[k]);
  }
  for (int k = 0; k < 3; ++k) printHistogram(pn[k], parts[k]);
  std::printf("allocations during the run (all threads): %zu; ticks with an allocation: %" PRIu64 "\n", allocs,
              step.ticks_with_alloc);
  std::printf("controller not ok: %" PRIu64 "; torques received %" PRIu64 "; log records %" PRIu64 " (%" PRIu64
              " bytes written), dropped: state %u superseded %u, torque %u, log %u\n",
              step.not_ok, commands, records, log_bytes, state_in->dropped(), state_in->superseded(),
              torque_out->dropped(), log_ch->dropped());
  std::printf("torque sequence gaps (inputs superseded or lost before a tick): %" PRIu64 "\n", seq_gaps);
  const std::uint64_t certified = step.qp_status[static_cast<int>(keel::qp::Status::kInfeasible)];
  if (capped)
    std::printf("controller ticks (the loop's ticks but those held without a fresh state) %" PRIu64
                ": QP stopped at the controller's cap of %d in %" PRIu64 ", certified infeasible below the cap in %" PRIu64 "\n",
                step.steps, ctrl->qp_settings.max_iter, step.at_cap, certified);
  std::printf("QP status per tick:");
  for (int k = 0; k < ControlStep::kQpStatuses; ++k)
    std::printf(" %s %" PRIu64, keel::qp::toString(static_cast<keel::qp::Status>(k)), step.qp_status[k]);
  std::printf("\n");

  bool ok = true;
  auto check = [&](bool c, const char* what) {
    std::printf("  [%s] %s\n", c ? "ok" : "FAIL", what);
    ok = ok && c;
  };
  std::printf("\ngates:\n");
  check(slots == std::uint64_t(span / kT), "every grid slot is a tick or a counted missed slot");
  check(double(counters.deadline_misses) < 0.05 * double(counters.ticks), "deadline misses < 5 % of the ticks");
  check(double(counters.missed_slots) < 0.15 * double(slots), "missed slots < 15 % of the slots");
  check(std::abs(double(timing->period.percentile(0.5) - kT)) <= 0.01 * kT, "median period within 1 % of 1 ms");
  check(timing->step.percentile(0.5) < 500000, "median controller step < 500 us");
  if (kCountAllocations) {
    check(allocs == 0, "no allocation in the whole run (all threads)");
    check(step.ticks_with_alloc == 0, "no tick allocated");
  }
  if (capped) {
    // Around a contact switch the infeasibility certificate can take fewer than 50 iterations
    // (51 of 5 000 ticks, 43 at most, 2026-12-18): those ticks end kInfeasible, sooner.
    check(step.steps > 0 && step.not_ok == step.steps && step.at_cap + certified == step.steps,
          "every tick is a fallback: its QP stopped at the controller's cap or was certified infeasible");
    check(double(step.at_cap) >= 0.95 * double(step.steps), "the QP stopped at the cap in >= 95 % of the ticks");
  } else {
    check(double(step.not_ok) <= 0.01 * double(counters.ticks), "controller status ok in >= 99 % of the ticks");
    check(compared == std::uint64_t(n_rec) && mismatched == 0, "the replay reproduces keel-sim's torques bit for bit");
  }
  check(double(log_ch->dropped()) < 0.01 * double(counters.ticks + 1), "log records lost < 1 %");
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
