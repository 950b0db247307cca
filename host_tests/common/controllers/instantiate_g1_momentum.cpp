// G1, MomentumPolicy, double (controllers.hpp).
#include "controllers.hpp"

template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, double,
                                     keel::wbc::NullClock, 6, keel::wbc::MomentumPolicy>;
