// Keel WBC: scalar helpers and the row blocks every task and constraint writes into.
//
// Decision variables (in "force space", before any force parameterisation):
//   z_f = [ v̇ (NV) ; f_0 (3) ; ... ; f_{NC-1} (3) ]
//   v̇   generalised acceleration in the coordinates of keel/conventions.hpp [m/s², rad/s²]
//   f_c point-contact force acting on the robot at contact c, expressed in W [N]
// A formulation maps the force columns to its own variables (e.g. f_c = U_c β_c for the m-edge
// cone) — tasks and constraints never see that choice.
//
// Storage is fixed (template capacities); `rows` is the active row count set at run time.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

namespace keel::wbc {

/// +∞ of the scalar type (a missing side of a constraint row).
template <typename S>
constexpr S kInf = std::numeric_limits<S>::infinity();

/// True when every coefficient of an Eigen expression is finite (no NaN, no ±∞).
template <typename Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& x) {
  for (int j = 0; j < x.cols(); ++j)
    for (int i = 0; i < x.rows(); ++i)
      if (!std::isfinite(x(i, j))) return false;
  return true;
}

/// The same for a plain fixed-size matrix (contiguous, R·C values), branch-free: x − x is +0
/// for every finite x and NaN for ±∞ and NaN, so the sum of the x − x is 0 exactly when every
/// value is finite (a sum of zeros cannot overflow; NaN propagates). Four accumulators, which the
/// compiler packs into vector lanes: about 2 instructions per value instead of 5.5 for
/// std::isfinite with a branch each (the G1 tick checks M and nle, 1 260 values, every tick).
/// Needs IEEE arithmetic without -ffast-math (the project never uses it: determinism).
/// Not keel::qp::detail::allFinite (pointer and run-time count, exponent-bit test): that loop is
/// not vectorised on SSE2 (no 64-bit integer compare; ~10 instructions per value), and a run-time
/// count with this loop's tail, inlined at a constant size, fails arm-none-eabi-gcc 12's
/// -Waggressive-loop-optimizations, hence the template sizes here.
template <typename S, int R, int C, int O, int MR, int MC, typename std::enable_if<(R > 0 && C > 0), int>::type = 0>
bool allFinite(const Eigen::Matrix<S, R, C, O, MR, MC>& x) {
  static_assert(std::numeric_limits<S>::is_iec559, "IEEE arithmetic only");
  constexpr int n = R * C, n4 = n - n % 4;
  const S* p = x.data();
  S s0 = S(0), s1 = S(0), s2 = S(0), s3 = S(0);
  for (int k = 0; k < n4; k += 4) {
    s0 += p[k] - p[k];
    s1 += p[k + 1] - p[k + 1];
    s2 += p[k + 2] - p[k + 2];
    s3 += p[k + 3] - p[k + 3];
  }
  for (int k = n4; k < n; ++k) s0 += p[k] - p[k];
  return (s0 + s1) + (s2 + s3) == S(0);
}

/// Rows A z_f with A = [A_v (rows×NV) | A_f (rows×NF)], NF = 3·NC.
/// `uses_v` / `uses_f` let a formulation skip column blocks known to be zero: a block whose flag
/// is false is never read by any formulation (its contents do not matter), and the writers that
/// clear a flag leave that block as constructed (zero) instead of zeroing it every tick.
template <typename S, int RMax, int NV, int NF>
struct LinearRows {
  static constexpr int kRowsMax = RMax;
  int rows = 0;          ///< active rows, 0 ≤ rows ≤ RMax
  bool uses_v = true;    ///< A_v may be non-zero
  bool uses_f = false;   ///< A_f may be non-zero
  Eigen::Matrix<S, RMax, NV> A_v = Eigen::Matrix<S, RMax, NV>::Zero();
  Eigen::Matrix<S, RMax, NF> A_f = Eigen::Matrix<S, RMax, NF>::Zero();
};

/// Task rows: minimise Σ_i w_i (A_i z_f − b_i)² (a least-squares objective; the formulation decides
/// whether it becomes a weighted cost, a priority level, or a null-space projection).
template <typename S, int RMax, int NV, int NF>
struct TaskRows : LinearRows<S, RMax, NV, NF> {
  Eigen::Matrix<S, RMax, 1> b = Eigen::Matrix<S, RMax, 1>::Zero();       ///< target [task units]
  Eigen::Matrix<S, RMax, 1> weight = Eigen::Matrix<S, RMax, 1>::Ones();  ///< w_i ≥ 0 per row
  /// Structure hint: ≥ 0 when A_v is a selection from this column on (row i = e_{selects_v + i}ᵀ,
  /// A_v = [0 | I]) and uses_f is false; −1 (default) otherwise. A_v is still written in full,
  /// so a formulation that reads A_v needs nothing else; the weighted formulation uses the hint to
  /// skip its scan of each row for non-zeros (weighted.hpp, addTask). Set by PostureTask.
  int selects_v = -1;
};

/// Constraint rows: lower ≤ A z_f ≤ upper (lower = upper for an equality, ±∞ for a missing side).
template <typename S, int RMax, int NV, int NF>
struct ConstraintRows : LinearRows<S, RMax, NV, NF> {
  Eigen::Matrix<S, RMax, 1> lower = Eigen::Matrix<S, RMax, 1>::Zero();
  Eigen::Matrix<S, RMax, 1> upper = Eigen::Matrix<S, RMax, 1>::Zero();
};

/// Cross-product (skew) matrix [a]× with [a]× b = a × b.
template <typename S>
Eigen::Matrix<S, 3, 3> skew(const Eigen::Matrix<S, 3, 1>& a) {
  Eigen::Matrix<S, 3, 3> m;
  m << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return m;
}

}  // namespace keel::wbc
