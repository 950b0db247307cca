// Controller statuses and the per-tick output record.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include <keel/qp/types.hpp>

namespace keel::wbc {

/// Outcome of one tick. Anything but kOk means the torques came from the fallback
/// (controller.hpp: previous torques decaying exponentially, plus joint damping).
enum class ControllerStatus : std::uint8_t {
  kOk = 0,               ///< QP solved, torques by inverse dynamics
  kNonFiniteInput,       ///< NaN/Inf in q, v or dt
  kBadQuaternion,        ///< | ‖quat‖ − 1 | > quaternion_tolerance
  kJointOutOfLimits,     ///< a joint beyond [lower − fault, upper + fault] (joint_limit_fault)
  kBadReference,         ///< NaN/Inf in a task reference or gain
  kNonFiniteModel,       ///< the model update produced NaN/Inf
  kAssemblyOverflow,     ///< rows exceeded the QP capacity (a sizing bug)
  kQpFailed,             ///< the solver did not return kOptimal (see qp_status)
  kNonFiniteSolution,    ///< the QP returned a non-finite point
  kStaleInput,           ///< q and v bitwise unchanged for more than max_stale_ticks ticks
  kBadLimits,            ///< torque_limits.scale not finite or outside (0, 1]
  kProjectionFailed,     ///< WBIC/WBLC: M not positive definite, or a task's eigen-decomposition failed
};

inline const char* toString(ControllerStatus s) {
  switch (s) {
    case ControllerStatus::kOk: return "ok";
    case ControllerStatus::kNonFiniteInput: return "non_finite_input";
    case ControllerStatus::kBadQuaternion: return "bad_quaternion";
    case ControllerStatus::kJointOutOfLimits: return "joint_out_of_limits";
    case ControllerStatus::kBadReference: return "bad_reference";
    case ControllerStatus::kNonFiniteModel: return "non_finite_model";
    case ControllerStatus::kAssemblyOverflow: return "assembly_overflow";
    case ControllerStatus::kQpFailed: return "qp_failed";
    case ControllerStatus::kNonFiniteSolution: return "non_finite_solution";
    case ControllerStatus::kStaleInput: return "stale_input";
    case ControllerStatus::kBadLimits: return "bad_limits";
    case ControllerStatus::kProjectionFailed: return "projection_failed";
  }
  return "unknown";
}

/// What a tick produces. Sizes: NJ joint torques, NV accelerations, 3·NC world-frame forces.
template <typename S, int NV, int NJ, int NC>
struct ControllerOutput {
  Eigen::Matrix<S, NJ, 1> tau = Eigen::Matrix<S, NJ, 1>::Zero();   ///< command [N·m]
  ControllerStatus status = ControllerStatus::kOk;
  bool fallback = false;          ///< tau from the fallback law
  bool torque_clamped = false;    ///< inverse-dynamics τ exceeded a limit and was clamped
  S torque_excess = S(0);         ///< max_j (|τ_j| − s·τ_max,j) before clamping [N·m] (≤ 0 normally)
  int joints_outside_limits = 0;  ///< measured joints outside their URDF limits (status may be kOk)
  S joint_limit_excess = S(0);    ///< largest measured excursion beyond a limit [rad] (0 inside)
  bool joint_limit_warning = false;  ///< joint_limit_excess > joint_limit_tolerance (tick still ok)
  int stale_ticks = 0;            ///< consecutive ticks with q and v bitwise equal to the previous tick's
  S torque_limit_scale = S(1);    ///< s in force this tick (torque_limits.scale; 1 if it was invalid)
  bool limits_changed = false;    ///< s differs from the previous tick's (a run-time limit change)
  keel::qp::Status qp_status = keel::qp::Status::kBadInput;
  int qp_iterations = 0;
  S qp_primal_residual = S(0), qp_dual_residual = S(0), qp_objective = S(0);
  Eigen::Matrix<S, NV, 1> vdot = Eigen::Matrix<S, NV, 1>::Zero();   ///< QP v̇ (valid when kOk)
  Eigen::Matrix<S, 3 * NC, 1> f = Eigen::Matrix<S, 3 * NC, 1>::Zero();  ///< QP forces in W [N]
  // Timing hooks (Clock::nowNs() differences; 0 with the default NullClock) [ns].
  std::int64_t t_update_ns = 0, t_assemble_ns = 0, t_solve_ns = 0, t_total_ns = 0;
};

/// Default clock: no timing (0). A host clock provides `static std::int64_t nowNs()`.
struct NullClock {
  static std::int64_t nowNs() { return 0; }
};

}  // namespace keel::wbc
