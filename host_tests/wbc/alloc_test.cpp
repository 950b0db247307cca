// No allocation in a controller tick after start-up (counting malloc / operator new replacement,
// common/alloc_replace.cpp): the G1 weighted QP, the G1's four other formulations, and the
// synthetic robot with point forces and with the 4-edge cone, including a fallback tick.
//
// One small binary for all of them, so that the uninstrumented build of `./keel test` (build/,
// where these checks can run: the sanitizer build replaces malloc itself) compiles only this file
// and the shared controllers, not the WBC test files that check the solutions. Those run in the
// sanitizer build (README "In CI").
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "alloc_counter.hpp"
#include "controllers.hpp"
#include "g1_formulation_controller.hpp"
#include "g1_stance.hpp"
#include "mock_controllers.hpp"

namespace {

namespace g1 = keel::g1;
namespace w = keel::wbc;
using keel::wbc::ControllerStatus;
using G1Tangent = Eigen::Matrix<double, g1::kNv, 1>;

TEST(G1Stance, TickDoesNotAllocate) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  const keel::test::G1Config q0 = keel::test::g1NominalStance(0.0);
  auto c = std::make_unique<keel::test::G1Controller<>>();
  keel::test::g1ConfigureStance(*c, q0);
  c->tick(q0, G1Tangent::Zero());
  keel::test::AllocationGuard guard;
  for (int k = 0; k < 50; ++k) {
    keel::test::G1Config q = q0;
    q[7 + 15] += 0.002 * k;  // waist yaw, 0 … 0.1 rad
    G1Tangent v = G1Tangent::Zero();
    v[6 + 15] = 0.1;
    c->tick(q, v);
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(c->output().status, ControllerStatus::kOk);
}

template <w::FormulationKind K>
void g1FormulationTicksDoNotAllocate() {
  auto c = std::make_unique<keel::test::G1FormulationController<K>>();
  keel::test::G1Config q;
  G1Tangent v;
  keel::test::g1PerturbedStance(0, q, v);
  keel::test::g1ConfigureStance(*c, q, Eigen::Vector3d(0.01, -0.005, -0.01));
  c->tick(q, v);
  keel::test::G1Config qs[5];
  G1Tangent vs[5];
  for (int k = 0; k < 5; ++k) keel::test::g1PerturbedStance(k, qs[k], vs[k]);
  keel::test::AllocationGuard guard;
  for (int k = 0; k < 5; ++k) c->tick(qs[k], vs[k]);
  EXPECT_EQ(guard.count(), 0u) << static_cast<int>(K);
  EXPECT_EQ(c->output().status, ControllerStatus::kOk) << static_cast<int>(K);
}

TEST(G1Formulations, TicksDoNotAllocate) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  g1FormulationTicksDoNotAllocate<w::FormulationKind::kHierarchical>();
  g1FormulationTicksDoNotAllocate<w::FormulationKind::kWbic>();
  g1FormulationTicksDoNotAllocate<w::FormulationKind::kWblc>();
  g1FormulationTicksDoNotAllocate<w::FormulationKind::kMomentum>();
}

TEST(ControllerMock, TickDoesNotAllocate) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  auto c = keel::test::mockController<keel::test::MockController>();
  auto c2 = keel::test::mockController<keel::test::MockControllerCone>();
  const auto v = keel::test::mockNominalV();
  auto q = keel::test::mockNominalQ();
  c->tick(q, v);
  c2->tick(q, v);
  keel::test::AllocationGuard guard;
  for (int k = 0; k < 20; ++k) {
    q[7] = 0.01 * k;
    c->tick(q, v);
    c2->tick(q, v);
  }
  EXPECT_EQ(c->output().status, ControllerStatus::kOk);
  EXPECT_EQ(c2->output().status, ControllerStatus::kOk);
  q[0] = std::numeric_limits<double>::quiet_NaN();  // the fallback path
  EXPECT_EQ(c->tick(q, v).status, ControllerStatus::kNonFiniteInput);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
