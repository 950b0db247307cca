// G1, SelectablePolicy (all five formulations), FaultableSolver, MonotonicClock (controllers.hpp).
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::G1Robot, keel::test::FaultableSolver, keel::wbc::DirectForce, double,
                                     keel::test::MonotonicClock, 6, keel::wbc::SelectablePolicy>;
