// G1, weighted QP, double, no timing (controllers.hpp). The only instance the cross builds need.
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver>;
