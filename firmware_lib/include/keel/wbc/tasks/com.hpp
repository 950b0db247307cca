// Centre-of-mass position task: J_com v̇ + J̇_com v = c̈_des,
//   c̈_des = c̈_ref + K_p (c_ref − c) + K_d (ċ_ref − J_com v)       (3 rows, m/s²).
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NF>
struct ComTask {
  static constexpr int kRowsMax = 3;
  using Rows = TaskRows<S, kRowsMax, NV, NF>;
  using V3 = Eigen::Matrix<S, 3, 1>;

  bool enabled = true;
  V3 weight = V3::Constant(S(100));  ///< per-axis weights
  V3 kp = V3::Constant(S(100));      ///< [1/s²]
  V3 kd = V3::Constant(S(20));       ///< [1/s]
  V3 c_ref = V3::Zero(), cd_ref = V3::Zero(), cdd_ref = V3::Zero();  ///< [m], [m/s], [m/s²]

  bool referencesFinite() const { return allFinite(c_ref) && allFinite(cd_ref) && allFinite(cdd_ref); }

  template <class Data, class VecV>
  void write(const Data& data, const VecV& v, Rows& out) const {
    out.uses_v = true;
    out.uses_f = false;
    out.rows = 3;
    const V3 cd = data.Jcom * v;
    out.A_v = data.Jcom;
    out.b = cdd_ref + kp.cwiseProduct(c_ref - data.com) + kd.cwiseProduct(cd_ref - cd) -
            data.Jcom_dot_v;
    out.weight = weight;
  }
};

}  // namespace keel::wbc
