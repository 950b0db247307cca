// keel-parity-report: the G1's generated-vs-Simbody parity table and per-function timings of
// the generated code. Keel's main job until the controller lands.
//
//   keel-parity-report [--states N] [--cpu K]
//
// Parity: N random states (default 1000), error norm max|x − ref| / max(1, max|ref|), the max
// over states (parity_sweep.hpp). Timing: the process is pinned to one CPU (sched_setaffinity,
// default the last one), 1000 random states are prepared, each function is called in blocks of
// 16 consecutive states and a block is timed with clock_gettime(CLOCK_MONOTONIC); the reported
// figure is the median over 2000 blocks of (block time / 16), after a warm-up.
#define KEEL_ROBOT_HEADER "g1_dynamics.hpp"
#define KEEL_ROBOT_NS keel::g1

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>

#include "cli_number.hpp"
#include "keel_simbody/parity_sweep.hpp"

namespace {

using keel::simbody::VecX;
namespace robot = keel::g1;

double nowNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

struct States {
  std::vector<robot::ConfigVector<double>> q;
  std::vector<robot::TangentVector<double>> v, a;
};

/// Median over blocks of the per-call time [µs] of f(i) for states i = 0..n-1 (cycled).
double medianMicros(const std::function<void(int)>& f, int n_states) {
  constexpr int kBlock = 16, kBlocks = 2000;
  for (int i = 0; i < 200; ++i) f(i % n_states);  // warm-up
  std::vector<double> t(kBlocks);
  int i = 0;
  for (int b = 0; b < kBlocks; ++b) {
    const double t0 = nowNs();
    for (int k = 0; k < kBlock; ++k, i = (i + 1) % n_states) f(i);
    t[b] = (nowNs() - t0) / kBlock * 1e-3;
  }
  std::nth_element(t.begin(), t.begin() + kBlocks / 2, t.end());
  return t[kBlocks / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int n_states = 1000;
  int cpu = -1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--states") && i + 1 < argc) {
      if (!keel::test::wholeArg("keel-parity-report", "--states", argv[++i], 1, 10000000, n_states)) return 2;
    } else if (!std::strcmp(argv[i], "--cpu") && i + 1 < argc) {
      if (!keel::test::wholeArg("keel-parity-report", "--cpu", argv[++i], 0, CPU_SETSIZE - 1, cpu)) return 2;
    } else {
      std::printf("usage: keel-parity-report [--states N] [--cpu K]\n");
      return argc == 2 && !std::strcmp(argv[1], "--help") ? 0 : 2;
    }
  }
  const std::string urdf = std::string(KEEL_MODELS_DIR) + "/g1_29dof.urdf";

  // 1. Parity.
  const auto t0 = std::chrono::steady_clock::now();
  const keel::simbody::ParityResult res = keel::simbody::runParitySweep(urdf, n_states, 20261214);
  const double sweep_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Keel generated dynamics vs Simbody 3.7 — Unitree G1 (nq %d, nv %d, %d op frames)\n",
              robot::kNq, robot::kNv, static_cast<int>(robot::OpFrame::kCount));
  std::printf("%d random states (unit quaternion, joints within limits, |v|,|a| <= 2, 5), %.2f s\n",
              res.n_states, sweep_s);
  std::printf("error norm: max|gen - ref| / max(1, max|ref|), worst state; tolerance 1e-10\n\n");
  std::printf("  %-36s %10s %12s\n", "quantity", "max err", "max|ref|");
  bool ok = true;
  for (const auto& row : res.rows) {
    const bool pass = row.max_err <= 1e-10;
    ok = ok && pass;
    std::printf("  %-36s %10.2e %12.3e  %s\n", row.name.c_str(), row.max_err, row.max_ref, pass ? "ok" : "FAIL");
  }

  // 2. Timings.
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  if (cpu < 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpu = c;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const bool pinned = sched_setaffinity(0, sizeof(set), &set) == 0;

  keel::simbody::UrdfSimbodyModel model(urdf, keel::simbody::generatedModelOptions());
  model.finalize();
  VecX lo, hi;
  keel::simbody::jointLimits(model, &lo, &hi);
  std::mt19937_64 rng(1);
  States S;
  const int nt = 1000;
  for (int i = 0; i < nt; ++i) {
    const auto x = keel::simbody::randomState(rng, true, lo, hi);
    S.q.emplace_back(x.q);
    S.v.emplace_back(x.v);
    S.a.emplace_back(x.a);
  }
  static robot::Data<double> d;
  static robot::TangentVector<double> tau;
  struct Fn {
    const char* name;
    std::function<void(int)> f;
    double pinocchio_us;  // issue 2's Pinocchio 3 reference (clang -O3 -march=native), 0 = none
  };
  const std::vector<Fn> fns = {
      {"forwardKinematics", [&](int i) { robot::forwardKinematics(d, S.q[i]); }, 0},
      {"frameJacobians (FK + all op frames)", [&](int i) { robot::frameJacobians(d, S.q[i]); }, 2.1},
      {"frameJacobianDrifts", [&](int i) { robot::frameJacobianDrifts(d, S.q[i], S.v[i]); }, 1.6},
      {"crba (M)", [&](int i) { robot::crba(d, S.q[i]); }, 2.0},
      {"nonLinearEffects (h)", [&](int i) { robot::nonLinearEffects(d, S.q[i], S.v[i]); }, 0},
      {"gravity (g)", [&](int i) { robot::gravity(d, S.q[i]); }, 0},
      {"rnea (tau)", [&](int i) { robot::rnea(d, S.q[i], S.v[i], S.a[i], tau); }, 2.3},
      {"centerOfMass (com, Jcom)", [&](int i) { robot::centerOfMass(d, S.q[i]); }, 1.4},
      {"centerOfMassDrift", [&](int i) { robot::centerOfMassDrift(d, S.q[i], S.v[i]); }, 0},
      {"centroidalMomentum (A, Adot v)", [&](int i) { robot::centroidalMomentum(d, S.q[i], S.v[i]); }, 4.8},
      {"update (fused WBC tick)", [&](int i) { robot::update(d, S.q[i], S.v[i]); }, 8.4},
  };
  std::printf("\nGenerated code timings (double), median per call over 2000 blocks of 16 states, %s CPU %d\n",
              pinned ? "pinned to" : "NOT pinned, on", cpu);
  std::printf("  %-38s %9s %14s %8s\n", "function", "median us", "Pinocchio3 us", "speedup");
  for (const Fn& fn : fns) {
    const double us = medianMicros(fn.f, nt);
    if (fn.pinocchio_us > 0)
      std::printf("  %-38s %9.3f %14.1f %7.1fx\n", fn.name, us, fn.pinocchio_us, fn.pinocchio_us / us);
    else
      std::printf("  %-38s %9.3f %14s %8s\n", fn.name, us, "-", "-");
  }
  std::printf("Pinocchio 3 figures: issue 2's measurements on these machines (clang 14 -O3 -march=native);\n"
              "its Jacobian/drift figures are for FK + 4 frames, Keel's rows compute all %d op frames.\n",
              static_cast<int>(robot::OpFrame::kCount));
  std::printf("\nparity: %s\n", ok ? "PASS (every quantity <= 1e-10)" : "FAIL");
  return ok ? 0 : 1;
}
