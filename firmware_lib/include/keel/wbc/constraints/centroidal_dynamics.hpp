// Centroidal dynamics (Orin, Goswami & Lee, "Centroidal dynamics of a humanoid robot", Auton.
// Robots 35, 2013, eq. 11; Koolen et al., "Design of a momentum-based control framework and
// application to the humanoid robot Atlas", IJHR 13(1), 2016, eq. 4):
//
//   ḣ_G = A_G v̇ + Ȧ_G v = W_g + Σ_c Q_c f_c,   W_g = [m g; 0],   Q_c = [I; [p_c − c]×]
//
// (linear; angular about the CoM c, in W; the wrench of point force f_c at p_c about c). As rows
// in z_f = [v̇; f]:   A_G v̇ − Σ_c Q_c f_c = W_g − Ȧ_G v   (6 equalities, N and N·m).
// With the edge-cone force model f_c = U_c ρ_c (friction_cone.hpp) this is A q̈ + Ȧq̇ = W_g + Qρ.
// It is the same physics as the 6 floating-base rows (floating_base_dynamics.hpp), written with
// A_G instead of M_b.
#pragma once

#include <keel/conventions.hpp>

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC>
struct CentroidalDynamicsConstraint {
  static constexpr int kRowsMax = 6;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  S mass = S(1);  ///< total mass m [kg]

  /// data: generated Data (Ag, Ag_dot_v, com, p_WF). contact_frame[c]: op-frame id of contact c.
  template <class Data>
  void write(const Data& data, const int* contact_frame, Rows& out) const {
    out.uses_v = true;
    out.uses_f = true;
    out.rows = 6;
    out.A_v = data.Ag;
    for (int c = 0; c < NC; ++c) {
      const Eigen::Matrix<S, 3, 1> r = data.p_WF[contact_frame[c]] - data.com;
      out.A_f.template block<3, 3>(0, 3 * c) = -Eigen::Matrix<S, 3, 3>::Identity();
      out.A_f.template block<3, 3>(3, 3 * c) = -skew<S>(r);
    }
    out.lower = -data.Ag_dot_v;
    out.lower[2] -= mass * S(keel::kGravity);
    out.upper = out.lower;
  }
};

}  // namespace keel::wbc
