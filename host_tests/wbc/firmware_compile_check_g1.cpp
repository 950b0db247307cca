// The G1 controller with Keel's QP solver, instantiated under the firmware flags
// (-fno-exceptions -fno-rtti -Werror); -fstack-usage reports the tick's stack in the build tree.
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>

namespace keel::wbc {
template <typename S, int N, int NEq, int NIn>
using FirmwareQp = keel::qp::Solver<S, N, NEq, NIn>;
template class Controller<G1Robot, FirmwareQp>;
}  // namespace keel::wbc
