// The hierarchical QP (hierarchical_qp.hpp) as a controller policy. Variables x = [v̇; f]
// (NV + 3·NC, world-frame point forces; DirectForce only). Default priority levels:
//
//   0  physics equalities: floating-base dynamics (6) and contact no-slip / zero-wrench rows —
//      solved exactly (minimum-norm least squares), so they hold to round-off whatever follows;
//      the no-slip rows of groups in contact with the contact damping contact_kd (task_stack.hpp,
//      "Contact damping": nothing below level 0 can act on the contact velocity);
//   1  contact inequalities with slacks: friction pyramid, unilateral / ramped normal bounds, CoP;
//   2  torque limits and joint-position limits (constraints/joint_limits.hpp) with slacks (a level
//      of their own: one level's slacks are bounded in number, hierarchical_qp.hpp; when both
//      levels are feasible, as in normal operation, the order is moot);
//   3  centroidal momentum, CoM and frame tasks (base orientation, feet, hands), weighted
//      against each other by their row weights;
//   4  posture;
//   5  regularisation: √w_v v̇ = 0, √w_f f = 0 (makes the force distribution unique).
//
// Levels of the momentum, CoM, frame and posture tasks can be changed (level_*; 0 … 5). Every
// level QP must be optimal, otherwise the tick fails (kQpFailed: the controller's fallback).
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/formulations/hierarchical_qp.hpp"
#include "keel/wbc/formulations/task_stack.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/status.hpp"

namespace keel::wbc {

template <class Traits>
class HierarchicalPolicy {
 public:
  using S = typename Traits::S;
  static_assert(Traits::ForceModel::kDirect, "the hierarchical QP is written for the direct force model");
  static constexpr int kNv = Traits::kNv, kNj = Traits::kNj, kNc = Traits::kNc, kNg = Traits::kNg;
  static constexpr int kNf = Traits::kNf, kNx = kNv + kNf, kNft = Traits::kNFrameTasks;
  static constexpr int kLevels = 6;
  static constexpr int kRowsMax = 6 + 6 * kNg + 6 + 3 + 6 * kNft + kNj + kNx;
  static constexpr int kLevelRowsMax = kNx;
  static constexpr int kNIn = 5 * kNc + kNj + kNc + kNj;
  template <typename Sc, int N, int NEq, int NIn>
  using SolverT = typename Traits::template Solver<N, NEq, NIn>;
  static constexpr int kSlackMax = 5 * kNc + kNc > 2 * kNj ? 5 * kNc + kNc : 2 * kNj;
  using Hqp = HierarchicalQp<S, kNx, kLevels, kRowsMax, kLevelRowsMax, kNIn, kSlackMax, SolverT>;

  /// Contact-velocity damping added to the no-slip rows' targets, ẍ_c,des = −K_d J_c q̇ on the
  /// groups in contact [1/s] (task_stack.hpp; level 0 here, "Contact damping": a prioritised contact task needs
  /// it; 0 keeps the rows' own target).
  S contact_kd = S(20);
  int level_momentum = 3, level_com = 3, level_posture = 4;
  int level_frame[kNft];
  Hqp hqp;

  HierarchicalPolicy() {
    for (int k = 0; k < kNft; ++k) level_frame[k] = 3;
  }

  template <class Ctrl, class VecV, class Output>
  ControllerStatus solve(const Ctrl& c, const VecV& v, Output& out) {
    const auto& R = c.rows;
    hqp.begin();
    Eigen::Matrix<S, Ctrl::Rows::kNg * 6, 1> b_contact;  // no-slip targets with the contact damping
    contactTargets(c, v, contact_kd, b_contact);
    bool ok = addEqualities(0, R.dynamics) && addEqualities(0, R.no_slip, b_contact);
    ok = ok && addInequalities(1, R.friction) && addInequalities(1, R.cop) && addInequalities(2, R.torque) &&
              addInequalities(2, R.joint_limits);
    if (R.has_momentum) ok = ok && addTask(level_momentum, R.momentum);
    if (R.has_com) ok = ok && addTask(level_com, R.com);
    for (int k = 0; k < kNft; ++k)
      if (R.has_frame[k]) ok = ok && addTask(level_frame[k], R.frame[k]);
    if (R.has_posture) ok = ok && addTask(level_posture, R.posture);
    Eigen::Matrix<S, 1, kNx> e = Eigen::Matrix<S, 1, kNx>::Zero();
    for (int i = 0; i < kNx && ok; ++i) {
      const S wi = i < kNv ? c.regularisation.weight_vdot : c.regularisation.weight_force;
      if (!(wi > S(0))) continue;
      e.setZero();
      e[i] = S(1);
      ok = hqp.addEqualityRow(kLevels - 1, e, S(0), wi);
    }
    if (!ok) return ControllerStatus::kAssemblyOverflow;
    const std::int64_t t0 = Traits::Clock::nowNs();
    int iterations = 0;
    out.qp_status = hqp.solve(c.qp_settings, iterations);
    out.t_solve_ns = Traits::Clock::nowNs() - t0;
    out.qp_iterations = iterations;
    out.qp_primal_residual = hqp.level_residual[0];
    out.qp_dual_residual = S(0);
    out.qp_objective = hqp.level_residual[kLevels - 1];
    if (out.qp_status != keel::qp::Status::kOptimal) return ControllerStatus::kQpFailed;
    if (!allFinite(hqp.x)) return ControllerStatus::kNonFiniteSolution;
    out.vdot = hqp.x.template head<kNv>();
    out.f = hqp.x.template tail<kNf>();
    return ControllerStatus::kOk;
  }

 private:
  template <class Rows>
  Eigen::Matrix<S, 1, kNx> row(const Rows& t, int i) const {
    Eigen::Matrix<S, 1, kNx> a;
    if (t.uses_v)
      a.template head<kNv>() = t.A_v.row(i);
    else
      a.template head<kNv>().setZero();
    if (t.uses_f)
      a.template tail<kNf>() = t.A_f.row(i);
    else
      a.template tail<kNf>().setZero();
    return a;
  }
  template <class Rows>
  bool addEqualities(int level, const Rows& c) {
    return addEqualities(level, c, c.lower);
  }
  template <class Rows, class VecB>
  bool addEqualities(int level, const Rows& c, const VecB& target) {
    for (int i = 0; i < c.rows; ++i)
      if (!hqp.addEqualityRow(level, row(c, i), target[i], S(1))) return false;
    return true;
  }
  template <class Rows>
  bool addInequalities(int level, const Rows& c) {
    for (int i = 0; i < c.rows; ++i)
      if (!hqp.addInequalityRow(level, row(c, i), c.lower[i], c.upper[i])) return false;
    return true;
  }
  template <class Rows>
  bool addTask(int level, const Rows& t) {
    for (int i = 0; i < t.rows; ++i) {
      if (!(t.weight[i] > S(0))) continue;
      if (!hqp.addEqualityRow(level, row(t, i), t.b[i], t.weight[i])) return false;
    }
    return true;
  }
};

}  // namespace keel::wbc
