// Explicit instantiations of the QP solver for the G1 whole-body-control capacities, compiled
// with the firmware flags (-fno-exceptions -fno-rtti -ffp-contract=off, -Werror) and
// -fstack-usage (the .su files next to this object give the stack use of solve()).
#include "keel/qp/solver.hpp"

namespace keel::qp {
template class Solver<double, 59, 18, 69>;   // G1 variant A (3-D point forces)
template class Solver<double, 59, 18, 109>;  // G1 variant A with duplicated friction rows
template class Solver<double, 67, 18, 29>;   // G1 variant B (pyramid-edge coefficients, bounds)
template class Solver<double, 67, 18, 109>;  // one capacity for every G1 layout
template class Solver<float, 59, 18, 69>;    // single precision (MCU build)
}  // namespace keel::qp
