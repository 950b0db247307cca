// Keel QP: problem, settings and result types (the solver's public contract).
//
//   minimize   ½ zᵀ H z + gᵀ z
//   subject to A_eq z = b_eq          (n_eq rows)
//              l ≤ C z ≤ u            (n_in rows, either side may be ±∞; l = u allowed)
//              lb ≤ z ≤ ub            (n simple bounds, ±∞ allowed)
//
// Capacities are template parameters; the active sizes (n, n_eq, n_in) are run-time values
// ≤ the capacities, so contacts can come and go without allocation or re-instantiation.
// Only the leading n×n / n_eq×n / n_in×n blocks are read (H: its lower triangle only).
// A_eq and C are row-major (the solver packs each row's non-zeros once per call).
//
// Multiplier sign convention (as ../shared/qp/FORMAT.md §3.1):
//   H z + g + A_eqᵀ y_eq + Cᵀ y_in + y_bnd = 0,
//   y_in[i] > 0 ⇔ upper side active, y_in[i] < 0 ⇔ lower side active (same for y_bnd).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace keel::qp {

enum class Status : std::uint8_t {
  kOptimal = 0,          ///< KKT conditions verified on the caller's data: every row within
                         ///< tol_primal·(1 + |b_i|), scaled stationarity ≤ tol_dual, signs right
  kInfeasible,           ///< constraints are inconsistent: y is a verified Farkas certificate
                         ///< (σ(y) = −1; solver.hpp "Ill-conditioned H" states what it proves)
  kIterationLimit,       ///< cap reached: z is the best iterate (documented criterion)
  kNumericalFailure,     ///< H not positive definite, or the answer did not verify (e.g. an
                         ///< ill-conditioned H, cond ≳ 1e11): z is the last iterate, no claim
  kBadInput,             ///< NaN/Inf in data, l > u, lb > ub, or sizes above capacity
};

/// Human-readable status name (static storage).
inline const char* toString(Status s) {
  switch (s) {
    case Status::kOptimal: return "optimal";
    case Status::kInfeasible: return "infeasible";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kNumericalFailure: return "numerical_failure";
    case Status::kBadInput: return "bad_input";
  }
  return "unknown";
}

/// Per-row state of a general inequality or a bound in the final working set.
enum class ActiveSide : std::int8_t { kInactive = 0, kLower = -1, kUpper = 1, kEquality = 2 };

template <typename Scalar, int NMax, int NEqMax, int NInMax>
struct Problem {
  using Mat = Eigen::Matrix<Scalar, NMax, NMax>;
  using Vec = Eigen::Matrix<Scalar, NMax, 1>;
  int n = 0, n_eq = 0, n_in = 0;
  Mat H;                                      ///< n×n, symmetric positive definite
  Vec g;                                      ///< n
  /// Row-major: the solver reads rows (one contiguous pass per row at setup), and the WBC
  /// writes its tasks and constraints as row blocks.
  using EqMat = Eigen::Matrix<Scalar, NEqMax, NMax, (NMax > 1 ? Eigen::RowMajor : Eigen::ColMajor)>;
  using InMat = Eigen::Matrix<Scalar, NInMax, NMax, (NMax > 1 ? Eigen::RowMajor : Eigen::ColMajor)>;
  EqMat A_eq;                                 ///< n_eq×n, row-major
  Eigen::Matrix<Scalar, NEqMax, 1> b_eq;      ///< n_eq
  InMat C;                                    ///< n_in×n, row-major
  Eigen::Matrix<Scalar, NInMax, 1> l, u;      ///< n_in, ±∞ allowed
  Vec lb, ub;                                 ///< n, ±∞ allowed
};

/// How a cold solve (no warm working set) searches for the optimal working set (solver.hpp (10)).
/// The default is kOrthogonal, for its worst case: a cold solve is the long one (a warm solve
/// never searches in either form), and the J form bounds it better wherever it is long (`hard`
/// max 160 → 101 µs, `infeasible` 386 → 183) at ≤ 10 µs more on the short ones (traj cold
/// median 15.5 → 24.6 µs). The WBC controller keeps kRangeSpace (wbc/controller.hpp).
enum class ColdForm : std::uint8_t {
  kRangeSpace,  ///< GI on S = A_W H⁻¹A_Wᵀ = RᵀR, the rows' sparsity exploited
  kOrthogonal,  ///< GI in the original J = L⁻ᵀQ form: dense O(n²) streaming updates per step,
                ///< no re-orthogonalisation; faster when a cold solve takes many steps (default)
};

struct Settings {
  int max_iter = 500;              ///< run-time cap (clamped to the compile-time maximum)
  double tol_primal = 1e-9;        ///< row i is satisfied when its violation ≤ tol_primal·(1 + |b_i|)
  double tol_dual = 1e-9;          ///< optimal needs ‖Hz + g + Aᵀy‖∞ ≤ tol_dual·(1 + max_j T_j),
                                   ///< T_j the sum of |terms| of component j (solver.hpp); the
                                   ///< inequality multipliers are sign-exact (a negative one
                                   ///< leaves W). Both tolerances are raised to ≥ 64ε.
  bool warm_start = true;          ///< start from the previous call's working set
  bool set_aside_implied_rows = true;  ///< presolve (solver.hpp (9)): a row of C that another
                                   ///< row of C implies is not priced, only verified at the end
  ColdForm cold_form = ColdForm::kOrthogonal;  ///< the search of a cold solve (solver.hpp (10))
};

template <typename Scalar, int NMax, int NEqMax, int NInMax>
struct Result {
  Status status = Status::kBadInput;
  int iterations = 0;
  Scalar primal_residual = 0;   ///< max violation of equalities, rows and bounds
  Scalar dual_residual = 0;     ///< max |H z + g + A_eqᵀ y_eq + Cᵀ y_in + y_bnd|
  Scalar objective = 0;         ///< ½ zᵀHz + gᵀz
  int working_set_size = 0;     ///< rows in the final working set (equalities included)
  bool warm_started = false;    ///< the previous call's working set was used as the guess
  bool retried = false;         ///< the first attempt (warm-started, or a J-form cold search)
                                ///< did not verify; this is a cold retry's answer (the J form
                                ///< after a warm start when that is the setting, else or then
                                ///< range space; solve() makes at most three attempts)
  int attempts = 0;             ///< attempts this call made (1–3: warm, J form, range space; 0
                                ///< when setup() rejected the input)
  Eigen::Matrix<Scalar, NMax, 1> z;
  Eigen::Matrix<Scalar, NEqMax, 1> y_eq;
  Eigen::Matrix<Scalar, NInMax, 1> y_in;
  Eigen::Matrix<Scalar, NMax, 1> y_bnd;
  ActiveSide active_in[NInMax > 0 ? NInMax : 1];
  ActiveSide active_bnd[NMax];
};

}  // namespace keel::qp
