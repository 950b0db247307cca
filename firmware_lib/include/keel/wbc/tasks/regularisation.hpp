// Regularisation of v̇ and of the force variables: w_v ‖v̇‖² + w_f ‖z_force‖². It keeps the
// Hessian positive definite (FORMAT.md §6.1: H ⊇ 2·reg·I) and the force distribution unique.
// A diagonal task: a formulation adds it to its cost directly (no rows are formed); a hierarchical
// formulation puts it at the lowest priority. The force term acts on the formulation's force
// variables (f, or the cone coefficients β).
//
// Load-shared tangential regularisation (optional, weight_tangential_share > 0; the weighted QP
// with DirectForce, and the momentum-based policy as an equivalent diagonal term on its cone-edge
// intensities, momentum_policy.hpp): Σ_c w_c ‖(I − n_c n_cᵀ) f_c‖² with w_c = w_t · f̄ / max(f_n,c, f_floor), f_n,c the
// normal force of point c on the previous solved tick and f̄ their mean over the points in
// contact. With the isotropic term alone, min Σ‖f_t,c‖² subject to Σ f_t,c = F_t splits the
// tangential load equally over the points, whatever their normal loads: a lightly loaded foot
// about to lift off gets the same tangential force as the stance foot and sits on its friction
// limit (and a compliant plant's regularised friction creeps at a rate ∝ f_t / (μ f_n)). With
// w_c ∝ 1/f_n,c the split is f_t,c ∝ f_n,c: every point uses the same fraction of its friction
// (the distribution with the largest uniform friction margin), one tick late, without leaving
// the QP class (a diagonal term for ground-aligned contact frames).
#pragma once

namespace keel::wbc {

template <typename S>
struct RegularisationTask {
  S weight_vdot = S(1e-4);   ///< w_v [1/(m/s²)² ...]
  S weight_force = S(1e-4);  ///< w_f [1/N²]
  S weight_tangential_share = S(0);  ///< w_t [1/N²]: load-shared tangential term (0: off)
  S share_load_floor = S(1);         ///< f_floor [N]: normal load below which w_c stops growing
};

}  // namespace keel::wbc
