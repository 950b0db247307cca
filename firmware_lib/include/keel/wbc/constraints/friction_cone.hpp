// m-edge polyhedral friction cone, f = U β with β ≥ 0 (Pollard & Reitsma 2001; Stewart & Trinkle
// 1996). Edge i = 1..m, in the contact frame C (z = normal):
//
//   u_i = [ μ cos(2π(i − ½)/m),  μ sin(2π(i − ½)/m),  1 ]ᵀ,     f_C = Σ_i β_i u_i,  β_i ≥ 0.
//
// Every edge lies on the Coulomb cone ‖f_t‖ = μ f_n, so the polyhedral cone is inscribed in it;
// m = 4 gives exactly the pyramid |f_x|, |f_y| ≤ μ/√2 f_z of friction_pyramid.hpp. The normal force
// is f_n = Σ_i β_i (every u_i has unit normal component).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "keel/math/sincos.hpp"

namespace keel::wbc {

/// U (3×M): the cone edges expressed in W, columns R_WC u_i. mu ≥ 0 [-].
template <typename S, int M>
Eigen::Matrix<S, 3, M> frictionConeEdges(S mu, const Eigen::Matrix<S, 3, 3>& R_WC) {
  static_assert(M >= 3, "a pointed polyhedral cone needs at least 3 edges");
  Eigen::Matrix<S, 3, M> U;
  for (int i = 0; i < M; ++i) {
    // π written out: M_PI is not standard C++ (newlib hides it under -std=c++17).
    const S a = S(2) * S(3.14159265358979323846) * (S(i) + S(0.5)) / S(M);  // 2π(i' − ½)/m with i' = i + 1
    const Eigen::Matrix<S, 3, 1> u_C(mu * keel::math::cos(a), mu * keel::math::sin(a), S(1));
    U.col(i) = R_WC * u_C;
  }
  return U;
}

/// Force models a formulation can use for the force columns (see formulations/weighted.hpp).
/// DirectForce: the QP variables are f_c itself (3 per contact), friction as pyramid rows.
struct DirectForce {
  static constexpr int kCoords = 3;
  static constexpr bool kDirect = true;
};
/// EdgeCone<M>: the QP variables are β_c (M per contact, bounds β ≥ 0), f_c = U_c β_c.
template <int M>
struct EdgeCone {
  static_assert(M >= 3, "at least 3 edges");
  static constexpr int kCoords = M;
  static constexpr bool kDirect = false;
};

}  // namespace keel::wbc
