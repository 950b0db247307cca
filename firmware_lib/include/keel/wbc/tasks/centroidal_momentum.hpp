// Centroidal momentum rate task (Orin & Goswami, "Centroidal momentum matrix of a humanoid
// robot", IROS 2008; Lee & Goswami, "A momentum-based balance controller for humanoid robots on
// non-level and non-stationary ground", Auton. Robots 33(4), 2012, eq. 19–21):
//
//   A_G v̇ + Ȧ_G v = ḣ_G,des,   h_G = [l; k] = A_G v  (linear; angular about the CoM, in W)
//   l̇_des = m ( c̈_ref + K_p (c_ref − c) + K_d (ċ_ref − ċ) ),  ċ = l / m
//   k̇_des = k̇_ref + K_k (k_ref − k)
//
// Rows: 3 (linear), 3 (angular) or 6, each with its own weight. Units: rows in N and N·m.
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NF>
struct CentroidalMomentumTask {
  static constexpr int kRowsMax = 6;
  using Rows = TaskRows<S, kRowsMax, NV, NF>;
  using V3 = Eigen::Matrix<S, 3, 1>;

  bool enabled = true;
  bool linear = true, angular = true;  ///< which halves to write
  S weight_linear = S(1), weight_angular = S(1);
  S mass = S(1);                       ///< total mass m [kg]
  V3 kp = V3::Constant(S(100));        ///< K_p [1/s²]
  V3 kd = V3::Constant(S(20));         ///< K_d [1/s]
  V3 kk = V3::Constant(S(10));         ///< K_k angular-momentum gain [1/s]
  V3 c_ref = V3::Zero(), cd_ref = V3::Zero(), cdd_ref = V3::Zero();  ///< [m], [m/s], [m/s²]
  V3 k_ref = V3::Zero(), kd_ref = V3::Zero();  ///< [N·m·s], [N·m]

  bool referencesFinite() const {
    return allFinite(c_ref) && allFinite(cd_ref) && allFinite(cdd_ref) && allFinite(k_ref) &&
           allFinite(kd_ref);
  }

  /// data: generated Data (Ag, Ag_dot_v, com); v: generalised velocity (NV).
  template <class Data, class VecV>
  void write(const Data& data, const VecV& v, Rows& out) const {
    out.uses_v = true;
    out.uses_f = false;
    const Eigen::Matrix<S, 6, 1> h = data.Ag * v;
    int r = 0;
    if (linear) {
      const V3 cd = h.template head<3>() / mass;
      const V3 ldot = mass * (cdd_ref + kp.cwiseProduct(c_ref - data.com) +
                              kd.cwiseProduct(cd_ref - cd));
      out.A_v.template middleRows<3>(r) = data.Ag.template topRows<3>();
      out.b.template segment<3>(r) = ldot - data.Ag_dot_v.template head<3>();
      out.weight.template segment<3>(r).setConstant(weight_linear);
      r += 3;
    }
    if (angular) {
      const V3 kdot = kd_ref + kk.cwiseProduct(k_ref - h.template tail<3>());
      out.A_v.template middleRows<3>(r) = data.Ag.template bottomRows<3>();
      out.b.template segment<3>(r) = kdot - data.Ag_dot_v.template tail<3>();
      out.weight.template segment<3>(r).setConstant(weight_angular);
      r += 3;
    }
    out.rows = r;
  }
};

}  // namespace keel::wbc
