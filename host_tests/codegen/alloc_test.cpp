// Every generated function allocates nothing (counting malloc / operator new replacement).
#include <gtest/gtest.h>

#include <memory>

#include "alloc_counter.hpp"
#include "arm_dynamics.hpp"
#include "g1_dynamics.hpp"
#include "robot_traits.hpp"
#include "tron1_dynamics.hpp"

namespace {

KEEL_ROBOT_TRAITS(G1, g1);
KEEL_ROBOT_TRAITS(Tron1, tron1);
KEEL_ROBOT_TRAITS(Arm, arm);

template <typename R, typename S>
void callEverything() {
  auto d = std::make_unique<typename R::template Data<S>>();  // allocated before the guard
  keel::test::RandomStates<R> rs(3);
  const auto q = rs.q().template cast<S>().eval();
  const auto v = rs.v(1.0).template cast<S>().eval();
  const auto a = rs.v(1.0).template cast<S>().eval();
  auto tau = v;
  typename R::FrameId frames[R::kNumFrames];
  for (int f = 0; f < R::kNumFrames; ++f) frames[f] = static_cast<typename R::FrameId>(f);
  KEEL_REQUIRE_ALLOC_COUNTER();
  keel::test::AllocationGuard guard;
  R::forwardKinematics(*d, q);
  R::frameJacobians(*d, q);
  R::frameJacobianDrifts(*d, q, v);
  R::frameJacobiansOf(*d, q, frames, R::kNumFrames);
  R::frameJacobianDriftsOf(*d, q, v, frames, R::kNumFrames);
  R::crba(*d, q);
  R::nonLinearEffects(*d, q, v);
  R::gravity(*d, q);
  R::rnea(*d, q, v, a, tau);
  R::centerOfMass(*d, q);
  R::centerOfMassDrift(*d, q, v);
  R::centroidalMomentum(*d, q, v);
  R::update(*d, q, v);
  EXPECT_EQ(guard.count(), 0u) << R::kName;
  EXPECT_TRUE(std::isfinite(double(d->M(0, 0) + tau[0])));
}

TEST(NoAllocation, G1Double) { callEverything<G1, double>(); }
TEST(NoAllocation, G1Float) { callEverything<G1, float>(); }
TEST(NoAllocation, Tron1Double) { callEverything<Tron1, double>(); }
TEST(NoAllocation, Tron1Float) { callEverything<Tron1, float>(); }
TEST(NoAllocation, ArmDouble) { callEverything<Arm, double>(); }

TEST(NoAllocation, GuardSeesAnAllocation) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  keel::test::AllocationGuard guard;
  auto p = std::make_unique<int>(1);
  EXPECT_EQ(guard.count(), 1u);
  EXPECT_EQ(*p, 1);
}

}  // namespace
