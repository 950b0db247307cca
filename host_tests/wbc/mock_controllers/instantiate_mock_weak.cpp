// keel::test::MockControllerWeak (mock_controllers.hpp).
#include "mock_controllers.hpp"

template class keel::wbc::Controller<keel::test::MockRobotWeak, keel::test::EqualityKktSolver>;
