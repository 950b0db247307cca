// Hierarchical (lexicographic) QP with slacks (Kanoun, Lamiraux & Wieber 2011; C. D. Bellicoso,
// C. Gehring, J. Hwangbo, P. Fankhauser, M. Hutter, "Perception-less terrain adaptation through
// whole body control and hierarchical optimization", Humanoids 2016, §III; A. Herzog, N. Rotella,
// S. Mason, F. Grimminger, S. Schaal, L. Righetti, "Momentum control with hierarchical inverse
// dynamics on a torque-controlled humanoid", Auton. Robots 40(3), 2016, §3).
//
// Variables x (NX). Level k holds equality tasks A_k x − b_k = v (weighted rows, √w scaling) and
// inequality tasks l_k ≤ C_k x + w ≤ u_k with slacks w. Level k is solved in the null space of
// the equality tasks of levels < k, x = x*_{k−1} + Z_{k−1} u, keeping the inequalities of levels
// < k with their optimal slacks w*_i fixed:
//
//   min_{u, w}  ½‖Ā u − b̄‖² + ½‖w‖² + ½ε_k‖u‖²
//   s.t.        l_i − w*_i ≤ C_i (x* + Z u) ≤ u_i − w*_i     (levels i < k)
//               l_k ≤ C_k (x* + Z u) + w ≤ u_k,              Ā = W½ A_k Z,  b̄ = W½ (b_k − A_k x*)
//
// then x* ← x* + Z u and Z ← Z·null(Ā). ε_k = epsilon·(1 + max diag ĀᵀĀ) keeps the level QP
// strictly convex for Keel's solver (which needs H ≻ 0, qp/solver.hpp); it biases a level's
// optimum by O(ε) and never touches higher levels (their equalities are fixed by the null space,
// their inequalities by the constraints). A level with no inequality of its own and none above
// (the first) is solved exactly, without ε: u = Ā⁺ b̄ (minimum-norm least squares).
//
// Slacks and ε. In a slack level the ε term trades against ½‖w‖²: where satisfying a row exactly
// needs a step u, the optimum leaves w ≈ ε·(…u…) ≠ 0 (measured on the G1: 5e-7 N on the force
// bounds of detached contact points), and fixing that w* would let every lower level violate the
// row by it. So a slack level whose slacks are all within slack_tolerance is declared feasible and
// its w* is set to 0: the lower levels (all QPs once an inequality level exists) then hold its
// rows exactly, which is feasible since the level is feasible up to the O(ε) bias. A level with a
// larger slack (truly infeasible rows) keeps its w*, as in Bellicoso et al.
//
// Null-space basis without allocation: Āᵀ Π = Q R by a column-pivoting Householder QR of the
// nz × m block in use (col_piv_qr.hpp; Golub & Van Loan, Matrix Computations, 4th ed., §5.4.1),
// rank r from |R_ii| > threshold·max|R_kk|;
// null(Ā) = Q[:, r:nz]. Z·Q is formed by applying the r..nz Householder reflectors to Z from the
// right (never forming Q), Q y by applying them to y from the left. The minimum-norm solution:
// with y = (Qᵀu)[0:r], Ā u = Π [R11 R12]ᵀ y, so y solves (R11 R11ᵀ + R12 R12ᵀ) y = [R11 R12] Πᵀ b̄
// (= R11⁻ᵀ Πᵀb̄ when Ā has full row rank) and u = Q [y; 0].
//
// Capacities: NX variables, NLevels levels, NRowsMax equality rows in all, NLevelRowsMax per level,
// NInMax inequality rows in all, NSlackMax inequality rows in one level. Every level QP uses the
// caller's solver with its iteration cap. (Eigen refuses fixed-size objects above 128 kB, which
// bounds NX + NSlackMax to 128 for double: the Hessian of a slack level.)
// Memory: one slack-level QP (NX + NSlackMax variables) and NLevels task-level QPs (NX variables,
// each with its own solver so that warm starts carry from tick to tick).
#pragma once

#include <Eigen/Core>
#include <keel/qp/types.hpp>

#include "keel/wbc/common.hpp"
#include "keel/wbc/formulations/col_piv_qr.hpp"

namespace keel::wbc {

template <typename S, int NX, int NLevels, int NRowsMax, int NLevelRowsMax, int NInMax, int NSlackMax,
          template <typename, int, int, int> class SolverT>
class HierarchicalQp {
 public:
  static constexpr int kNs = NX + NSlackMax;  ///< variables of a level with slacks
  using VecX = Eigen::Matrix<S, NX, 1>;
  using MatX = Eigen::Matrix<S, NX, NX>;
  using TaskProblem = keel::qp::Problem<S, NX, 0, NInMax>;
  using TaskResult = keel::qp::Result<S, NX, 0, NInMax>;
  using SlackProblem = keel::qp::Problem<S, kNs, 0, NInMax>;
  using SlackResult = keel::qp::Result<S, kNs, 0, NInMax>;
  using TaskSolver = SolverT<S, NX, 0, NInMax>;
  using SlackSolver = SolverT<S, kNs, 0, NInMax>;

  // --- parameters ---
  S epsilon = S(1e-8);         ///< relative regularisation of the level QPs
  S rank_threshold = S(1e-9);  ///< relative pivot threshold of the null-space QR
  /// A slack level whose slacks are all within this [row units] is feasible: its slacks are set to
  /// zero, so the lower levels hold its rows exactly (see "Slacks and ε" above).
  S slack_tolerance = S(1e-6);
  int record_level = -1;       ///< copy this (task) level's QP and result for inspection

  // --- rows (set between begin() and solve()) ---
  Eigen::Matrix<S, NRowsMax, NX, Eigen::RowMajor> A;  ///< equality task rows
  Eigen::Matrix<S, NRowsMax, 1> b, w;                 ///< targets, weights (w > 0)
  int eq_level[NRowsMax] = {};
  int n_eq = 0;
  Eigen::Matrix<S, NInMax, NX, Eigen::RowMajor> C;    ///< inequality rows
  Eigen::Matrix<S, NInMax, 1> l, u;
  int in_level[NInMax] = {};
  int n_in = 0;

  // --- results ---
  VecX x;                         ///< solution
  MatX Z;                         ///< null-space basis of all equality tasks (first nz columns)
  int nz = NX;
  Eigen::Matrix<S, NInMax, 1> slack;  ///< w* of every inequality row
  S level_residual[NLevels] = {};     ///< ‖W½(A_k x − b_k)‖ of each level [task units]
  int level_rank[NLevels] = {};       ///< rank removed by each level
  int level_iterations[NLevels] = {};
  keel::qp::Status level_status[NLevels] = {};
  bool level_qp[NLevels] = {};        ///< level solved by a QP (false: exact least squares / empty)
  TaskProblem recorded_problem;       ///< the QP of record_level (if it was a task-level QP)
  TaskResult recorded_result;
  int recorded_nz = 0;                ///< nz at that level
  MatX recorded_Z;                    ///< Z at that level (first recorded_nz columns)
  VecX recorded_x;                    ///< x* before that level

  void begin() {
    n_eq = 0;
    n_in = 0;
  }
  /// Append one equality row a (1×NX) x = target with weight > 0 at `level`. False on overflow.
  template <class Row>
  bool addEqualityRow(int level, const Row& a, S target, S weight) {
    if (n_eq >= NRowsMax || level < 0 || level >= NLevels) return false;
    A.row(n_eq) = a;
    b[n_eq] = target;
    w[n_eq] = weight;
    eq_level[n_eq++] = level;
    return true;
  }
  template <class Row>
  bool addInequalityRow(int level, const Row& c, S lower, S upper) {
    if (n_in >= NInMax || level < 0 || level >= NLevels) return false;
    C.row(n_in) = c;
    l[n_in] = lower;
    u[n_in] = upper;
    in_level[n_in++] = level;
    return true;
  }

  /// Solves all levels in order. kOptimal when every level QP was optimal; otherwise the status of
  /// the first level that failed (x then holds the levels before it). iterations: their sum.
  keel::qp::Status solve(const keel::qp::Settings& settings, int& iterations) {
    iterations = 0;
    x.setZero();
    Z.setIdentity();
    nz = NX;
    refreshZt();
    slack.setZero();
    bool ineq_above = false;
    for (int k = 0; k < NLevels; ++k) {
      level_residual[k] = S(0);
      level_rank[k] = 0;
      level_iterations[k] = 0;
      level_status[k] = keel::qp::Status::kOptimal;
      level_qp[k] = false;
    }
    for (int k = 0; k < NLevels; ++k) {
      const int m = gatherLevel(k);
      int own = 0;
      for (int i = 0; i < n_in; ++i) own += in_level[i] == k ? 1 : 0;
      if (m == 0 && own == 0) continue;
      if (m > NLevelRowsMax || own > NSlackMax) return level_status[k] = keel::qp::Status::kBadInput;
      factorLevel(m);
      VecX du = VecX::Zero();
      if (!ineq_above && own == 0) {
        minNormSolve(m, du);
      } else if (nz + own > 0) {
        level_qp[k] = true;
        const keel::qp::Status st = own > 0 ? solveSlackLevel(k, m, settings, du) : solveTaskLevel(k, m, settings, du);
        level_status[k] = st;
        iterations += level_iterations[k];
        if (st != keel::qp::Status::kOptimal) return st;
      }
      // x ← x + Z u
      for (int i = 0; i < NX; ++i) {
        S s = S(0);
        for (int j = 0; j < nz; ++j) s += Zt_(i, j) * du[j];  // = Z(i, j), contiguous
        x[i] += s;
      }
      // residual of this level
      S r2 = S(0);
      for (int i = 0; i < m; ++i) {
        const int row = rows_[i];
        const S e = std::sqrt(w[row]) * ((A.row(row) * x).value() - b[row]);
        r2 += e * e;
      }
      level_residual[k] = std::sqrt(r2);
      // Z ← Z·null(Ā)
      if (m > 0 && nz > 0) {
        level_rank[k] = rank_;
        shrinkNullSpace();
      }
      if (own > 0) ineq_above = true;
    }
    return keel::qp::Status::kOptimal;
  }

 private:
  /// Sparse row × Z. The task and inequality rows are mostly zeros (a friction-pyramid row has 3
  /// non-zeros of NX = 59, a joint-limit or posture row 1), and forming C Z and A Z densely,
  /// Σ_c C_ic Z_cj over all NX columns for every row and null-space column, was a third of the
  /// hierarchical QP's instructions (G1 stand, callgrind). gatherNonZeros keeps the row's
  /// non-zero entries in column order; sparseDot sums exactly the dense sum's non-zero terms in
  /// the dense order, so the result is bitwise the dense one: the skipped terms are (±0)·Z_cj = ±0
  /// (Z is finite: an orthonormal basis), the sum starts at +0 and is never −0 (in round to
  /// nearest, a sum is −0 only when both operands are), and s + (±0) = s for s ≠ −0.
  template <class Row>
  int gatherNonZeros(const Row& r) {
    int nnz = 0;
    for (int c = 0; c < NX; ++c)
      if (r[c] != S(0)) {
        nz_val_[nnz] = r[c];
        nz_col_[nnz++] = c;
      }
    return nnz;
  }
  /// out[j] = Σ_t val_t Z(c_t, j) for j < nz, t in column order (the gathered row times Z), each
  /// sum starting at +0: per element the same operations in the same order as one sparse dot per
  /// column, so bitwise the same; as one axpy per non-zero over a row of Zt_ (Z row-major) the
  /// compiler can run the elementwise loop in SIMD lanes without reordering anything.
  void rowTimesZ(int nnz, S* out) const {
    for (int j = 0; j < nz; ++j) out[j] = S(0);
    for (int t = 0; t < nnz; ++t) {
      const S a = nz_val_[t];
      const S* __restrict zr = Zt_.data() + nz_col_[t] * NX;
      for (int j = 0; j < nz; ++j) out[j] += a * zr[j];
    }
  }
  /// Zt_ ← Z (the first nz columns), after every change of Z.
  void refreshZt() {
    for (int i = 0; i < NX; ++i)
      for (int j = 0; j < nz; ++j) Zt_(i, j) = Z(i, j);
  }

  /// Ā (m×nz) into Ab_ and b̄ into bb_ for the rows of level k; returns m.
  int gatherLevel(int k) {
    int m = 0;
    for (int i = 0; i < n_eq && m < NLevelRowsMax + 1; ++i)
      if (eq_level[i] == k) {
        if (m < NLevelRowsMax) rows_[m] = i;
        ++m;
      }
    if (m > NLevelRowsMax) return m;
    for (int i = 0; i < m; ++i) {
      const int row = rows_[i];
      const S sw = std::sqrt(w[row]);
      const int nnz = gatherNonZeros(A.row(row));  // rowTimesZ: bitwise the dense sum
      S az[NX];
      rowTimesZ(nnz, az);
      for (int j = 0; j < nz; ++j) Ab_(i, j) = sw * az[j];
      bb_[i] = sw * (b[row] - (A.row(row) * x).value());
    }
    return m;
  }
  /// QR with column pivoting of Āᵀ (nz×m; only that block is factored).
  void factorLevel(int m) {
    auto& AbT = qr_.input();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < nz; ++j) AbT(j, i) = Ab_(i, j);
    qr_.factor(nz, m, rank_threshold);
    rank_ = m > 0 ? qr_.rank() : 0;
    if (rank_ > nz) rank_ = nz;
  }
  /// Householder reflector k of the QR (acts on coordinates k..nz−1): y ← H_k y. A reflector
  /// with τ = 0 is the identity and is skipped.
  template <class Vec>
  void applyReflector(int k, Vec& y) const {
    const int len = nz - k;
    if (len <= 1) return;
    const S tau = qr_.tau(k);
    if (tau == S(0)) return;
    S s = y[k];
    for (int i = 1; i < len; ++i) s += qr_.at(k + i, k) * y[k + i];
    s *= tau;
    y[k] -= s;
    for (int i = 1; i < len; ++i) y[k + i] -= s * qr_.at(k + i, k);
  }
  /// min(nz, m): the reflectors of the factorisation (Q = H_0 … H_{steps−1}).
  int numReflectors() const { return qr_.steps(); }
  /// du = Ā⁺ b̄ (minimum-norm least squares).
  void minNormSolve(int m, VecX& du) {
    du.setZero();
    const int r = rank_;
    if (r == 0) return;
    // Πᵀ b̄ : row i of Āᵀ's column permutation
    Eigen::Matrix<S, NLevelRowsMax, 1> pb;
    for (int i = 0; i < m; ++i) pb[i] = bb_[qr_.perm(i)];
    // G y = h with G = R11 R11ᵀ + R12 R12ᵀ (r×r), h = [R11 R12] Πᵀ b̄ ; R = upper part of QR
    Eigen::Matrix<S, NX, NX> G;  // only the leading r×r block is written and read
    VecX h;
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j <= i; ++j) {
        S s = S(0);
        for (int c = i; c < m; ++c) s += qr_.at(i, c) * qr_.at(j, c);  // R(i,c) = 0 for c < i
        G(i, j) = G(j, i) = s;
      }
      S t = S(0);
      for (int c = i; c < m; ++c) t += qr_.at(i, c) * pb[c];
      h[i] = t;
    }
    // Cholesky on the leading r×r block (bounded loops, no allocation)
    for (int j = 0; j < r; ++j) {
      S d = G(j, j);
      for (int c = 0; c < j; ++c) d -= G(j, c) * G(j, c);
      d = d > S(0) ? std::sqrt(d) : S(0);
      G(j, j) = d;
      for (int i = j + 1; i < r; ++i) {
        S s = G(i, j);
        for (int c = 0; c < j; ++c) s -= G(i, c) * G(j, c);
        G(i, j) = d > S(0) ? s / d : S(0);
      }
    }
    for (int i = 0; i < r; ++i) {  // forward
      S s = h[i];
      for (int c = 0; c < i; ++c) s -= G(i, c) * h[c];
      h[i] = G(i, i) > S(0) ? s / G(i, i) : S(0);
    }
    for (int i = r - 1; i >= 0; --i) {  // backward
      S s = h[i];
      for (int c = i + 1; c < r; ++c) s -= G(c, i) * h[c];
      h[i] = G(i, i) > S(0) ? s / G(i, i) : S(0);
    }
    for (int i = 0; i < r; ++i) du[i] = h[i];
    for (int k = numReflectors() - 1; k >= 0; --k) applyReflector(k, du);  // du = Q [y; 0]
  }
  /// Z[:, :nz] ← (Z Q)[:, r:nz]; nz ← nz − r.
  /// Z Q = Z H_0 H_1 …: reflector k acts on columns k … nz−1 of every row, zᵢ ← zᵢ − τ(zᵢ·v)vᵀ.
  /// Applied to all rows at once, column by column (Z is column-major): s = Z[:, k] + Σ_c v_c
  /// Z[:, k+c], s ← τ s, Z[:, k+c] −= v_c s. Per row these are applyReflector's operations in
  /// its order (bitwise the same as one row at a time), as elementwise loops over contiguous
  /// columns that the compiler can run in SIMD lanes.
  void shrinkNullSpace() {
    const int nr = numReflectors();
    for (int k = 0; k < nr; ++k) {
      const int len = nz - k;
      if (len <= 1) continue;
      const S tau = qr_.tau(k);
      if (tau == S(0)) continue;
      S s[NX];
      S* zk = Z.data() + k * NX;
      for (int i = 0; i < NX; ++i) s[i] = zk[i];
      for (int c = 1; c < len; ++c) {
        const S vc = qr_.at(k + c, k);
        const S* __restrict zc = Z.data() + (k + c) * NX;
        for (int i = 0; i < NX; ++i) s[i] += vc * zc[i];
      }
      for (int i = 0; i < NX; ++i) {
        s[i] *= tau;
        zk[i] -= s[i];
      }
      for (int c = 1; c < len; ++c) {
        const S vc = qr_.at(k + c, k);
        S* __restrict zc = Z.data() + (k + c) * NX;
        for (int i = 0; i < NX; ++i) zc[i] -= s[i] * vc;
      }
    }
    for (int j = 0; j < nz - rank_; ++j) Z.col(j) = Z.col(rank_ + j);
    for (int j = nz - rank_; j < NX; ++j) Z.col(j).setZero();
    level_rank_last_ = rank_;
    nz -= rank_;
    refreshZt();
  }
  /// The level's cost in u: H_uu = ĀᵀĀ + ε I, g_u = −Āᵀ b̄. Rows of higher (and own) inequalities.
  template <class P>
  void fillCommon(int k, int m, P& p, int& row_count, int& own) {
    S dmax = S(0);
    for (int i = 0; i < nz; ++i)
      for (int j = 0; j <= i; ++j) {
        S s = S(0);
        for (int c = 0; c < m; ++c) s += Ab_(c, i) * Ab_(c, j);
        p.H(i, j) = s;
        if (i == j && s > dmax) dmax = s;
      }
    const S eps = epsilon * (S(1) + dmax);
    for (int i = 0; i < nz; ++i) {
      p.H(i, i) += eps;
      S s = S(0);
      for (int c = 0; c < m; ++c) s -= Ab_(c, i) * bb_[c];
      p.g[i] = s;
    }
    row_count = 0;
    own = 0;
    for (int i = 0; i < n_in; ++i) {
      if (in_level[i] > k) continue;
      const S cx = (C.row(i) * x).value();
      const int nnz = gatherNonZeros(C.row(i));  // a friction row has 3 of NX, a joint-limit row 1
      S cz[NX];
      rowTimesZ(nnz, cz);
      for (int j = 0; j < nz; ++j) p.C(row_count, j) = cz[j];
      for (int j = nz; j < p.n; ++j) p.C(row_count, j) = S(0);
      if (in_level[i] == k) {
        p.C(row_count, nz + own) = S(1);
        own_row_[own++] = i;
        p.l[row_count] = l[i] - cx;
        p.u[row_count] = u[i] - cx;
      } else {
        p.l[row_count] = l[i] - slack[i] - cx;
        p.u[row_count] = u[i] - slack[i] - cx;
      }
      ++row_count;
    }
    p.n_in = row_count;
    p.n_eq = 0;
  }
  keel::qp::Status solveTaskLevel(int k, int m, const keel::qp::Settings& settings, VecX& du) {
    TaskProblem& p = task_problem_;
    p.n = nz;
    int rows = 0, own = 0;
    fillCommon(k, m, p, rows, own);
    for (int i = 0; i < nz; ++i) {
      p.lb[i] = -kInf<S>;
      p.ub[i] = kInf<S>;
    }
    const keel::qp::Status st = task_solver_[k].solve(p, settings, task_result_);
    level_iterations[k] = task_result_.iterations;
    if (k == record_level) {
      recorded_problem = p;
      recorded_result = task_result_;
      recorded_nz = nz;
      recorded_Z = Z;
      recorded_x = x;
    }
    if (st == keel::qp::Status::kOptimal)
      for (int i = 0; i < nz; ++i) du[i] = task_result_.z[i];
    return st;
  }
  keel::qp::Status solveSlackLevel(int k, int m, const keel::qp::Settings& settings, VecX& du) {
    SlackProblem& p = slack_problem_;
    int own = 0;
    for (int i = 0; i < n_in; ++i) own += in_level[i] == k ? 1 : 0;
    p.n = nz + own;
    int rows = 0;
    fillCommon(k, m, p, rows, own);  // H's lower triangle, leading nz×nz block
    // The slack block: H = blkdiag(H_uu, I), lower triangle of the n×n block in use (the solver
    // reads nothing else, qp/solver.hpp; zeroing all kNs×kNs was 109 kB of stores per level).
    for (int j = nz; j < nz + own; ++j) {
      for (int i = 0; i < j; ++i) p.H(j, i) = S(0);
      p.H(j, j) = S(1);
      p.g[j] = S(0);
    }
    for (int i = 0; i < p.n; ++i) {
      p.lb[i] = -kInf<S>;
      p.ub[i] = kInf<S>;
    }
    const keel::qp::Status st = slack_solver_.solve(p, settings, slack_result_);
    level_iterations[k] = slack_result_.iterations;
    if (st == keel::qp::Status::kOptimal) {
      for (int i = 0; i < nz; ++i) du[i] = slack_result_.z[i];
      S wmax = S(0);
      for (int j = 0; j < own; ++j) {
        const S wj = slack_result_.z[nz + j];
        wmax = std::abs(wj) > wmax ? std::abs(wj) : wmax;
      }
      const bool feasible = wmax <= slack_tolerance;
      for (int j = 0; j < own; ++j) slack[own_row_[j]] = feasible ? S(0) : slack_result_.z[nz + j];
    }
    return st;
  }

  int rows_[NLevelRowsMax > 0 ? NLevelRowsMax : 1] = {};
  int own_row_[NSlackMax > 0 ? NSlackMax : 1] = {};
  S nz_val_[NX] = {};  ///< gatherNonZeros: the row's non-zero entries …
  int nz_col_[NX] = {};  ///< … and their columns, increasing
  int rank_ = 0, level_rank_last_ = 0;
  Eigen::Matrix<S, NLevelRowsMax, NX> Ab_;
  Eigen::Matrix<S, NLevelRowsMax, 1> bb_;
  ColPivQr<S, NX, NLevelRowsMax> qr_;  ///< of Āᵀ (nz × m)
  Eigen::Matrix<S, NX, NX, Eigen::RowMajor> Zt_;  ///< Z, row-major (rowTimesZ)
  TaskProblem task_problem_;
  TaskResult task_result_;
  TaskSolver task_solver_[NLevels];
  SlackProblem slack_problem_;
  SlackResult slack_result_;
  SlackSolver slack_solver_;
};

}  // namespace keel::wbc
