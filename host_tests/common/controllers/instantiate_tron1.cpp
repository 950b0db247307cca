// TRON1, weighted QP, double and float (controllers.hpp).
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver>;
template class keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver, keel::wbc::DirectForce, float>;
