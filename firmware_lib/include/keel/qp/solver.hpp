// Keel QP solver: a dual active-set method (Goldfarb & Idnani 1983) in range-space form,
// statically sized, allocation-free, with the whole-body-control structure detected at setup.
//
//   minimize ½ zᵀHz + gᵀz  s.t.  A_eq z = b_eq,  l ≤ C z ≤ u,  lb ≤ z ≤ ub      (types.hpp)
//
// ── Why a dual active-set method ────────────────────────────────────────────────────────────
// D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Programming 27 (1983) 1–33. The method starts from the
// unconstrained minimum z₀ = −H⁻¹g, which is dual feasible, and keeps two invariants: every
// constraint of the working set W is active, and every inequality multiplier is ≥ 0. Each
// iteration picks a violated constraint p and moves along a primal-dual direction until either
// p becomes active (full step: p joins W) or a multiplier of W reaches zero (partial step: that
// constraint leaves W; p is kept and the step continues). Termination argument (GI §3): a full
// step strictly increases the dual objective, so no working set is ever visited twice after a
// full step; between two full steps there are at most |W| partial steps (each shrinks W). The
// number of working sets is finite, hence finite termination — no cycling, no anti-cycling
// rules. If the direction is purely dual (p linearly dependent on W) and no multiplier blocks,
// the dual is unbounded and the primal is infeasible: the dual direction itself is a Farkas
// certificate (returned in y, normalised so that σ(y) = −1, FORMAT.md §3.4).
// That argument is for exact arithmetic. In rounding, the fresh re-solve of W this solver does
// before it accepts an answer (drift removal, solve() loop) can undo a step: on near-twin rows in
// float it re-violated the twin, and GI cycled between two working sets to the cap. A working set
// already re-solved in this call is therefore not re-solved again (the last 8 are kept as
// digests); the incremental iterate is returned if it verifies, else numerical failure.
// A primal active-set method would need a feasible start (phase 1) and an anti-cycling rule;
// interior-point methods cannot be warm-started well. GI needs neither and suits a fixed
// per-tick budget. A hard iteration cap (run time ≤ compile time IterMax) bounds the work.
//
// ── Linear algebra (range space, "Schur complement" form; cf. DAQP, Arnström et al. 2022) ──
// With H = L Lᵀ and ζ = Lᵀz the problem becomes min ½|ζ|² + ĝᵀζ s.t. vᵢᵀζ (≤,=) bᵢ with
// vᵢ = L⁻¹aᵢ. For a working set W with V = [vᵢ], i ∈ W, the equality-constrained minimum is
//     S μ = A_W z₀ − b_W,   S = VᵀV = A_W H⁻¹ A_Wᵀ,   z = z₀ − L⁻ᵀ V μ                     (1)
// and the GI step for p is  r = S⁻¹Vᵀv_p (dual direction),  dζ = V r − v_p (primal direction,
// |dζ|² = the squared distance of v_p to span V, i.e. the next diagonal of the factor), full
// step t₁ = violation / |dζ|², partial step t₂ = min_{r_j>0} μ_j / r_j. We keep the Cholesky
// factor S = RᵀR and update it: adding p appends the column [R⁻ᵀVᵀv_p; |dζ|] (O(m²)),
// dropping j deletes a column and restores the triangle with Givens rotations (O(m²)); no
// refactorisation is ever done inside the iteration.
//
// ── Structure exploited (detected at every solve, never assumed) ────────────────────────────
// (1) H = blkdiag(H_dd, D) with D diagonal: the largest trailing block of rows with no
//     off-diagonal entry is found by a scan; only H_dd (n_d×n_d, 35×35 for the G1 WBC) is
//     factorised, D costs n square roots. For the WBC, the forces carry only 2·reg·I.
// (2) Row sparsity: every row of A_eq and C is packed (values + column indices) once per solve.
//     vᵢ = L⁻¹aᵢ is then zero before the first non-zero of aᵢ in the dense block, and inside the
//     diagonal block it has exactly the non-zeros of aᵢ. Inner products vᵢᵀv_j cost
//     O(n_d − max(first_i, first_j)) + O(min(nnz_D,i, nnz_D,j)); a friction row (2 non-zeros,
//     forces only) costs O(1) instead of O(n). Single-non-zero rows (fz limits) and the simple
//     bounds are the same object as any other row, at O(1) cost: no special case is needed.
//     In a GI step, a pair with no dense-block overlap and disjoint column ranges in the
//     diagonal block (friction rows of two different contacts) is not computed at all: its
//     product is exactly +0 (disjoint()). That is 68–70 % of the products on switch instance 36
//     and on `hard`: −3.5 % and −4.7 % instructions, bitwise the same solutions.
// (3) Equalities are never "iterations": W starts as the independent rows of A_eq, factorised
//     as one block (a left-looking Cholesky of A_eq H⁻¹ A_eqᵀ), followed by (1): a range-space
//     elimination once per solve. Dependent equality rows are detected (|dζ|² ≤ τ|v|²) and left
//     out; they stay checked like any other row, so an inconsistent one is reported infeasible.
// (4) Warm start: the previous call's working set (same sizes) is re-factorised in one pass
//     (its rows, like the equalities, transformed two at a time: two independent substitution
//     chains per pass over L, bitwise the same v),
//     (1) is solved on it directly, constraints with a negative multiplier are dropped one at a
//     time (each drop keeps the guess dual feasible), and the GI iteration continues from that
//     dual feasible point only if some constraint is still violated. Along a trajectory this is
//     usually zero or one GI step. Any guess is safe: the empty guess is the cold start.
// (5) Accuracy: GI updates (z, μ) incrementally; when no constraint is violated, (1) is solved
//     once more on the final W with one step of iterative refinement (skipped when the residual
//     is already 1e-3 of the tolerance), and the iteration goes on if that cleaner point reveals
//     a violation or a negative multiplier. When the whole call took ≤ 16 GI steps and the rows
//     of W hold to 1e-2 of the tolerance, the incremental iterate is accepted as it is
//     (finalize() verifies it against the data like any answer).
// (6) Near-dependent rows (the `hard` family's near-duplicate friction rows, unloaded contacts
//     with 5+ rows on 3 forces): the projection v_p − V S⁻¹Vᵀv_p is computed through the
//     normal-equations factor, which squares cond(V). When it cancels (|dζ|² < 10⁻²|v_p|²) it
//     is re-orthogonalised once ("twice is enough": Giraud, Langou, Rozložník, Comput. Math.
//     Appl. 50 (2005)); without this, rounding makes GI cycle on those instances.
// (7) An infeasibility certificate is verified on the original rows before it is returned
//     (see "Ill-conditioned H" below); an unverifiable one is a kNumericalFailure.
// (8) Pricing: evaluate() skips a row outside W while z has provably not moved far enough to
//     violate it (path length of z against the row's slack/‖a‖, Cauchy–Schwarz plus the
//     rounding bound of the dot product, see evaluate()): the result is bitwise the same as
//     evaluating every row. Row packing and the diagonal-block scan test bit patterns with
//     integer ORs, four entries per branch.
// (9) Presolve, implied rows (Settings::set_aside_implied_rows, on by default): two rows of C
//     with the same column pattern whose coefficients differ only on variables of known sign
//     (z_j ≥ 0 or ≤ 0 from a bound or a one-entry row of C), all differences of one sign after
//     that: then one row's value bounds the other's at every feasible z, and a row whose every
//     finite side is implied by one other row is set aside (setAsideImpliedRows(): the
//     argument, the soundness rules and the cost). It is not priced, holds a zero multiplier,
//     and is checked at the point about to be accepted and in finalize(); if it is violated
//     there beyond tolerance (its sign sources hold only to tolerance), every set-aside row is
//     priced again and GI goes on. `hard`'s near-duplicate friction rows (FORMAT.md §6): 32 of
//     109 rows set aside per instance, GI iterations 8 150 → 7 240 over the family. A problem
//     without implied rows is solved bitwise as with the presolve off (the traj, switch and
//     single families: identical solution files).
// (10) Cold search in Goldfarb & Idnani's own J form (Settings::cold_form = kOrthogonal, the
//     default since 2026-12-18; the WBC controller sets kRangeSpace). The same GI iteration
//     (entering rule, step rules, dependence test τ, certificate check, cap, best iterate) on
//     J = L⁻ᵀQ (GI 1983 §4): JᵀHJ = I, J₁ᵀN_W = R upper triangular, J₂ a basis of W's null space
//     in the metric of H. A step for c = ±a_p: d = Jᵀc (O(n²) dense, O(n·nnz) sparse),
//     dz = −J₂d₂, r = R⁻¹d₁, |dζ|² = |d₂|²; an add is one Householder reflector on J₂, whose J₂v
//     comes from dz (one pass over J₂); a drop rotates J's columns with R's rows (dropSlot), and
//     then dz needs one axpy, no new dots. These are streaming sweeps over J's columns (padded to
//     32 bytes, kLdJ), where a range-space step is latency-bound triangular solves plus the
//     re-orthogonalisation of (6); the orthogonal basis needs none. The equality block: J = L⁻ᵀ
//     (two columns of L_dd⁻¹ per forwardL2), then first the equalities with no entry in the
//     diagonal block (the contact rows), which only touch J's n_d × n_d part (jrows_, jcols_),
//     then the others. R = J₁ᵀN = Q₁ᵀV, so RᵀR = VᵀV = S: at the end R_ is already the factor
//     of (1) for the W found. J lives in V_ during the search; V_ is then refilled with
//     v = L⁻¹a (computeV2) and the call goes on exactly as after initialWorkingSet() (resolve(),
//     pricing, finalize()'s verification). An answer that does not verify (numerical failure)
//     is repeated once, cold, in the range-space form with the iterations left (Result::retried;
//     after a failed warm start the J form is the first retry and range space the second;
//     host_tests/qp/qp_regression_test.cpp: on the fuzzer's ill-conditioned cases).
//     Why the default (host_tests/qp/README.md "The J-form cold search", 2026-12-18): a cold
//     solve is the long one (a warm solve does not search), and the J form bounds it better
//     wherever it is long: cold max `hard` 160 → 101 µs, `infeasible` 386 → 183, `switch` 73 →
//     61; on short ones it costs up to 10 µs (cap 0 on `hard`: 22 µs against 14; traj cold
//     median 15.5 → 24.6 µs, max 32.6 → 37.4). Per GI step 0.85 µs against 1.4 on `hard`: the
//     crossover is near 15 steps. The controller keeps range space: its solves are warm, its
//     cold ones (17 steps at the forced-cap tick) sit at the crossover, and the committed tick
//     budgets (host_tests/timing) are for that form.
//
// ── Tried and rejected (measured; see host_tests/qp/README.md) ─────────────────────────────
// These cut iterations or per-iteration work on `hard`, but change the rounding of the GI
// path, and the path on near-dependent working sets is sensitive to it:
//  * Entering rule "largest violation/‖L⁻¹a‖" (the exact H-norm distance; the diag(H)⁻¹ proxy
//    of (Tolerances) is what a cold start uses since 2026-12-18): hard 83 → 69 iterations, but
//    on the controller's infeasible G1 QP (host_tests/wbc, f_min = 2000 N) it builds a W with
//    near-dependent rows (|dζ|²/|v|² ≈ 3e-8 at two adds) and ends on a dependent row whose dual
//    direction proves infeasibility only to 2e-6 relative (‖Σ y a‖∞ = 1.4e-8 > 1e-9·(1 + 0.0076)):
//    kNumericalFailure instead of kInfeasible. The rule of (Tolerances) below gets a clean
//    certificate there.
//  * Carrying ρ = R⁻ᵀVᵀv_p through the Givens rotations of a partial step instead of
//    recomputing it: −3.6 % instructions on hard, but hard instance 24 then cycles to the
//    iteration cap (the rotated ρ loses the accuracy that the recomputation, plus the
//    re-orthogonalisation of (6), restores).
//  * Skipping the re-orthogonalisation of (6) on a clearly partial step (t₂ < t₁/2, |dζ|² ≥
//    10⁻⁶|v_p|²): switch instance 36 (the family's slowest warm solve) 35.1 → 31.9 µs, hard
//    −104 k of 2.27 M instructions per solve, every fixture still solved; but the G1
//    controller's cold-started touch-down QP (the forced-cap tick of host_tests/timing) then
//    needs 22 GI steps instead of 18: the partial step's drift makes two rows that are exact
//    combinations of W look violated, and GI swaps them in and out (forced-cap tick +11.8 %).
//  * Keeping Vᵀv_p and the corrected ρ[0:k] after a re-orthogonalised partial step (the follow-up
//    pass then redoes only rows k…): hard instance 76 ends in kNumericalFailure.
//  * Pre-dividing the newest unknown's coefficient (as forwardRt does) in backR's 4×4 blocks:
//    hard's iteration maximum 144 → 185; in solveLt: no faster.
//  * A crash start for cold solves (every row violated at the equality-constrained minimum added
//    at once, signs repaired, then GI): hard's median −25 % at best, but its maximum rises (280 →
//    303…408 µs) and three rounds return two hard instances wrong (3e-3). With hard's own final W
//    as the guess a solve takes 21 µs median: the cost is GI's search for W, not the algebra.
//
// ── Semidefinite H ──────────────────────────────────────────────────────────────────────────
// H must be positive definite. A Cholesky pivot (or diagonal entry of D) ≤ 100·ε·max_i H_ii
// returns Status::kNumericalFailure before any iteration (kBadInput instead when the other data
// break the contract: they are still validated, fuzzer finding); no regularisation is added silently
// (the controller owns its regularisation task, so the problem stays the one it asked for).
// Only the lower triangle of H is read, for the checks, the factorisation and H z (H is assumed
// symmetric; the upper triangle is never touched, so it is not checked for NaN either).
//
// ── Ill-conditioned H: what each status promises ───────────────────────────────────────────
// The range-space method works with z₀ = −H⁻¹g and H⁻¹A_Wᵀ: with cond(H) ≳ 1e11 (or a large
// ‖z₀‖ against ‖z‖) the rounding of these can exceed the tolerances, so an iterate that the
// iteration accepts may violate a row of W, or the stationarity, by far more than tol_primal;
// and a dual direction computed on a near-dependent W can "prove" infeasibility of a feasible
// problem at rounding level. Found by the libFuzzer QP target (host_tests/fuzz, cond(H) up to
// n·1e12 and beyond); the cases are in host_tests/qp/regressions/. The solver therefore checks
// the status it returns against the caller's data (H, g, rows, bounds as given), and promises:
//  * kOptimal ⇒ every row (equalities, general rows, bounds; the rows of W included) holds to
//    tol_primal·(1 + |b_i|), every row of W (the only rows with a multiplier ≠ 0) is active to
//    that tolerance, |a_iᵀz − b_i| ≤ tol_primal·(1 + |b_i|) (complementarity), the stationarity
//    residual r = Hz + g + A_eqᵀy_eq + Cᵀy_in + y_bnd satisfies ‖r‖∞ ≤ tol_dual·(1 + max_j T_j), T_j = |g_j| + Σ_k|H_jk z_k| + Σ_i|a_ij y_i| (the
//    scaling of host_tests/qp/kkt_check.hpp), and the multipliers have the right signs. Rows
//    outside W were checked by the pricing at the same z; finalize() checks the rows of W and r
//    (computed in working precision: its rounding is ≤ (n + m)ε·T_j, far below tol_dual).
//  * kInfeasible ⇒ y (σ(y) = −1) proves that no z with ‖z‖₁ ≤ Z = 10³(1 + ‖z_k‖₁) (z_k the
//    iterate at which infeasibility was detected, returned in z) satisfies every row even
//    relaxed by its tolerance t_i = tol_primal·(1 + |b_i|): the solver accepts the certificate
//    only when −σ(y) > 2(Σ|y_i|t_i + Z‖Σ y_i a_i‖∞), with the rounding of σ and of Σ y_i a_i
//    bounded explicitly (giStep). This is a statement about the data, not about the iterate,
//    and it is checkable: host_tests/qp/kkt_check.hpp checkCertificate().
//  * Otherwise kNumericalFailure (never optimal with a violated row, never infeasible with an
//    unverified certificate); z and the multipliers are then the last iterate, nothing claimed,
//    and the warm-start memory is dropped. A warm-started call that ends so is repeated once
//    from the cold start (the equalities only) with the iteration budget left, because a
//    guessed working set can be ill-conditioned where GI's own path is not (hard instance 71
//    warm-started from instance 70: the guess gave z off by 0.14 at scaled KKT 2.4e-5, the
//    retry solves it to 5e-8). Worst case: the retry repeats the fixed per-call work once (the
//    equality block of W, resolve, finalize: ≈ 0.14 M instructions for the G1 WBC, from the
//    breakdown in host_tests/qp/README.md); the GI iterations of both attempts share one cap.
// Cost of the checks (callgrind, host_tests/qp/README.md): the rows of W are evaluated anyway
// for primal_residual; stationarity is first tested against T'_j = |g_j| + |(Hz)_j| + |(Aᵀy)_j|
// ≤ T_j (O(n)), and the term-by-term T_j (one pass over the lower triangle of H_dd and the
// non-zeros of W) is summed only when that fails: +0.9…1.1 k instructions per solve (+0.4 % on
// warm traj A). Outputs on ../shared/qp: bitwise the same solution files on traj A/B, switch,
// single, hard and infeasible (cold and warm) except hard warm-started tick after tick (a mode
// the hard family is not meant for): instance 71 was "optimal" there with |z − z_ref| = 0.14 and
// is now solved by the cold retry, so 72…99 start from other working sets (all optimal, max
// |z − z_ref| 7.2e-7).
//
// ── Tolerances (Settings) ───────────────────────────────────────────────────────────────────
// A row i is violated when its violation exceeds tol_primal·(1 + |b_i|), b_i the bound on the
// violated side. Among violated rows the one with the largest violation / ‖a_i‖₂ (distance to
// the hyperplane) enters; on a cold start (no warm working set: the attempt that starts from the
// equalities alone) the largest violation / ‖a_i‖_D, ‖a‖_D² = Σ_j a_j²/H_jj, the distance in the
// metric of diag(H)⁻¹, a Jacobi proxy of the H⁻¹-norm ‖L⁻¹a_i‖ (exact on the diagonal block).
// On the WBC's QPs the force block of H is ~1e-8·I and the v̇ block O(1)–O(100), so the
// Euclidean rule ranks a friction row like a torque row, the H-metric one by how far its
// correction moves the optimum. Measured 2026-12-18 on `hard` (cold): GI iterations 72.4 → 63.0
// mean, 118 → 90 max, time −10…−13 %; infeasible family 115.1 → 107.5 mean, 220 → 186 max;
// every certificate and every controller test unchanged (host_tests/qp/README.md "Cold-start
// pricing"). Each row's ‖a‖_D is computed from the packed row when it is first found violated
// (pricingInvNorm()). Warm solves keep the Euclidean rule: their answers are byte-identical to
// before, and the norms would only add cost there (the controller's warm ticks need the same
// iterations either way). p is linearly dependent on W when |dζ|² ≤ τ|v_p|², i.e. when its
// residual after projection on span V is below √τ of its length, τ = max(2⁻⁴⁰, (2¹³ε)²): for
// double 2⁻⁴⁰ = 4096ε (relative residual 2⁻²⁰ ≈ 1e-6); for float the rounding floor
// (2¹³ε)² = 2⁻²⁰ (relative residual 2¹³ε ≈ 1e-3; ε·κ(L) of the transformed rows stays below that
// for κ(L) up to ~8e3). The former float value 4096ε = 4.9e-4 (relative residual 2.2e-2) declared
// TRON1's base-rotation dynamics row (the moment about the line through the two point feet,
// which no contact force produces: |dζ|²/|v|² = 8.9e-5 after the rows before it, in double and in
// float alike) dependent, and every TRON1 tick failed.
// An inequality multiplier in [−ε·max|μ|, 0) after a re-solve of (1) is zero to working
// precision: it is set to 0 instead of being dropped (negativeMultiplier()).
// For float, tolerances below 64·ε are raised to 64·ε.
//
// ── Iteration cap ───────────────────────────────────────────────────────────────────────────
// One iteration = one GI step (full or partial) or one multiplier-sign repair drop; the count
// never exceeds the cap: a sign repair that reaches the cap drops every inequality of W at once
// (uncounted), which leaves GI's dual feasible starting point. When the cap
// is hit the result is the best iterate seen at the top of the GI loop, by the criterion
// "smallest maximum distance max_i violation_i/‖a_i‖₂ to a violated half-space" over the
// priced rows (a row set aside as implied (9) counts only in primal_residual). Every such
// iterate has all (independent) equalities in W, so it satisfies A_eq z = b_eq; its stationarity
// holds with the returned multipliers, which are sign-correct; primal_residual says how far it
// is from feasible.
//
// ── Cost, memory ────────────────────────────────────────────────────────────────────────────
// No heap, no exceptions, no recursion, no virtual calls. Every loop is bounded by a capacity.
// The object holds all workspace (about 8·(3·NMax² + (NEqMax+NInMax+1)·NMax) bytes for double,
// 156.6 kB for <double, 59, 18, 69>, 1.0 kB more than before (10)): keep it in static storage,
// not on the stack. solve() itself uses at most 1208 bytes of stack on x86-64 with AVX2 (GCC 12 -O3 -mavx2, the default on
// an AVX2 build machine; -fstack-usage, largest frame of each function over the instantiations;
// deepest chain solve 464 → giStep 296 → accumulateV 384 → axpy4 64, counted as if axpy4 were
// not inlined; the J-form search's deepest, solve → orthogonalSearch 192 → orthStep 296 →
// dropSlot 160, is 1112), 1072 bytes without AVX2 before (10) was added (416 → 272 → 336 → 48;
// not measured again); see host_tests/qp/README.md "Stack".
// Cost per call (G1 WBC, 59 variables): one 35×35 Cholesky, one pass over the rows, the block
// factorisation of the equalities and the warm working set, then O(m² + nnz) per GI step.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "keel/qp/kernels.hpp"
#include "keel/qp/types.hpp"

namespace keel::qp {

/// Dual active-set QP solver with capacities NMax (variables), NEqMax (equalities), NInMax
/// (general inequalities); IterMax is the compile-time iteration cap.
template <typename Scalar, int NMax, int NEqMax, int NInMax, int IterMax = 4 * (NMax + NInMax)>
class Solver {
  static_assert(NMax > 0 && NEqMax >= 0 && NInMax >= 0, "capacities");
  static_assert(NEqMax + NInMax + NMax < 32767 && NMax < 32767, "indices are stored as int16");

 public:
  using ProblemType = Problem<Scalar, NMax, NEqMax, NInMax>;
  using ResultType = Result<Scalar, NMax, NEqMax, NInMax>;
  static constexpr int kMaxIterations = IterMax;
  static constexpr int kMaxConstraints = NEqMax + NInMax + NMax;

  /// Solves qp. Fills every field of res (status, iterations, residuals, z, multipliers, active
  /// sets). With settings.warm_start, starts from the working set of the previous call on this
  /// object (when n, n_eq, n_in are unchanged). Deterministic: same inputs and same previous
  /// state give bitwise the same result.
  Status solve(const ProblemType& qp, const Settings& settings, ResultType& res);

  /// Forgets the stored working set: the next solve is a cold start.
  void resetWarmStart() { warm_valid_ = false; }

  /// Size n_d of the dense leading block of H detected by the last solve (H = blkdiag(H_dd, D)).
  int denseBlockSize() const { return nd_; }

  /// Rows of C that the last solve set aside as implied by another row (solver.hpp (9)); 0 when
  /// there were none, when Settings::set_aside_implied_rows is off, or after the fallback
  /// (an implied row found violated at the end) priced them again.
  int impliedRows() const { return nimpl_; }

 private:
  static constexpr int kK = kMaxConstraints;
  static constexpr int kPool = (NEqMax + NInMax) * NMax + NMax;
  static constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  static constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
  static constexpr int kNoColumn = 32767;  // "no column" for an empty column range
  // J's leading dimension in the J-form search (10): NMax rounded up to 32 bytes, so that its
  // column sweeps are whole aligned vectors.
  static constexpr int kLanes = int(32 / sizeof(Scalar));
  static constexpr int roundUpToLanes(int x) { return (x + kLanes - 1) / kLanes * kLanes; }
  static constexpr int kLdJ = roundUpToLanes(NMax);

  // ---- setup ----
  Status setup(const ProblemType& qp);
  Status packRows(const ProblemType& qp);
  Status notPositiveDefinite(const ProblemType& qp);
  bool packBlock(const Scalar* M, int ld, int rows, int id0);
  static int appendNonZeros(const Scalar* __restrict row, int j0, int j1, Scalar* __restrict val,
                            std::int16_t* __restrict idx, int cnt);
  // ---- linear algebra on the transformed rows v = L⁻¹a ----
  void forwardL(Scalar* x, int first) const;            // x ← L_dd⁻¹x on [first, n_d)
  void computeV(int id, Scalar sg, Scalar* out) const;
  void computeV2(int ia, Scalar sa, Scalar* a, int ib, Scalar sb, Scalar* b) const;  // two at once
  void scatterRow(int id, Scalar sg, Scalar* out) const;       // out = sg·a_id (dense, zeros elsewhere)
  void scaleDiagonalBlock(int id, Scalar* out) const;          // out_i /= √D_i on a_id's non-zeros
  void forwardL2(Scalar* xa, int fa, Scalar* xb, int fb) const;                      // two at once
  Scalar dotV(int s, const Scalar* vp, int idp) const;
  /// True when v_aᵀv_p is exactly +0 without computing it, for a row p with an entry in the
  /// dense block iff pdense and its diagonal-block columns in [pf, pl] (pf > pl if none): one of
  /// the two rows has no entry in the dense block (v is zero there for it) and their
  /// diagonal-block columns lie in disjoint ranges. v = L⁻¹a is zero outside a's own non-zeros
  /// in the diagonal block, so every product dotV would form is ±0 and its sum +0: skipping the
  /// call is bitwise the same (for finite v; a row whose v overflows makes |v|² non-finite and
  /// the step fails either way).
  bool disjoint(int a, bool pdense, int pf, int pl) const {
    if (pdense && first_[a] < nd_) return false;
    if (nnz_[a] == nnzd_[a]) return true;
    const int af = idx_[off_[a] + nnzd_[a]], al = idx_[off_[a] + nnz_[a] - 1];
    return al < pf || pl < af;
  }
  Scalar dotVDense(int s, const Scalar* x) const;
  void axpyV(Scalar* dst, Scalar alpha, int s) const;
  void accumulateV(Scalar* dst, const Scalar* coef, Scalar sign) const;  // dst += sign·V coef
  static void axpy4(Scalar* __restrict dst, const Scalar* c, const Scalar* const* v, int lo, int hi);
  void solveLt(const Scalar* w, Scalar* x) const;        // x = L⁻ᵀ w
  void solveS(const Scalar* e, Scalar* x);               // x = S⁻¹ e = R⁻¹R⁻ᵀe
  void forwardRt(const Scalar* u, Scalar* x, int first = 0) const;  // x = R⁻ᵀ u (x[0:first] given)
  void backR(Scalar* x) const;                           // x ← R⁻¹ x
  // ---- working set ----
  bool addInitial(int id, Scalar sg, bool eq);           // v = L⁻¹a_id already in column phys_[m_]
  void initialWorkingSet(bool warm);
  void appendSlot(int id, Scalar sg, bool eq, Scalar mu, Scalar diag);
  void dropSlot(int k, bool orth = false);  // orth: also rotate J (in V_) and d (in vp_), (10)
  Scalar signedRhs(int id, Scalar sg) const { return sg > 0 ? hi_[id] : -lo_[id]; }
  Scalar rowDot(int id, const Scalar* x) const {
    // rows with ≥ n/2 non-zeros: a contiguous dot on the caller's row-major row (no gather)
    return dense_[id] ? detail::dot(dense_[id], x, n_)
                      : detail::sparseDot(val_ + off_[id], idx_ + off_[id], nnz_[id], x);
  }
  /// Σ_j |a_ij|·|x_j| (the rounding bound of rowDot: |fl(a_iᵀx) − a_iᵀx| ≤ γ_n Σ_j |a_ij||x_j|).
  Scalar rowAbsDot(int id, const Scalar* x) const {
    Scalar s = 0;
    if (dense_[id]) {
      for (int k = 0; k < n_; ++k) s += std::fabs(dense_[id][k] * x[k]);
    } else {
      const Scalar* v = val_ + off_[id];
      const std::int16_t* ix = idx_ + off_[id];
      for (int k = 0; k < nnz_[id]; ++k) s += std::fabs(v[k] * x[ix[k]]);
    }
    return s;
  }
  void zFromW();
  void resolve();                                        // (1) + refinement + sign repair
  void dropSign(int k);                                  // sign-repair drop, never past the cap
  int negativeMultiplier();                              // sign repair: the slot to drop, or −1
  void setAsideImpliedRows(const ProblemType& qp);      // presolve (9), after packRows()
  Scalar evaluate(int& p, Scalar& psg, Scalar& pviol, bool implied_only = false);
  Scalar pricingInvNorm(int id);
  void saveBest(Scalar worst);
  bool workingSetClean() const;
  std::uint64_t workingSetSignature() const;             // digest of W (skips a repeated re-solve)
  void projectBestOntoEqualities();
  enum class Step : std::uint8_t { kDone, kInfeasible, kCap, kNumerical };
  Step giStep(int p, Scalar sg, Scalar viol, ResultType& res);
  int ratioTest(int m, Scalar& t2) const;  // the blocking slot of a partial step (or −1), t₂
  /// The dual direction r_ (m slots) proves p infeasible: build y, verify it on the rows.
  Step certify(int p, Scalar sg, int m, ResultType& res);
  // ---- cold search in the J = L⁻ᵀQ form (10); J lives in V_, R in R_ ----
  Step orthogonalSearch(ResultType& res);
  Step orthStep(int p, Scalar sg, Scalar viol, ResultType& res);
  void orthDots(int id, Scalar sg, Scalar* d);         // d = Jᵀ(sg·a_id), n
  void orthDirection(const Scalar* d, int q);           // dz_ = −J[:, q:n) d[q:n)
  void orthAppend(int id, Scalar sg, bool eq, Scalar mu, Scalar d2);
  void orthMove(Scalar t);                              // z += t·dz_, path length included
  int padded() const { return roundUpToLanes(n_); }  // ≤ kLdJ
  // The part of J that the J-form sweeps touch: rows [0, jrows_), columns [·, jcols_). While
  // only rows without a diagonal-block entry have been added (the first phase of the equality
  // block, orthogonalSearch()), J's columns of the diagonal block are still 1/√D_j·e_j and the
  // others are zero below row n_d: padded(n_d) rows and n_d columns. Otherwise padded(), n_.
  int jrows_ = 0, jcols_ = 0;
  bool finalize(const ProblemType& qp, const Scalar* z, int m, const std::int16_t* id, const Scalar* sg,
                const Scalar* mu, Scalar known_viol, ResultType& res);
  void clearResult(ResultType& res) const;

  // sizes
  // checked_[0, nchecked_): the rows evaluate() prices; checked_[nchecked_, nchecked_ + nimpl_):
  // the rows set aside as implied (9), evaluated only when no priced row is violated.
  int n_ = 0, neq_ = 0, nin_ = 0, nd_ = 0, nk_ = 0, nchecked_ = 0, nimpl_ = 0;
  bool implied_on_ = true;
  int iter_ = 0, cap_ = 0;
  Scalar tolp_ = 0, told_ = 0, tau_ = 0, last_viol_ = 0;
  // H = blkdiag(L_d L_dᵀ, D): L_ column-major (ld NMax), Linv_[k] = 1/L_kk (k < n_d), 1/√D_k.
  Scalar L_[NMax * NMax];
  Scalar Linv_[NMax];
  // dz_ and t1_ have kLdJ entries: the J-form search sweeps whole padded columns of J, whose
  // padding rows stay exactly 0.
  alignas(32) Scalar dz_[kLdJ];
  alignas(32) Scalar t1_[kLdJ];
  alignas(32) Scalar ap_[kLdJ];  // a dense row, zero-padded (orthDots)
  Scalar z0_[NMax], z_[NMax], w_[NMax], vp_[NMax], u_[NMax], r_[NMax], e_[NMax],
      t2_[NMax];
  // packed rows: id = i (A_eq row i), n_eq + i (C row i), n_eq + n_in + j (bound on z_j)
  Scalar val_[kPool];
  std::int16_t idx_[kPool];
  int off_[kK];
  const Scalar* dense_[kK];  // the caller's row (valid during solve()) when it is dense, else null
  std::int16_t nnz_[kK], nnzd_[kK], first_[kK], inW_[kK], checked_[kK];
  Scalar lo_[kK], hi_[kK], nrm_[kK], inrm_[kK];
  Scalar hinv_[kK];    // 1/‖a_i‖ in the metric diag(H)⁻¹, 0 = not computed yet (pricingInvNorm())
  Scalar dinv_[NMax];  // 1/H_jj, set with hprice_ (solve())
  bool hprice_ = false;  // this attempt is cold: price in the metric diag(H)⁻¹ (Tolerances)
  // presolve (9): sign of z_j known from a bound or a one-entry row (+1: z_j ≥ 0, −1: z_j ≤ 0,
  // 0: unknown); per row of C: 0 kept, 1 set aside, 2 kept because it implies a set-aside row;
  // a hash table of the rows' column patterns (chained through pnext_).
  static constexpr int kInCap = NInMax > 0 ? NInMax : 1;
  static constexpr int pow2AtLeast(int x) {
    int p = 1;
    while (p < x) p <<= 1;
    return p;
  }
  static constexpr int kPatternTable = pow2AtLeast(2 * kInCap);
  std::int8_t colsgn_[NMax], rstate_[kInCap];
  std::int16_t phead_[kPatternTable], pnext_[kInCap];
  // evaluate(): z_ has moved a path length zpath_ (2-norm) in this solve; row i provably holds
  // while zpath_ < skip_[i].
  Scalar skip_[kK];
  Scalar zpath_ = 0;
  // working set: slot s < m_ holds constraint sid_[s] on side ssg_[s] (+1 upper, −1 lower),
  // multiplier mu_[s] ≥ 0 (any sign for equalities), v in V_ column phys_[s]; S = RᵀR.
  int m_ = 0;
  std::int16_t sid_[NMax], phys_[NMax];
  Scalar ssg_[NMax], mu_[NMax];
  bool seq_[NMax];
  // V_ also holds J during a J-form search (10), column j at V_ + j·kLdJ.
  alignas(32) Scalar V_[NMax * kLdJ];
  Scalar R_[NMax * NMax];
  // best iterate (iteration cap)
  int bm_ = 0;
  Scalar bworst_ = 0;
  std::int16_t bid_[NMax];
  Scalar bsg_[NMax], bmu_[NMax], bz_[NMax];
  // warm start memory
  bool warm_valid_ = false;
  int wn_ = 0, wneq_ = 0, wnin_ = 0, wm_ = 0;
  std::int16_t wid_[NMax];
  Scalar wsg_[NMax];
};

}  // namespace keel::qp

#include "keel/qp/solver_impl.hpp"

namespace keel::qp {
// Compiled once in firmware_lib/src/qp/solver_instances.cpp with the firmware flags.
extern template class Solver<double, 59, 18, 69>;
extern template class Solver<double, 59, 18, 109>;
extern template class Solver<double, 67, 18, 29>;
extern template class Solver<double, 67, 18, 109>;
extern template class Solver<float, 59, 18, 69>;
}  // namespace keel::qp
