// Momentum-based control (T. Koolen, S. Bertrand, G. Thomas, T. de Boer, T. Wu, J. Smith,
// J. Englsberger, J. Pratt, "Design of a momentum-based control framework and application to the
// humanoid robot Atlas", IJHR 13(1), 2016, §3, eq. 9) as a controller policy:
//
//   min_{q̈, ρ}  (A q̈ − b)ᵀ C_h (A q̈ − b) + ρᵀ C_ρ ρ + q̈ᵀ C_q̈ q̈ + Σ_motion w ‖J q̈ − p‖²
//   s.t.        A q̈ + Ȧ q̇ = W_g + Q ρ         (centroidal dynamics, constraints/centroidal_dynamics.hpp)
//               J_c q̈ = −J̇_c q̇ (− K_d J_c q̇)  (contacts: motion constraints)
//               ρ_min ≤ ρ ≤ ρ_max              (ρ_min = 0; Σ ρ per point within the ramped
//                                               normal bounds; ρ_max = that point's cap)
//               CoP rows, joint-position-limit rows (constraints/joint_limits.hpp)
//
// A = A_G (centroidal momentum matrix), b = ḣ_d − Ȧ q̇, Q ρ: each contact point's force as
// f_c = U_c ρ_c with the 4 edges of its friction cone (EdgeCone<4>, the same pyramid as the
// weighted QP's rows) and its wrench about the CoM. ḣ_d: the controller's momentum task when it is
// enabled, otherwise built from the CoM task (l̇_d = m c̈_des with the CoM task's references and
// gains, C_h,lin = w_com / m², so the linear objective equals the CoM task's) and an angular
// momentum damping k̇_d = −K_k k (C_h,ang = weight_angular). Motion tasks (frames, posture) are
// weighted as configured in the controller; the CoM task itself is replaced by the momentum
// objective. No torque-limit rows (as in the paper); τ beyond a limit is clamped and reported.
//
// Load-shared regularisation (regularisation.weight_tangential_share = w_t > 0, as the weighted
// QP's term; tasks/regularisation.hpp): Σ_c 2μ_c² w_c ‖ρ_c‖² with the weighted QP's per-point
// w_c = w_t f̄ / max(f_n,c, f_floor) (load_share.hpp, last tick's loads). Diagonal, so the solver
// keeps its diagonal force block. Why it shares the tangential load like the weighted QP's
// w_c ‖(I − nnᵀ) f_c‖²: for the 4-edge pyramid u_i = (μ d_i, 1), d_i unit at 45° + i·90°
// (friction_cone.hpp), f_n = Σ ρ_i and f_t = μ Σ ρ_i d_i, and since Σ d_i = 0, Σ d_i d_iᵀ = 2I
// the least ‖ρ_c‖² giving (f_n, f_t) is ρ_i = f_n/4 + d_i·f_t/(2μ), with
// ‖ρ_c‖² = f_n²/4 + ‖f_t‖²/(2μ²) (while every ρ_i > 0, i.e. inside the pyramid). The tangential part is therefore exactly w_c ‖f_t,c‖², and the
// normal part, (μ²/2) w_c f_n,c², has gradient μ² w_t f̄ at f_n,c = last tick's load: the same for
// every point, so it does not pull the normal distribution towards any point (it only makes it
// keep its proportions from tick to tick, where the tasks leave it free). The exact tangential
// term would be a dense 4×4 block per point (ρ_1 ρ_3 and ρ_2 ρ_4 couple) and a 67-variable dense
// Cholesky instead of 35.
// Assembly and solve reuse WeightedFormulation with the edge-cone force model.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/constraints/centroidal_dynamics.hpp"
#include "keel/wbc/constraints/held_forces.hpp"
#include "keel/wbc/constraints/friction_cone.hpp"
#include "keel/wbc/constraints/friction_pyramid.hpp"
#include "keel/wbc/formulations/load_share.hpp"
#include "keel/wbc/formulations/solve_qp.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/formulations/weighted.hpp"
#include "keel/wbc/status.hpp"
#include "keel/wbc/tasks/centroidal_momentum.hpp"

namespace keel::wbc {

template <class Traits>
class MomentumPolicy {
 public:
  using S = typename Traits::S;
  using Cone = EdgeCone<4>;
  static_assert(Cone::kCoords == 4, "addLoadShare's factor 2μ² is the 4-edge pyramid's");
  static constexpr int kNv = Traits::kNv, kNc = Traits::kNc, kNg = Traits::kNg, kNf = Traits::kNf;
  static constexpr int kNEq = 6 + 6 * kNg, kNIn = 2 * kNc + Traits::kNj;
  using Formulation = WeightedFormulation<S, kNv, kNc, Cone, kNEq, kNIn>;
  static constexpr int kNz = Formulation::kNz;
  using Problem = typename Formulation::Problem;
  using Solver = typename Traits::template Solver<kNz, kNEq, kNIn>;
  using Result = keel::qp::Result<S, kNz, kNEq, kNIn>;

  S weight_angular = S(1e-2);  ///< C_h on the angular rows (when built from the CoM task) [1/(N·m)²]
  S kk = S(10);                ///< K_k angular-momentum damping [1/s]
  Formulation formulation;
  CentroidalMomentumTask<S, kNv, kNf> momentum_task;   ///< ḣ_d when the controller's is disabled
  CentroidalDynamicsConstraint<S, kNv, kNc> centroidal;
  typename CentroidalMomentumTask<S, kNv, kNf>::Rows momentum_rows;
  typename CentroidalDynamicsConstraint<S, kNv, kNc>::Rows centroidal_rows;
  typename FrictionPyramidConstraint<S, kNv, kNc>::Rows normal_rows;
  Problem problem;
  Result result;
  Solver solver;

  MomentumPolicy() {
    for (int c = 0; c < kNc; ++c) cone_mu_[c] = S(-1);
    centroidal.mass = S(Traits::RobotType::kTotalMass);
  }

  template <class Ctrl, class VecV, class Output>
  ControllerStatus solve(const Ctrl& c, const VecV& v, Output& out) {
    for (int k = 0; k < kNc; ++k) {
      const ContactParams<S>& p = c.contacts.contact[k].params;
      if (p.mu != cone_mu_[k] || !(p.R_WC == cone_R_[k])) {
        formulation.setConeEdges(k, p.mu, p.R_WC);
        cone_mu_[k] = p.mu;
        cone_R_[k] = p.R_WC;
      }
    }
    const auto& R = c.rows;
    Problem& P = problem;
    formulation.begin(P);
    if (R.has_momentum) {
      formulation.addTask(R.momentum, P);
    } else if (c.com.enabled) {
      const S m = S(Traits::RobotType::kTotalMass);
      momentum_task.mass = m;
      momentum_task.linear = true;
      momentum_task.angular = weight_angular > S(0);
      momentum_task.kp = c.com.kp;
      momentum_task.kd = c.com.kd;
      momentum_task.kk.setConstant(kk);
      momentum_task.c_ref = c.com.c_ref;
      momentum_task.cd_ref = c.com.cd_ref;
      momentum_task.cdd_ref = c.com.cdd_ref;
      momentum_task.k_ref.setZero();
      momentum_task.kd_ref.setZero();
      momentum_task.write(c.data, v, momentum_rows);
      for (int i = 0; i < 3; ++i) momentum_rows.weight[i] = c.com.weight[i] / (m * m);
      for (int i = 3; i < momentum_rows.rows; ++i) momentum_rows.weight[i] = weight_angular;
      formulation.addTask(momentum_rows, P);
    }
    for (int k = 0; k < Traits::kNFrameTasks; ++k)
      if (R.has_frame[k]) formulation.addTask(R.frame[k], P);
    if (R.has_posture) formulation.addTask(R.posture, P);
    formulation.addRegularisation(c.regularisation.weight_vdot, c.regularisation.weight_force, P);
    if (c.regularisation.weight_tangential_share > S(0)) addLoadShare(c, out, P);
    centroidal.write(c.data, c.contacts.contact_frame, centroidal_rows);
    dropHeldForceColumns(c.contacts, centroidal_rows);  // constraints/held_forces.hpp
    bool ok = formulation.addEquality(centroidal_rows, P);
    ok = ok && formulation.addEquality(R.no_slip, P);
    c.friction.write(c.contacts, normal_rows, true);  // Σρ within the normal bounds
    ok = ok && formulation.addInequality(normal_rows, P);
    ok = ok && formulation.addInequality(R.cop, P);
    ok = ok && formulation.addInequality(R.joint_limits, P);
    for (int k = 0; k < kNc; ++k) {  // ρ_max: no single basis intensity above the point's cap
      const S cap = c.contacts.normalUpper(k);
      if (cap < kInf<S>) P.ub.template segment<4>(kNv + 4 * k).setConstant(cap);
    }
    formulation.finish(P);
    if (!ok) return ControllerStatus::kAssemblyOverflow;
    const ControllerStatus st = solveQp<typename Traits::Clock>(solver, P, c.qp_settings, result, out);
    if (st != ControllerStatus::kOk) return st;
    formulation.split(result.z, out.vdot, out.f);
    return ControllerStatus::kOk;
  }

 private:
  /// 2μ_c² w_c on every ρ of point c, w_c from last tick's loads (load_share.hpp: left out when
  /// they are not known).
  template <class Ctrl, class Output>
  void addLoadShare(const Ctrl& c, const Output& out, Problem& P) const {
    S w[kNc];
    Eigen::Matrix<S, 3, 1> n[kNc];  // unused here (the term is the same along every edge)
    if (!loadShareWeights(c.contacts, c.regularisation, out, w, n)) return;
    for (int k = 0; k < kNc; ++k) w[k] *= S(2) * cone_mu_[k] * cone_mu_[k];
    formulation.addForceDiagonal(w, P);
  }

  S cone_mu_[kNc];
  Eigen::Matrix<S, 3, 3> cone_R_[kNc];
};

}  // namespace keel::wbc
