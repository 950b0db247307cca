// Per-tick timing of the G1 controller (not a test): N ticks along a slow arm/waist motion
// around the nominal stance, double support, warm-started QP. Prints median / p99 / max of the
// whole tick and of its parts (model update, assembly, QP solve), in µs.
//   taskset -c 1 ./keel_wbc_tick_timing [N]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <memory>
#include <vector>

#include "cli_number.hpp"
#include "../common/g1_stance.hpp"
#include "controllers.hpp"

namespace {
// compiled once (controllers.hpp)
using Ctrl = keel::test::G1Controller<keel::wbc::WeightedPolicy, keel::test::MonotonicClock>;
namespace g1 = keel::g1;

void report(const char* name, std::vector<double>& t) {
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  std::printf("%-9s median %7.1f  p99 %7.1f  max %7.1f us\n", name, t[n / 2], t[(n * 99) / 100], t[n - 1]);
}
}  // namespace

int main(int argc, char** argv) {
  int n = 2000;
  if (argc > 2) {
    std::fprintf(stderr, "usage: keel_wbc_tick_timing [ticks]\n");
    return 2;
  }
  if (argc > 1 && !keel::test::wholeArg("keel_wbc_tick_timing", "the tick count", argv[1], 1, 100000000, n)) return 2;
  const Eigen::Matrix<double, g1::kNq, 1> q = keel::test::g1NominalJoints();
  auto c = std::make_unique<Ctrl>();
  c->com.c_ref = Eigen::Vector3d(0.0306, 0.0001, 0.6691);
  c->frames[0].enabled = true;
  c->frames[0].frame = g1::OpFrame::pelvis;
  c->frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c->posture.q_ref = q.tail<g1::kNj>();
  c->cop.margin = 0.01;
  std::vector<double> tot, upd, asm_, sol;
  int not_ok = 0, iters = 0;
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, g1::kNq, 1> qk = q;
    Eigen::Matrix<double, g1::kNv, 1> v = Eigen::Matrix<double, g1::kNv, 1>::Zero();
    const double t = 1e-3 * k;
    for (int i = 12; i < g1::kNj; ++i) {
      qk[7 + i] += 0.1 * std::sin(2 * M_PI * 0.5 * t + i);
      v[6 + i] = 0.1 * 2 * M_PI * 0.5 * std::cos(2 * M_PI * 0.5 * t + i);
    }
    c->com.c_ref.y() = 0.03 * std::sin(2 * M_PI * 0.3 * t);
    const auto& out = c->tick(qk, v);
    if (out.status != keel::wbc::ControllerStatus::kOk) ++not_ok;
    iters += out.qp_iterations;
    tot.push_back(1e-3 * out.t_total_ns);
    upd.push_back(1e-3 * out.t_update_ns);
    asm_.push_back(1e-3 * out.t_assemble_ns);
    sol.push_back(1e-3 * out.t_solve_ns);
  }
  std::printf("G1 WBC tick, %d ticks, n=%d n_eq=%d n_in=%d, non-ok ticks %d, mean QP iterations %.2f\n", n,
              c->formulation.problem.n, c->formulation.problem.n_eq, c->formulation.problem.n_in, not_ok, double(iters) / n);
  report("total", tot);
  report("update", upd);
  report("assemble", asm_);
  report("solve", sol);
  return not_ok == 0 ? 0 : 1;
}
