// Independent KKT and Farkas-certificate checks in long double (80-bit on x86-64), computed
// from the dense instance and a candidate (z, y) only — nothing from the solver's internals.
//
// Scaled residuals (each is ≤ 1e-8 for an accepted solution in the tests):
//   stationarity  max_j |r_j| / (1 + max_j T_j),   r = Hz + g + A_eqᵀy_eq + Cᵀy_in + y_bnd,
//                 T_j = |g_j| + Σ_k |H_jk z_k| + Σ_i |A_ij y_eq,i| + Σ_i |C_ij y_in,i| + |y_bnd,j|
//   primal        max_i viol_i / (1 + |b_i| + Σ_j |a_ij z_j|)   over equalities, rows, bounds
//   dual (sign)   max wrong-sign multiplier / (1 + max |y|)  (y_in > 0 needs a finite u, y_in < 0
//                 a finite l; same for bounds)
//   complementarity  max_i |y_i|·|slack_i| / ((1 + max|y|)(1 + |b_i| + Σ_j |a_ij z_j|)),
//                 slack to the side the multiplier's sign selects.
#pragma once

#include <vector>

#include "fixture_io.hpp"

namespace keel::qp::test {

struct KktResiduals {
  long double stat = 0, prim = 0, dual = 0, comp = 0;
  long double stat_abs = 0, prim_abs = 0;  ///< unscaled max |r_j| and max violation
  long double worst() const {
    long double w = stat;
    if (prim > w) w = prim;
    if (dual > w) w = dual;
    if (comp > w) w = comp;
    return w;
  }
};

KktResiduals kktResiduals(const DenseQp& q, const std::vector<double>& z, const std::vector<double>& y_eq,
                          const std::vector<double>& y_in, const std::vector<double>& y_bnd);

struct Certificate {
  long double residual = 0;  ///< max_j |A_eqᵀy_eq + Cᵀy_in + y_bnd|_j
  long double sigma = 0;     ///< support value σ(y) (FORMAT.md §3.4)
  long double wrong_side = 0;  ///< largest multiplier on an infinite side
  long double ymax = 0;
  /// Proves infeasibility of every z with ‖z‖₁ ≤ zmax: σ < 0 and residual·zmax < |σ|.
  bool proves(long double zmax) const { return sigma < 0 && wrong_side == 0 && residual * zmax < -sigma; }
};

Certificate checkCertificate(const DenseQp& q, const std::vector<double>& y_eq, const std::vector<double>& y_in,
                             const std::vector<double>& y_bnd);

}  // namespace keel::qp::test
