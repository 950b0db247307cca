// Benchmarks of the generated dynamics: every function on the G1 and the TRON1, and the fused
// WBC update of the G1 (update(): M, h, the 8 sole-point Jacobians and J̇·v, hands, CoM + Jcom,
// A + Ȧ·v). Each iteration uses the next of 1000 random states (uniform unit quaternion, joints
// within limits). Report medians: --benchmark_repetitions=N --benchmark_report_aggregates_only.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "g1_dynamics.hpp"
#include "robot_traits.hpp"
#include "tron1_dynamics.hpp"

namespace {

KEEL_ROBOT_TRAITS(G1, g1);
KEEL_ROBOT_TRAITS(Tron1, tron1);

template <typename R>
struct States {
  std::vector<typename R::Q> q;
  std::vector<typename R::V> v, a;
  States() {
    keel::test::RandomStates<R> rs(2024);
    for (int i = 0; i < 1000; ++i) {
      q.push_back(rs.q());
      v.push_back(rs.v(2.0));
      a.push_back(rs.v(5.0));
    }
  }
};

template <typename R>
const States<R>& states() {
  static const States<R> s;
  return s;
}

#define KEEL_BENCH(Robot, Name, CALL)                                     \
  void BM_##Robot##_##Name(benchmark::State& st) {                        \
    using R = Robot;                                                      \
    const States<R>& s = states<R>();                                     \
    auto d = std::make_unique<R::Data<double>>();                         \
    typename R::V tau;                                                    \
    std::size_t i = 0;                                                    \
    for (auto _ : st) {                                                   \
      const auto& q = s.q[i];                                             \
      const auto& v = s.v[i];                                             \
      const auto& a = s.a[i];                                             \
      (void)v;                                                            \
      (void)a;                                                            \
      CALL;                                                               \
      benchmark::DoNotOptimize(d.get());                                  \
      benchmark::ClobberMemory();                                         \
      i = (i + 1) % s.q.size();                                           \
    }                                                                     \
    benchmark::DoNotOptimize(tau);                                        \
  }                                                                       \
  BENCHMARK(BM_##Robot##_##Name)

#define KEEL_BENCH_ALL(Robot)                                                          \
  KEEL_BENCH(Robot, rnea, R::rnea(*d, q, v, a, tau));                                  \
  KEEL_BENCH(Robot, nonLinearEffects, R::nonLinearEffects(*d, q, v));                  \
  KEEL_BENCH(Robot, gravity, R::gravity(*d, q));                                       \
  KEEL_BENCH(Robot, crba, R::crba(*d, q));                                             \
  KEEL_BENCH(Robot, forwardKinematics, R::forwardKinematics(*d, q));                   \
  KEEL_BENCH(Robot, frameJacobians, R::frameJacobians(*d, q));                         \
  KEEL_BENCH(Robot, frameJacobianDrifts, R::frameJacobianDrifts(*d, q, v));            \
  KEEL_BENCH(Robot, centerOfMass, R::centerOfMass(*d, q));                             \
  KEEL_BENCH(Robot, centerOfMassDrift, R::centerOfMassDrift(*d, q, v));                \
  KEEL_BENCH(Robot, centroidalMomentum, R::centroidalMomentum(*d, q, v));              \
  KEEL_BENCH(Robot, centroidalMap, R::centroidalMap(*d, q));                           \
  KEEL_BENCH(Robot, update_fused, R::update(*d, q, v))

KEEL_BENCH_ALL(G1);
// Forward kinematics + the Jacobians (or J̇·v) of 4 frames: the two feet (sole centres) and the two
// hands, the set Pinocchio's "FK + 4 frame Jacobians" figure uses.
const keel::g1::OpFrame::Id kG1FeetHands[4] = {keel::g1::OpFrame::left_sole, keel::g1::OpFrame::right_sole,
                                               keel::g1::OpFrame::left_hand, keel::g1::OpFrame::right_hand};
KEEL_BENCH(G1, frameJacobians4, keel::g1::frameJacobiansOf(*d, q, kG1FeetHands, 4));
KEEL_BENCH(G1, frameJacobianDrifts4, keel::g1::frameJacobianDriftsOf(*d, q, v, kG1FeetHands, 4));
KEEL_BENCH_ALL(Tron1);

}  // namespace

BENCHMARK_MAIN();
