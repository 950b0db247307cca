// The G1 controller with Keel's QP solver, instantiated under the firmware flags
// (-fno-exceptions -fno-rtti -Werror); -fstack-usage reports the tick's stack in the build tree.
// Every formulation policy (weighted, hierarchical, WBIC, WBLC, momentum-based) is instantiated.
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/formulations/hierarchical_policy.hpp>
#include <keel/wbc/formulations/momentum_policy.hpp>
#include <keel/wbc/formulations/wbic_policy.hpp>
#include <keel/wbc/formulations/wblc_policy.hpp>
#include <keel/wbc/robots/g1.hpp>

namespace keel::wbc {
template <typename S, int N, int NEq, int NIn>
using FirmwareQp = keel::qp::Solver<S, N, NEq, NIn>;
template class Controller<G1Robot, FirmwareQp>;
template class Controller<G1Robot, FirmwareQp, DirectForce, double, NullClock, 6, HierarchicalPolicy>;
template class Controller<G1Robot, FirmwareQp, DirectForce, double, NullClock, 6, WbicPolicy>;
template class Controller<G1Robot, FirmwareQp, DirectForce, double, NullClock, 6, WblcPolicy>;
template class Controller<G1Robot, FirmwareQp, DirectForce, double, NullClock, 6, MomentumPolicy>;
}  // namespace keel::wbc
