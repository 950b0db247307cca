// Regularisation of v̇ and of the force variables: w_v ‖v̇‖² + w_f ‖z_force‖². It keeps the
// Hessian positive definite (FORMAT.md §6.1: H ⊇ 2·reg·I) and the force distribution unique.
// A diagonal task: a formulation adds it to its cost directly (no rows are formed); a hierarchical
// formulation puts it at the lowest priority. The force term acts on the formulation's force
// variables (f, or the cone coefficients β).
#pragma once

namespace keel::wbc {

template <typename S>
struct RegularisationTask {
  S weight_vdot = S(1e-4);   ///< w_v [1/(m/s²)² ...]
  S weight_force = S(1e-4);  ///< w_f [1/N²]
};

}  // namespace keel::wbc
