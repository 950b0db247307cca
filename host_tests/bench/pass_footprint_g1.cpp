// keel_g1_pass_footprint: times each pass of the G1's update() and centroidalMomentum() alone in
// a loop (its code stays in the L1i) and the public functions back to back, to show what the
// code footprint costs (codegen/README.md, "Known limit: code footprint"). The passes live in the
// generated file's anonymous namespace, so this file compiles that file into itself; it is a
// measurement tool (EXCLUDE_FROM_ALL), not a test:
//   cmake --build build --target keel_g1_pass_footprint
//   taskset -c 1 build/host_tests/bench/keel_g1_pass_footprint
// Each figure is the best of 15 runs of 20 000 calls over 64 random states [ns per call].
#include "g1_dynamics.cpp"  // NOLINT: the generated TU itself (anonymous-namespace passes)

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

namespace keel::g1 {
namespace {

template <class Fn>
double bestNs(const char* name, Fn fn) {
  double best = 1e30;
  for (int rep = 0; rep < 15; ++rep) {
    const int n = 20000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) fn(i & 63);
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
    best = ns < best ? ns : best;
  }
  std::printf("  %-30s %8.1f ns\n", name, best);
  return best;
}

int run() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<ConfigVector<double>> qs(64);
  std::vector<TangentVector<double>> vs(64);
  for (int k = 0; k < 64; ++k) {
    for (int i = 0; i < kNq; ++i) qs[k][i] = 0.5 * u(rng);
    qs[k].segment<4>(3).normalize();
    for (int i = 0; i < kNv; ++i) vs[k][i] = u(rng);
  }
  static Data<double> d;
  update(d, qs[0], vs[0]);  // every pass then reads valid inputs
  std::printf("update(): passes alone\n");
  double sum = 0;
  sum += bestNs("kinematics3", [&](int k) { kinematics3(d.work, qs[k]); });
  sum += bestNs("framePlacements", [&](int) { framePlacements(d, d.work); });
  sum += bestNs("motionSubspaces", [&](int) { motionSubspaces(d.work); });
  sum += bestNs("frameJacobians (pass)", [&](int) { frameJacobians(d, d.work); });
  sum += bestNs("updateCrbaLocal", [&](int k) { updateCrbaLocal(d, d.work, qs[k]); });
  sum += bestNs("updateNleLocal", [&](int k) { updateNleLocal(d, d.work, qs[k], vs[k]); });
  std::printf("  %-30s %8.1f ns\n", "sum", sum);
  const double all = bestNs("update (back to back)", [&](int k) { update(d, qs[k], vs[k]); });
  std::printf("  back to back / sum alone = %.2f\n", all / sum);
  std::printf("centroidalMomentum(): passes alone\n");
  const double a = bestNs("centroidalMapLocal", [&](int k) { centroidalMapLocal(d, d.work, qs[k]); });
  const double b = bestNs("centroidalDriftLocal", [&](int k) { centroidalDriftLocal(d, d.work, qs[k], vs[k]); });
  std::printf("  %-30s %8.1f ns\n", "sum", a + b);
  const double cm = bestNs("centroidalMomentum (b. to b.)", [&](int k) { centroidalMomentum(d, qs[k], vs[k]); });
  std::printf("  back to back / sum alone = %.2f\n", cm / (a + b));
  return 0;
}

}  // namespace
}  // namespace keel::g1

int main() { return keel::g1::run(); }
