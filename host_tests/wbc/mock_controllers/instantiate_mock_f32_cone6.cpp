// keel::test::MockControllerF32Cone6 (mock_controllers.hpp).
#include "mock_controllers.hpp"

template class keel::wbc::Controller<keel::test::MockRobot, keel::test::EqualityKktSolver, keel::wbc::EdgeCone<6>,
                                     float>;
