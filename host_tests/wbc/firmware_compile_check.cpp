// Instantiates the WBC under the firmware flags (-fno-exceptions -fno-rtti -Werror), for the
// synthetic robot and both force models. Nothing runs; the build is the check.
#include <keel/wbc/controller.hpp>

#include "mock_robot.hpp"
#include "test_solvers.hpp"

namespace keel::wbc {
template class Controller<keel::test::MockRobot, keel::test::EqualityKktSolver>;
template class Controller<keel::test::MockRobot, keel::test::EqualityKktSolver, EdgeCone<6>, float>;
}  // namespace keel::wbc
