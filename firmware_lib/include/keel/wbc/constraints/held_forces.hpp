// Contact points whose force is held at zero leave the rows that couple forces to the motion.
//
// A point that is not in contact, or whose normal cap is 0 (ContactSet::forceHeldAtZero), has
// f_c = 0 in every point that the contact rows allow: its bounds 0 ≤ f_z ≤ 0 (or its group's
// zero-wrench rows W_g f_g = 0 with f_z ≥ 0) and the friction rows |f_t| ≤ μ f_z pin all three
// components. Its columns in the floating-base dynamics, torque-limit, centroidal-dynamics and
// CoP rows multiply a zero, so zeroing them changes no feasible point and no optimum in exact
// arithmetic (the inverse dynamics τ = M v̇ + h − J_cᵀ f is unchanged too: f_c = 0).
//
// Why: with the columns in, the range-space QP (qp/solver.hpp) computes such a force as
// z_f = −D⁻¹A_fᵀμ, a difference of terms of size D⁻¹|μ| (D = 2·w_f ≈ 2e-4, |μ| ≈ 1e2 for the
// dynamics rows), so it comes out as rounding noise of size D⁻¹|μ|ε — 1e-12 N in double, 6e-2 N in
// float, far above tol_primal — and the iteration then adds the degenerate rows that pin the
// point (its f_z ∈ [0, 0] and four friction rows, all active at one vertex) one by one, until a
// near-dependent working set fails (README "Single precision": the float G1 in single support;
// host_tests/sim/README.md: the re-attach tick of a push, whose caps start at 0). With the
// columns zeroed, the point's forces appear only in rows that hold them at zero and in the
// diagonal regularisation: z₀ and every multiplier leave them exactly 0, in any precision.
#pragma once

#include "keel/wbc/common.hpp"
#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

/// Zeroes, in rows 0 … rows.rows − 1, the three force columns of every contact point whose force
/// is held at zero. rows: ConstraintRows with 3·NC force columns (A_f, rows.rows × 3NC).
template <typename S, int NC, int NG, class Rows>
void dropHeldForceColumns(const ContactSet<S, NC, NG>& contacts, Rows& rows) {
  for (int c = 0; c < NC; ++c)
    if (contacts.forceHeldAtZero(c))
      for (int i = 0; i < rows.rows; ++i)
        for (int e = 0; e < 3; ++e) rows.A_f(i, 3 * c + e) = S(0);
}

}  // namespace keel::wbc
