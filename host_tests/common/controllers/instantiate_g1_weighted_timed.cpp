// G1, weighted QP, double, with the host clock (controllers.hpp): keel-sim's timing runs, the
// benchmarks and the two-core run.
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, double,
                                     keel::test::MonotonicClock>;
