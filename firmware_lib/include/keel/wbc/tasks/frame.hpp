// Operational-frame tracking task, 3-D (position), 3-D orientation only, or 6-D: swing foot,
// hands, base or torso orientation. With the LOCAL_WORLD_ALIGNED Jacobian J_F (6×NV) and drift
// J̇_F v (classical acceleration bias, keel/conventions.hpp):
//
//   J_F v̇ + J̇_F v = ẍ_des                                   (Khatib 1987 operational space;
//   p̈_des = p̈_ref + K_p (p_ref − p) + K_d (ṗ_ref − ṗ)         Sentis & Khatib 2005)
//   ω̇_des = ω̇_ref + K_r log(R_ref R_WFᵀ) + K_w (ω_ref − ω)   (error in W; log3 in math/so3.hpp,
//                                                              Bullo & Murray 1995 PD on SO(3))
#pragma once

#include "keel/wbc/common.hpp"
#include "keel/wbc/math/so3.hpp"

namespace keel::wbc {

enum class FrameTaskMode : unsigned char { kPosition = 0, kOrientation, kPose };

template <typename S, int NV, int NF>
struct FrameTask {
  static constexpr int kRowsMax = 6;
  using Rows = TaskRows<S, kRowsMax, NV, NF>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;

  bool enabled = false;
  int frame = 0;  ///< op-frame id
  FrameTaskMode mode = FrameTaskMode::kPose;
  S weight_position = S(10), weight_orientation = S(10);
  V3 kp = V3::Constant(S(100)), kd = V3::Constant(S(20));   ///< position gains [1/s²], [1/s]
  V3 kr = V3::Constant(S(100)), kw = V3::Constant(S(20));   ///< orientation gains
  V3 p_ref = V3::Zero(), v_ref = V3::Zero(), a_ref = V3::Zero();   ///< [m], [m/s], [m/s²] in W
  M3 R_ref = M3::Identity();                                        ///< R_W,Fref
  V3 w_ref = V3::Zero(), wd_ref = V3::Zero();                      ///< [rad/s], [rad/s²] in W

  bool referencesFinite() const {
    return allFinite(p_ref) && allFinite(v_ref) && allFinite(a_ref) && allFinite(R_ref) &&
           allFinite(w_ref) && allFinite(wd_ref);
  }

  template <class Data, class VecV>
  void write(const Data& data, const VecV& v, Rows& out) const {
    out.uses_v = true;
    out.uses_f = false;
    const auto& J = data.J[frame];
    const Eigen::Matrix<S, 6, 1> xd = J * v;
    int r = 0;
    if (mode != FrameTaskMode::kOrientation) {
      out.A_v.template middleRows<3>(r) = J.template topRows<3>();
      out.b.template segment<3>(r) = a_ref + kp.cwiseProduct(p_ref - data.p_WF[frame]) +
                                     kd.cwiseProduct(v_ref - xd.template head<3>()) -
                                     data.Jdot_v[frame].template head<3>();
      out.weight.template segment<3>(r).setConstant(weight_position);
      r += 3;
    }
    if (mode != FrameTaskMode::kPosition) {
      const M3 R_err = R_ref * data.R_WF[frame].transpose();
      out.A_v.template middleRows<3>(r) = J.template bottomRows<3>();
      out.b.template segment<3>(r) = wd_ref + kr.cwiseProduct(log3<S>(R_err)) +
                                     kw.cwiseProduct(w_ref - xd.template tail<3>()) -
                                     data.Jdot_v[frame].template tail<3>();
      out.weight.template segment<3>(r).setConstant(weight_orientation);
      r += 3;
    }
    out.rows = r;
  }
};

}  // namespace keel::wbc
