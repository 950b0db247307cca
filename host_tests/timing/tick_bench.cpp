// keel_g1_tick_bench: the G1 controller's full tick (generated dynamics, task and constraint
// assembly, QP, torques) timed per tick type, ≥ 100 000 ticks each (issue 5 performance targets:
// double support median ≤ 30 µs and p99.9 ≤ 50 µs; single support and contact switches within
// the same budget).
//
//   taskset -c 1 keel_g1_tick_bench [ticks per type = 100000] [double|single|switch|all]
//
// Timing: the controller's own Clock hook (CLOCK_MONOTONIC around the whole tick(), ~30 ns a
// read), so preemption by other jobs on a shared machine shows up in the tail (p99.9, max): run
// it pinned and when the machine is quiet. Inputs: the synthetic sequence (g1_workload.hpp),
// periodic over 10 s, so there is no jump at the wrap:
//   double — the 10 s sequence with the right foot held down (CoM shift and back, arm motion);
//   single — the right foot lifted for good after a warm-up lift-off (not timed), swing task on;
//   switch — the right foot toggled every 50 ticks (ramp-down 50 ticks, touch-down, ramp-up 50
//            ticks, ...), only ticks with a ramp active are timed.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "g1_workload.hpp"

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

int run(const std::string& type, long n) {
  auto gen = std::make_unique<SyntheticG1>();
  auto c = std::make_unique<Ctrl>();
  configureG1(*c, gen->q0);
  std::vector<double> tot, upd, asmb, qp;
  tot.reserve(size_t(n));
  upd.reserve(size_t(n));
  asmb.reserve(size_t(n));
  qp.reserve(size_t(n));
  long iters = 0, max_iters = 0, not_ok = 0, k = 0;
  const TickKind want = type == "double"   ? TickKind::kDoubleSupport
                        : type == "single" ? TickKind::kSingleSupport
                                           : TickKind::kContactSwitch;
  G1Input in;
  while (long(tot.size()) < n) {
    gen->input(k, in);
    if (type == "double") {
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
    if (kind != want || k < 200) continue;  // warm-up: caches, the first lift-off
    tot.push_back(1e-3 * double(out.t_total_ns));
    upd.push_back(1e-3 * double(out.t_update_ns));
    asmb.push_back(1e-3 * double(out.t_assemble_ns));
    qp.push_back(1e-3 * double(out.t_solve_ns));
    iters += out.qp_iterations;
    max_iters = std::max<long>(max_iters, out.qp_iterations);
    if (out.status != keel::wbc::ControllerStatus::kOk) ++not_ok;
  }
  const Stats t = stats(tot), u = stats(upd), a = stats(asmb), s = stats(qp);
  std::printf("%-7s n=%ld  tick median %6.1f  p99 %6.1f  p99.9 %7.1f  max %8.1f  mean %6.1f us | update %5.1f  "
              "assembly %5.1f  QP %5.1f (medians) | QP iterations mean %.2f max %ld | not ok %ld\n",
              type.c_str(), n, t.median, t.p99, t.p999, t.max, t.mean, u.median, a.median, s.median,
              double(iters) / double(n), max_iters, not_ok);
  const bool met = t.median <= 30.0 && t.p999 <= 50.0;
  std::printf("        targets (median <= 30 us, p99.9 <= 50 us): %s\n", met ? "met" : "NOT met");
  return not_ok == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 100000;
  const std::string which = argc > 2 ? argv[2] : "all";
  int rc = 0;
  for (const char* type : {"double", "single", "switch"})
    if (which == "all" || which == type) rc |= run(type, n);
  return rc;
}
