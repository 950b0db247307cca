// keel::test::MockControllerCone (mock_controllers.hpp).
#include "mock_controllers.hpp"

template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver, keel::wbc::EdgeCone<4>>;
