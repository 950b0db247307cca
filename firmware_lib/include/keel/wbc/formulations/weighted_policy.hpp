// The weighted QP as a controller formulation policy (traits.hpp): the controller's rows are
// summed into one cost and one constraint set by WeightedFormulation (weighted.hpp) and solved by
// one QP. This is the controller's original path, step for step (same row order, same
// arithmetic), so its outputs are bitwise those of the single-formulation controller.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/formulations/load_share.hpp"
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
    return ControllerStatus::kOk;
  }

 private:
  /// The load-shared tangential term with last tick's loads (load_share.hpp: left out when they
  /// are not known).
  template <class Ctrl, class Output>
  void addTangentialShare(const Ctrl& c, const Output& out, Problem& P) const {
    S w[kNc];
    Eigen::Matrix<S, 3, 1> n[kNc];
    if (loadShareWeights(c.contacts, c.regularisation, out, w, n)) formulation.addTangentialShare(w, n, P);
  }

  S cone_mu_[kNc];
  Eigen::Matrix<S, 3, 3> cone_R_[kNc];
};

}  // namespace keel::wbc
