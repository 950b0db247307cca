// keel_g1_tick_bench: the G1 controller's full tick (generated dynamics, task and constraint
// assembly, QP, torques) timed per tick type, ≥ 100 000 ticks each (issue 5 performance targets:
// double support median ≤ 30 µs and p99.9 ≤ 50 µs; single support and contact switches within
// the same budget).
//
//   taskset -c 1 keel_g1_tick_bench [ticks per type = 100000] [double|single|switch|capped|all]
//                                   [back-to-back|paced]
//
// Pacing (third argument):
//   back-to-back (default) — each tick starts as soon as the previous one (and its reference run)
//            has finished: the core never idles, which is the bench of the tick's cost;
//   paced  — each tick starts at the next 1 ms release of keel::loop::LoopRunner on PosixClock
//            (clock_nanosleep with TIMER_ABSTIME; the loop's schedule: missed slots skipped,
//            never caught up), after a real-time setup of the bench thread
//            (SCHED_FIFO 80, 256 KiB of stack pre-faulted; each step's outcome printed, a refused
//            step does not stop the run): the tick as the 1 kHz control loop runs it, with the
//            core idle between ticks, without the loop's channels and threads (those are the
//            two-core run's, host_tests/timing/README.md §1). 100 000 ticks take 100 s per type.
//
// Timing: the controller's own Clock hook (CLOCK_MONOTONIC around the whole tick(), ~30 ns a
// read), so preemption by other jobs on a shared machine shows up in the tail (p99.9, max): run
// it pinned and when the machine is quiet. First a census of the core's interruptions and a replay
// of them (census(): the p99.9 that interruptions alone give a constant-work tick). Inputs: the
// synthetic sequence (g1_workload.hpp), periodic over 10 s, so there is no jump at the wrap:
//   double — the 10 s sequence with the right foot held down (CoM shift and back, arm motion);
//   single — the right foot lifted for good after a warm-up lift-off (not timed), swing task on;
//   switch — the right foot toggled every 50 ticks (ramp-down 50 ticks, touch-down, ramp-up 50
//            ticks, ...), only ticks with a ramp active are timed;
//   capped — the double-support sequence made infeasible (μ = 0, torque limits at 0.5 %) and the
//            QP cold-started every tick, so every tick runs the QP to the controller's iteration
//            cap (kControllerQpIterationCap) and takes the fallback: the time of the worst case
//            the cap allows (the instruction gate's at_cap tick, host_tests/timing/README.md §3).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cli_number.hpp"
#include "g1_workload.hpp"
#include "keel/loop/clock_posix.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/rt_setup.hpp"

namespace {

using namespace keel::timing;
using Ctrl = G1Controller<keel::test::MonotonicClock>;

struct Stats {
  double median, p99, p999, max, mean;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  auto at = [&](double p) {
    size_t r = size_t(p * double(n) + 0.999999);  // nearest rank
    if (r < 1) r = 1;
    if (r > n) r = n;
    return v[r - 1];
  };
  double s = 0;
  for (double x : v) s += x;
  return {at(0.5), at(0.99), at(0.999), v[n - 1], s / double(n)};
}

double nowUs() { return 1e-3 * double(keel::test::MonotonicClock::nowNs()); }  // the controller's clock

volatile double g_sink = 0;  // keeps the reference chain from being optimised away

/// The reference workload: `iters` dependent multiply-adds (with -ffp-contract=off, a multiply
/// then an add: ~8 cycles of latency per step, no memory access). Returns its duration in µs.
double referenceRunUs(long iters) {
  double a = g_sink;
  const double t0 = nowUs();
  for (long i = 0; i < iters; ++i) a = a * 0.9999999 + 1e-7;
  const double t1 = nowUs();
  g_sink = a;
  return t1 - t0;
}

/// Iteration count that makes the reference's median `target_us` (median of 2001 runs, twice).
long calibrateReference(double target_us) {
  long iters = 10000;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> t(2001);
    for (double& x : t) x = referenceRunUs(iters);
    std::nth_element(t.begin(), t.begin() + 1000, t.end());
    iters = std::max<long>(1, long(double(iters) * target_us / t[1000]));
  }
  return iters;
}

/// Interruption census: back-to-back clock reads for `seconds`; a gap > 2 µs is an interruption
/// (timer interrupt, hypervisor exit, another task).
///
/// Then a replay of that timeline (a model, printed as such): a piece of constant work of T µs
/// started at any instant t of the census (1 µs grid, not inside a gap) takes T plus every gap
/// that begins before it ends (each gap extends its end). The p99.9 of that over all t is what
/// this core's interruptions alone do to a T µs tick; it is printed for a few T with the largest
/// T whose p99.9 stays ≤ 50 µs (issue 5's target). The constant 30 µs reference workload of
/// run() is the check of the model: its measured p99.9 should be near the replay's for T = 30.
void census(double seconds) {
  struct Gap {
    double at, len;  // start from the census start, length [µs]
  };
  std::vector<Gap> g;
  g.reserve(1 << 20);
  const double t0 = nowUs(), end = t0 + 1e6 * seconds;
  double last = t0;
  for (;;) {
    const double t = nowUs();
    if (t - last > 2.0 && g.size() < g.capacity()) g.push_back({last - t0, t - last});
    last = t;
    if (t > end) break;
  }
  if (g.empty()) {
    std::printf("interruptions: none > 2 us in %.0f s\n", seconds);
    return;
  }
  std::vector<double> len;
  len.reserve(g.size());
  double lost = 0;
  for (const Gap& x : g) {
    len.push_back(x.len);
    lost += x.len;
  }
  std::sort(len.begin(), len.end());
  const size_t m = len.size();
  std::printf("interruptions of this core (gaps > 2 us between clock reads, %.0f s): %.0f/s, %.2f %% of the time lost, "
              "gap median %.1f  p99 %.1f  max %.1f us\n",
              seconds, double(m) / seconds, 100.0 * lost / (1e6 * seconds), len[m / 2], len[m * 99 / 100], len[m - 1]);
  // The replay. extra(T, t) = the gaps a T µs piece started at t collects (g is in time order).
  const double span = 1e6 * seconds - 200.0;  // the last 200 µs: not enough timeline after them
  auto p999 = [&](double T) {
    std::vector<double> extra;
    extra.reserve(size_t(span) + 1);
    size_t first = 0;  // the first gap that ends after t
    for (double t = 0; t < span; t += 1.0) {
      while (first < g.size() && g[first].at + g[first].len <= t) ++first;
      if (first < g.size() && g[first].at <= t) continue;  // t inside a gap: the core is not running
      double e = t + T, x = 0;
      for (size_t k = first; k < g.size() && g[k].at < e; ++k) {
        x += g[k].len;
        e += g[k].len;
      }
      extra.push_back(x);
    }
    const size_t r = size_t(0.999 * double(extra.size()));
    std::nth_element(extra.begin(), extra.begin() + long(r), extra.end());
    return T + extra[r];
  };
  double at[51] = {};  // at[T]: the replay's p99.9 for T µs of work, T = 1 … 50
  int t_star = 0;
  for (int T = 1; T <= 50; ++T) {
    at[T] = p999(double(T));
    if (at[T] <= 50.0) t_star = T;
  }
  std::printf("  replay of these interruptions (a model): constant work of 10 / 20 / 30 / 40 us -> p99.9 %.1f / %.1f / "
              "%.1f / %.1f us; p99.9 <= 50 us for work up to %d us\n",
              at[10], at[20], at[30], at[40], t_star);
}

/// The paced mode's loop: keel::loop::LoopRunner on PosixClock at its default 1 kHz, with no
/// state to read and no command to write; its controller is the bench's tick body.
struct NoIo {
  struct State {};
  using Command = State;
  bool read(State&) { return true; }
  void write(const Command&) {}
};
template <class Body>
struct BodyStep {
  Body* body;
  bool operator()(const NoIo::State&, NoIo::Command&) {
    (*body)();
    return true;
  }
};

int run(const std::string& type, long n, long ref_iters, bool paced) {
  auto gen = std::make_unique<SyntheticG1>();
  auto c = std::make_unique<Ctrl>();
  configureG1(*c, gen->q0);
  std::vector<double> tot, upd, asmb, qp, ref;
  tot.reserve(size_t(n));
  ref.reserve(size_t(n));
  upd.reserve(size_t(n));
  asmb.reserve(size_t(n));
  qp.reserve(size_t(n));
  long iters = 0, max_iters = 0, not_ok = 0, k = 0, at_cap = 0;
  const bool capped = type == "capped";
  const TickKind want = type == "double" || capped ? TickKind::kDoubleSupport
                        : type == "single"         ? TickKind::kSingleSupport
                                                   : TickKind::kContactSwitch;
  if (capped) makeQpInfeasible(*c);
  G1Input in;
  // One tick of the sequence (and, when it is of the wanted kind, its record and a reference run).
  auto body = [&] {
    gen->input(k, in);
    if (type == "double" || capped) {
      in.r.right_down = 1;
      in.r.swing = 0;
    } else if (type == "single") {
      in.r.right_down = 0;
      in.r.swing = 1;
    } else {
      const bool down = (k / 50) % 2 == 0;
      in.r.right_down = down ? 1 : 0;
      in.r.swing = down ? 0 : 1;
    }
    applyRefs(*c, in.r);
    const TickKind kind = classify(*c);
    const Eigen::Map<const Eigen::Matrix<double, kNq, 1>> q(in.q);
    const Eigen::Map<const Eigen::Matrix<double, kNv, 1>> v(in.v);
    const auto& out = c->tick(q, v);
    ++k;
    if (kind != want || k < 200) return;  // warm-up: caches, the first lift-off
    tot.push_back(1e-3 * double(out.t_total_ns));
    upd.push_back(1e-3 * double(out.t_update_ns));
    asmb.push_back(1e-3 * double(out.t_assemble_ns));
    qp.push_back(1e-3 * double(out.t_solve_ns));
    ref.push_back(referenceRunUs(ref_iters));
    iters += out.qp_iterations;
    max_iters = std::max<long>(max_iters, out.qp_iterations);
    if (out.status != keel::wbc::ControllerStatus::kOk) ++not_ok;
    if (qpStoppedAtCap(*c, out)) ++at_cap;
  };
  using Step = BodyStep<decltype(body)>;
  using Runner = keel::loop::LoopRunner<keel::loop::PosixClock, NoIo, Step>;
  keel::loop::PosixClock clock;
  NoIo io;
  Step step{&body};
  auto runner = paced ? std::make_unique<Runner>(clock, io, step, keel::loop::LoopConfig{}, NoIo::Command{}) : nullptr;
  const keel::loop::Nanos t_begin = keel::loop::PosixClock::now();
  while (long(tot.size()) < n) {
    if (runner)
      runner->tick();
    else
      body();
  }
  const Stats t = stats(tot), u = stats(upd), a = stats(asmb), s = stats(qp), r = stats(ref);
  std::printf("%-7s n=%ld  tick median %6.1f  p99 %6.1f  p99.9 %7.1f  max %8.1f  mean %6.1f us | update %5.1f  "
              "assembly %5.1f  QP %5.1f (medians) | QP iterations mean %.2f max %ld | not ok %ld\n",
              type.c_str(), n, t.median, t.p99, t.p999, t.max, t.mean, u.median, a.median, s.median,
              double(iters) / double(n), max_iters, not_ok);
  // Paced: k ticks on a 1 ms grid span at least k − 1 periods (missed slots only add to it).
  const double span_ms = 1e-6 * double(keel::loop::PosixClock::now() - t_begin);
  const bool pacing_ok = !paced || span_ms >= double(k - 1);
  if (runner)
    std::printf("        paced at 1 kHz: %ld ticks (warm-up included) in %.0f ms, %llu deadline misses, %llu missed "
                "slots%s\n",
                k, span_ms, static_cast<unsigned long long>(runner->counters().deadline_misses),
                static_cast<unsigned long long>(runner->counters().missed_slots),
                pacing_ok ? "" : " -- NOT PACED (less than one period per tick)");
  std::printf("        reference (constant work, interleaved): median %6.1f  p99 %6.1f  p99.9 %7.1f  max %8.1f us | "
              "tick / reference: median %.2f  p99 %.2f  p99.9 %.2f\n",
              r.median, r.p99, r.p999, r.max, t.median / r.median, t.p99 / r.p99, t.p999 / r.p999);
  if (capped) {
    std::printf("        ticks that ran the QP to the cap of %d: %ld of %ld (the rest is an error); the period is 1000 us\n",
                c->qp_settings.max_iter, at_cap, n);
    return at_cap == n && pacing_ok ? 0 : 1;
  }
  const bool met = t.median <= 30.0 && t.p999 <= 50.0;
  std::printf("        targets (median <= 30 us, p99.9 <= 50 us): %s%s%s\n", met ? "met" : "NOT met",
              r.p999 > 50.0 ? " (this machine's floor: the constant 30 us reference alone has p99.9 > 50 us)" : "",
              n < 100000 ? " (fewer than the 100 000 ticks the target is stated for: not a measurement of it)" : "");
  return not_ok == 0 && pacing_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  static const char* const kTypes[] = {"double", "single", "switch", "capped"};
  if (argc > 4) {
    std::fprintf(stderr, "usage: keel_g1_tick_bench [ticks] [all|double|single|switch|capped] [back-to-back|paced]\n");
    return 2;
  }
  long n = 100000;
  if (argc > 1 && !keel::test::wholeArg("keel_g1_tick_bench", "the tick count", argv[1], 1, 100000000, n)) return 2;
  const std::string which = argc > 2 ? argv[2] : "all";
  bool known = which == "all";
  for (const char* type : kTypes) known = known || which == type;
  if (!known) {
    std::fprintf(stderr, "keel_g1_tick_bench: unknown tick type \"%s\" (all, double, single, switch, capped)\n",
                 which.c_str());
    return 2;
  }
  const std::string pacing = argc > 3 ? argv[3] : "back-to-back";
  if (pacing != "back-to-back" && pacing != "paced") {
    std::fprintf(stderr, "keel_g1_tick_bench: unknown pacing \"%s\" (back-to-back, paced)\n", pacing.c_str());
    return 2;
  }
  const bool paced = pacing == "paced";
  if (paced) {
    keel::loop::RtRequest req;  // the CPU is left as taskset set it
    req.fifo_priority = 80;
    // No mlockall: with MCL_FUTURE, a user's RLIMIT_MEMLOCK would make the sample vectors'
    // allocations fail; the controller's memory is touched before the first timed tick anyway.
    req.prefault_stack_kib = 256;
    const keel::loop::RtReport rt = keel::loop::applyRealtimeSetup(req);
    char buf[1024];
    rt.format(buf, sizeof buf);
    std::printf("paced at 1 kHz (clock_nanosleep, TIMER_ABSTIME); real-time setup of the bench thread:\n%s\n", buf);
  }
  census(n >= 100000 ? 2.0 : 0.2);  // the smoke test (2000 ticks) keeps it short
  const long ref_iters = calibrateReference(30.0);
  std::printf("reference workload: %ld dependent multiply-adds, calibrated to a 30 us median\n", ref_iters);
  int rc = 0;
  for (const char* type : kTypes)
    if (which == "all" || which == type) rc |= run(type, n, ref_iters, paced);
  return rc;
}
