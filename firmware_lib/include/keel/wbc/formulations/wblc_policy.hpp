// Whole-body locomotion control (WBLC; D. Kim, S. Jorgensen, J. Lee, J. Ahn, J. Luo, L. Sentis,
// "Dynamic locomotion for passive-ankle biped robots and humanoids using whole-body locomotion
// control", IJRR 39(8), 2020, §4, eq. 14–21) as a controller policy:
//
//   1. q̈_cmd by the same null-space projection as WBIC (task_stack.hpp), contact first;
//   2. the relaxation QP over the reaction forces F_r, the contact accelerations ẍ_c and the
//      joint-space correction δq̈ (all NV coordinates):
//        min  F_rᵀ W_r F_r + ẍ_cᵀ W_c ẍ_c + δq̈ᵀ W_q δq̈
//        s.t. U F_r ≥ 0, S F_r ≤ F_z,max      (friction pyramid, unilateral and ramped normal rows)
//             ẍ_c = J_c q̈ + J̇_c q̇            (contact acceleration; eliminated into the cost)
//             M q̈ + h = Sᵀτ + J_cᵀ F_r       (floating-base rows; the actuated rows define τ)
//             τ_min ≤ τ ≤ τ_max              (torque-limit rows), q̈ = q̈_cmd + δq̈,
//      plus the CoP rows, the joint-position-limit rows (constraints/joint_limits.hpp: on
//      q̈_j = q̈_cmd,j + δq̈_j) and the zero-wrench rows of groups out of contact;
//   3. τ from the actuated rows (the controller).
// ẍ_c's target is the no-slip rows' right-hand side (−J̇ q̇ − K_d J q̇) with the contact damping
// contact_kd (task_stack.hpp, "Contact damping"), as in the projection. DirectForce only.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/formulations/solve_qp.hpp"
#include "keel/wbc/formulations/relaxation_qp.hpp"
#include "keel/wbc/formulations/task_stack.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/status.hpp"

namespace keel::wbc {

template <class Traits>
class WblcPolicy {
 public:
  using S = typename Traits::S;
  static_assert(Traits::ForceModel::kDirect, "WBLC is written for the direct force model");
  static constexpr int kNv = Traits::kNv, kNj = Traits::kNj, kNc = Traits::kNc, kNg = Traits::kNg;
  static constexpr int kNf = Traits::kNf;
  static constexpr int kNEq = 6 + 6 * kNg, kNIn = 5 * kNc + kNj + kNc + kNj;
  using Qp = RelaxationQp<S, kNv, kNc, kNv, kNEq, kNIn>;
  using Problem = typename Qp::Problem;
  using Solver = typename Traits::template Solver<Qp::kNz, kNEq, kNIn>;
  using Result = keel::qp::Result<S, Qp::kNz, kNEq, kNIn>;

  S weight_force = S(1e-4);    ///< W_r [1/N²]
  S weight_contact = S(1e3);   ///< W_c [1/(m/s²)²]
  S weight_qdd = S(1);         ///< W_q [1/(m/s²)², 1/(rad/s²)²]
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
    Qp::addDiagonalCost(weight_qdd, weight_force, Eigen::Matrix<S, kNf, 1>::Zero(), P);
    RowUse<Ctrl::Rows::kNg * 6> in_contact;
    contactMotionRows(c, in_contact);
    bool ok = Qp::addEquality(R.dynamics, 0, R.dynamics.rows, qdd, P);
    for (int g = 0; g < kNg; ++g)  // zero-wrench rows of the groups out of contact
      if (!c.no_slip.group_motion[g])
        ok = ok && Qp::addEquality(R.no_slip, c.no_slip.group_row0[g], c.no_slip.group_rows[g], qdd, P);
    Eigen::Matrix<S, Ctrl::Rows::kNg * 6, 1> xdd_c;  // ẍ_c's target, with the contact damping
    contactTargets(c, v, contact_kd, xdd_c);
    Qp::addMotionCost(R.no_slip.A_v, xdd_c, R.no_slip.rows, in_contact, weight_contact, qdd, P);
    ok = ok && Qp::addInequality(R.friction, qdd, P);
    ok = ok && Qp::addInequality(R.torque, qdd, P);
    ok = ok && Qp::addInequality(R.cop, qdd, P);
    ok = ok && Qp::addInequality(R.joint_limits, qdd, P);
    if (!ok) return ControllerStatus::kAssemblyOverflow;
    const ControllerStatus st = solveQp<typename Traits::Clock>(solver, P, c.qp_settings, result, out);
    if (st != ControllerStatus::kOk) return st;
    Qp::split(result.z, qdd, out.vdot, out.f);
    return ControllerStatus::kOk;
  }
};

}  // namespace keel::wbc
