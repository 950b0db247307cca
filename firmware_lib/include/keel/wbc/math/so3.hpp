// SO(3) logarithm: the rotation vector ω = θ·a (|ω| ≤ π) with exp([ω]×) = R.
//
// Robust on all of SO(3) (Murray, Li & Sastry 1994, §2.2 eq. 2.17; the near-π branch follows
// Sola, Deray & Atchuthan, "A micro Lie theory for state estimation in robotics", 2018, eq. 143):
//   θ = atan2(|s|, (tr R − 1)/2),  s = ½ vee(R − Rᵀ) = sin θ · a
//   θ small:  ω = s (1 + θ²/6)          (θ/sin θ series)
//   θ near π: a from the symmetric part, R + Rᵀ = 2 cos θ I + 2 (1 − cos θ) a aᵀ, sign from s.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "keel/math/atan2.hpp"

namespace keel::wbc {

/// log(R) ∈ so(3) as a rotation vector [rad]. R: 3×3 rotation (orthonormal, det +1).
template <typename S>
Eigen::Matrix<S, 3, 1> log3(const Eigen::Matrix<S, 3, 3>& R) {
  using std::sqrt;
  const Eigen::Matrix<S, 3, 1> s(S(0.5) * (R(2, 1) - R(1, 2)), S(0.5) * (R(0, 2) - R(2, 0)),
                                 S(0.5) * (R(1, 0) - R(0, 1)));
  S c = S(0.5) * (R(0, 0) + R(1, 1) + R(2, 2) - S(1));
  if (c > S(1)) c = S(1);
  if (c < S(-1)) c = S(-1);
  const S sn = s.norm();
  const S theta = keel::math::atan2(sn, c);  // bitwise on every target
  if (theta < S(1e-4)) return s * (S(1) + theta * theta / S(6));
  // π written out: M_PI is not standard C++ (newlib hides it under -std=c++17).
  if (S(3.14159265358979323846) - theta > S(1e-3)) return s * (theta / sn);
  // Near π: the axis from the diagonal, the largest component first (best conditioned).
  const S omc = S(1) - c;  // ≈ 2
  Eigen::Matrix<S, 3, 1> a;
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (R(i, i) > R(k, k)) k = i;
  S ak = (R(k, k) - c) / omc;
  a[k] = sqrt(ak > S(0) ? ak : S(0));
  for (int j = 0; j < 3; ++j)
    if (j != k) a[j] = (R(k, j) + R(j, k)) / (S(2) * omc * a[k]);
  if (a.dot(s) < S(0)) a = -a;
  return a * theta;
}

}  // namespace keel::wbc
