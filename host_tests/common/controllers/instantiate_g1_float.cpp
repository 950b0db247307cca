// G1, weighted QP, Scalar = float (controllers.hpp).
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, float>;
