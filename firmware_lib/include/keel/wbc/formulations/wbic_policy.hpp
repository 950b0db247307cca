// Whole-body impulse control (WBIC; D. Kim, S. Jorgensen, J. Lee, J. Ahn, J. Luo, L. Sentis,
// "Dynamic locomotion for passive-ankle biped robots and humanoids using whole-body locomotion
// control", IJRR 2020, §3 / Kim et al., arXiv:1909.06586, 2019, eq. 8–14) as a controller policy:
//
//   1. q̈_cmd by null-space projection of the task stack, contact first (task_stack.hpp,
//      task_projection.hpp: dynamically consistent pseudo-inverses);
//   2. the relaxation QP over the floating-base acceleration correction δ_f (6) and the
//      reaction forces f_r = f_r,ref + δf_r (here the variable is f_r itself):
//        min  δ_fᵀ Q₂ δ_f + δf_rᵀ Q₁ δf_r
//        s.t. S_f (M q̈ + h − J_cᵀ f_r) = 0,   q̈ = q̈_cmd + [δ_f; 0]     (floating-base rows)
//             W f_r ≥ 0  (friction pyramid and unilateral/ramped normal rows), the CoP rows,
//             zero-wrench rows of the groups out of contact;
//   3. τ from the actuated rows of M q̈ + h = Sᵀτ + J_cᵀ f_r (the controller), so the full
//      dynamics hold by construction. WBIC has no torque-limit rows: a τ beyond the limits is
//      clamped and reported by the controller (torque_clamped). Nor joint-position-limit rows:
//      they act on q̈_j, which the relaxation QP does not change (δ acts on the base only), so
//      q̈_j = q̈_cmd,j is fixed by the projection; the limits are not enforced by WBIC (use WBLC,
//      the hierarchical or the weighted QP where they matter).
// DirectForce only. Q₁ = weight_force·I, Q₂ = weight_base·I.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/formulations/solve_qp.hpp"
#include "keel/wbc/formulations/relaxation_qp.hpp"
#include "keel/wbc/formulations/task_stack.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/status.hpp"

namespace keel::wbc {

template <class Traits>
class WbicPolicy {
 public:
  using S = typename Traits::S;
  static_assert(Traits::ForceModel::kDirect, "WBIC is written for the direct force model");
  static constexpr int kNv = Traits::kNv, kNc = Traits::kNc, kNg = Traits::kNg, kNf = Traits::kNf;
  static constexpr int kNEq = 6 + 6 * kNg, kNIn = 5 * kNc + kNc;
  using Qp = RelaxationQp<S, kNv, kNc, 6, kNEq, kNIn>;
  using Problem = typename Qp::Problem;
  using Solver = typename Traits::template Solver<Qp::kNz, kNEq, kNIn>;
  using Result = keel::qp::Result<S, Qp::kNz, kNEq, kNIn>;

  S weight_base = S(1e4);    ///< Q₂ on δ_f [1/(m/s²)²]
  S weight_force = S(1e-4);  ///< Q₁ on δf_r [1/N²]
  Eigen::Matrix<S, kNf, 1> f_ref = Eigen::Matrix<S, kNf, 1>::Zero();  ///< f_r,ref [N] (planner or 0)
  /// Contact-velocity damping added to the no-slip rows' targets, ẍ_c,des = −K_d J_c q̇ on the
  /// groups in contact [1/s] (task_stack.hpp, "Contact damping": a prioritised contact task needs
  /// it; 0 keeps the rows' own target).
  S contact_kd = S(20);
  DynamicallyConsistentProjection<S, kNv> projection;
  Problem problem;
  Result result;
  Solver solver;

  template <class Ctrl, class VecV, class Output>
  ControllerStatus solve(const Ctrl& c, const VecV& v, Output& out) {
    if (!projectTaskStack(c, v, contact_kd, projection)) return ControllerStatus::kProjectionFailed;
    if (!allFinite(projection.qdd)) return ControllerStatus::kNonFiniteSolution;
    const auto& R = c.rows;
    const auto& qdd = projection.qdd;
    Problem& P = problem;
    Qp::begin(P);
    Qp::addDiagonalCost(weight_base, weight_force, f_ref, P);
    bool ok = Qp::addEquality(R.dynamics, 0, R.dynamics.rows, qdd, P);
    for (int g = 0; g < kNg; ++g)  // zero-wrench rows of the groups out of contact
      if (!c.no_slip.group_motion[g])
        ok = ok && Qp::addEquality(R.no_slip, c.no_slip.group_row0[g], c.no_slip.group_rows[g], qdd, P);
    ok = ok && Qp::addInequality(R.friction, qdd, P);
    ok = ok && Qp::addInequality(R.cop, qdd, P);
    if (!ok) return ControllerStatus::kAssemblyOverflow;
    const ControllerStatus st = solveQp<typename Traits::Clock>(solver, P, c.qp_settings, result, out);
    if (st != ControllerStatus::kOk) return st;
    Qp::split(result.z, qdd, out.vdot, out.f);
    return ControllerStatus::kOk;
  }
};

}  // namespace keel::wbc
