// The 6 unactuated rows of the floating-base equations of motion (Featherstone, RBDA 2008,
// §9.3 eq. 9.13 with contact forces; Herzog et al., "Momentum control with hierarchical inverse
// dynamics on a torque-controlled humanoid", Auton. Robots 40(3), 2016, eq. 3):
//
//   M v̇ + h = Sᵀ τ + J_cᵀ f,   S = [0 I]  ⇒  base rows:  M_b v̇ − J_c,bᵀ f = −h_b.
//
// J_c,b: the first 6 columns of the contact points' linear Jacobians (LOCAL_WORLD_ALIGNED, so
// Σ J_cᵀ f is the generalised force of world-frame point forces). The torques follow from the
// other NJ rows (controller.hpp); no τ variable is needed.
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC>
struct FloatingBaseDynamicsConstraint {
  static constexpr int kRowsMax = 6;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;

  /// data: generated Data (M, nle, J). contact_frame[c]: op-frame id of contact point c.
  template <class Data>
  void write(const Data& data, const int* contact_frame, Rows& out) const {
    out.uses_v = true;
    out.uses_f = true;
    out.rows = 6;
    out.A_v = data.M.template topRows<6>();
    for (int c = 0; c < NC; ++c)
      out.A_f.template block<6, 3>(0, 3 * c) =
          -data.J[contact_frame[c]].template block<3, 6>(0, 0).transpose();
    out.lower = -data.nle.template head<6>();
    out.upper = out.lower;
  }
};

}  // namespace keel::wbc
