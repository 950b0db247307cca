// The synthetic-robot controllers the WBC unit tests share, compiled once (like
// host_tests/common/controllers/controllers.hpp for the G1 and TRON1): each type is named here and
// declared `extern template`; instantiate_mock_*.cpp define them, one file per type so the two
// cores build them in parallel, under the firmware flags (-fno-exceptions -fno-rtti -Werror): that
// is also the check that the controller headers compile as firmware, for both scalars and both
// force models. A test that spells another controller type compiles its own copy (correct, slower).
#pragma once

#include <keel/wbc/controller.hpp>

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
}  // namespace keel::test

// Defined in instantiate_mock_*.cpp (keep the lists equal).
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver>;
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver,
                                            keel::wbc::EdgeCone<4>>;
extern template class keel::wbc::Controller<keel::test::MockRobotWeak, keel::test::EqualityKktSolver>;
extern template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver,
                                            keel::wbc::EdgeCone<6>, float>;
