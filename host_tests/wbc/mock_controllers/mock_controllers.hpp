// The synthetic-robot controllers the WBC unit tests share, compiled once (like
// host_tests/common/controllers/controllers.hpp for the G1 and TRON1): each type is named here and
// declared `extern template`; instantiate_mock_*.cpp define them, one file per type so the two
// cores build them in parallel, under the firmware flags (-fno-exceptions -fno-rtti -Werror): that
// is also the check that the controller headers compile as firmware, for both scalars and both
// force models. A test that spells another controller type compiles its own copy (correct, slower).
#pragma once

#include <keel/wbc/controller.hpp>
#include <memory>

#include "mock_robot.hpp"
#include "test_solvers.hpp"

namespace keel::test {
/// Strong-actuator mock (τ_max = 1000 N·m), point forces.
using MockController = keel::wbc::Controller<MockRobot, EqualityKktSolver>;
/// The same with the 4-edge polyhedral cone force model.
using MockControllerCone = keel::wbc::Controller<MockRobot, EqualityKktSolver, keel::wbc::EdgeCone<4>>;
/// Weak-actuator mock (τ_max = 5 N·m): torque limits bind.
using MockControllerWeak = keel::wbc::Controller<MockRobotWeak, EqualityKktSolver>;
/// Single precision with the 6-edge cone (compile check of the float path; no test ticks it).
using MockControllerF32Cone6 =
    keel::wbc::Controller<MockRobot, EqualityKktSolver, keel::wbc::EdgeCone<6>, float>;

/// The mock's nominal state: base at z = 0.7 m, identity orientation (quaternion x, y, z, w),
/// joints (0.2, −0.3) rad.
inline MockController::ConfigVector mockNominalQ() {
  MockController::ConfigVector q;
  q << 0, 0, 0.7, 0, 0, 0, 1, 0.2, -0.3;
  return q;
}
/// A small nominal velocity (base linear, base angular, joints).
inline MockController::TangentVector mockNominalV() {
  MockController::TangentVector v;
  v << 0.01, -0.02, 0.0, 0.03, 0.01, -0.01, 0.2, -0.1;
  return v;
}
/// A mock controller C (heap: set-up code) with the CoM target (0.01, 0, 0.6) m and the posture
/// target (0.1, −0.1) rad.
template <class C>
std::unique_ptr<C> mockController() {
  auto c = std::make_unique<C>();
  c->com.c_ref = Eigen::Vector3d(0.01, 0.0, 0.6);
  c->posture.q_ref << 0.1, -0.1;
  return c;
}
}  // namespace keel::test

// Defined in instantiate_mock_*.cpp (keep the lists equal).
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver>;
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver,
                                            keel::wbc::EdgeCone<4>>;
extern template class keel::wbc::Controller<keel::test::MockRobotWeak, keel::test::EqualityKktSolver>;
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver,
                                            keel::wbc::EdgeCone<6>, float>;
