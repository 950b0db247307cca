// The weighted QP as a controller formulation policy (traits.hpp): the controller's rows are
// summed into one cost and one constraint set by WeightedFormulation (weighted.hpp) and solved by
// one QP. This is the controller's original path, step for step (same row order, same
// arithmetic), so its outputs are bitwise those of the single-formulation controller.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/formulations/solve_qp.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/formulations/weighted.hpp"
#include "keel/wbc/status.hpp"

namespace keel::wbc {

template <class Traits>
class WeightedPolicy {
 public:
  using S = typename Traits::S;
  using ForceModel = typename Traits::ForceModel;
  using Sizes = typename Traits::Sizes;
  static constexpr int kNv = Traits::kNv, kNc = Traits::kNc;
  using Formulation = WeightedFormulation<S, kNv, kNc, ForceModel, Sizes::kNEqMax, Sizes::kNInMax>;
  static constexpr int kNz = Formulation::kNz;
  using Problem = typename Formulation::Problem;
  using Solver = typename Traits::template Solver<kNz, Sizes::kNEqMax, Sizes::kNInMax>;
  using Result = keel::qp::Result<S, kNz, Sizes::kNEqMax, Sizes::kNInMax>;

  Formulation formulation;
  Problem problem;
  Result result;
  Solver solver;

  WeightedPolicy() {
    for (int c = 0; c < kNc; ++c) cone_mu_[c] = S(-1);
  }

  template <class Ctrl, class VecV, class Output>
  ControllerStatus solve(const Ctrl& c, const VecV&, Output& out) {
    if (!ForceModel::kDirect)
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
    if (R.has_momentum) formulation.addTask(R.momentum, P);
    if (R.has_com) formulation.addTask(R.com, P);
    for (int k = 0; k < Traits::kNFrameTasks; ++k)
      if (R.has_frame[k]) formulation.addTask(R.frame[k], P);
    if (R.has_posture) formulation.addTask(R.posture, P);
    formulation.addRegularisation(c.regularisation.weight_vdot, c.regularisation.weight_force, P);
    if constexpr (ForceModel::kDirect)
      if (c.regularisation.weight_tangential_share > S(0)) addTangentialShare(c, out, P);
    bool ok = formulation.addEquality(R.dynamics, P);
    ok = ok && formulation.addEquality(R.no_slip, P);
    ok = ok && formulation.addInequality(R.friction, P);
    ok = ok && formulation.addInequality(R.torque, P);
    ok = ok && formulation.addInequality(R.cop, P);
    ok = ok && formulation.addInequality(R.joint_limits, P);
    formulation.finish(P);
    if (!ok) return ControllerStatus::kAssemblyOverflow;
    const ControllerStatus st = solveQp<typename Traits::Clock>(solver, problem, c.qp_settings, result, out);
    if (st != ControllerStatus::kOk) return st;
    formulation.split(result.z, out.vdot, out.f);
    have_solved_ = true;
    return ControllerStatus::kOk;
  }

 private:
  /// w_c = w_t · f̄ / max(f_n,c, f_floor) from the previous tick's solved forces (out.f, still
  /// last tick's here), over the points in contact (regularisation.hpp). After a fallback tick
  /// or before the first solve the loads are not known and the term is left out.
  template <class Ctrl, class Output>
  void addTangentialShare(const Ctrl& c, const Output& out, Problem& P) const {
    if (out.fallback || !have_solved_) return;
    S fn[kNc], w[kNc];
    Eigen::Matrix<S, 3, 1> n[kNc];
    S sum = S(0);
    int count = 0;
    for (int k = 0; k < kNc; ++k) {
      n[k] = c.contacts.contact[k].params.R_WC.col(2);
      fn[k] = n[k].dot(out.f.template segment<3>(3 * k));
      w[k] = S(0);
      if (!c.contacts.contact[k].inContact()) continue;
      sum += fn[k] > S(0) ? fn[k] : S(0);
      ++count;
    }
    if (count == 0 || !(sum > S(0))) return;
    const S mean = sum / S(count);
    const S floor = c.regularisation.share_load_floor > S(0) ? c.regularisation.share_load_floor : S(1);
    for (int k = 0; k < kNc; ++k)
      if (c.contacts.contact[k].inContact())
        w[k] = c.regularisation.weight_tangential_share * mean / (fn[k] > floor ? fn[k] : floor);
    formulation.addTangentialShare(w, n, P);
  }

  bool have_solved_ = false;
  S cone_mu_[kNc];
  Eigen::Matrix<S, 3, 3> cone_R_[kNc];
};

}  // namespace keel::wbc
