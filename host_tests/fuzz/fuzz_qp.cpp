// libFuzzer target: keel::qp::Solver<double, 10, 4, 12> on problems decoded from the fuzzer's
// bytes, within the solver's capacities (types.hpp contract) and outside it on purpose
// (NaN/Inf data, l > u, lb > ub, a semidefinite H, n = 0), both cold and warm started.
//
// Decoding (FuzzedDataProvider): sizes n ≤ 10, n_eq ≤ 4, n_in ≤ 12; H = L Lᵀ + δ I with L's
// entries in [−1, 1]·10^k (k ∈ [−3, 3]) and δ ∈ {0, 1e−9, 1e−6, 1e−3, 1}; rows of A_eq and C
// with entries in [−1, 1]·10^k, each entry zero with probability ~1/2, rows possibly copied
// from an earlier row (degenerate, duplicate and conflicting constraints), or copied with one
// entry times 1 + ε, |ε| = 10^−(1…12) (near-duplicates, as `hard`'s); bounds from a target
// point ± [0, 1] or infinite, l = u rows; max_iter ∈ [0, 600] (clamped to the cap IterMax).
//
// Contract checked, for every input (a violation aborts: a libFuzzer finding):
//   * solve() returns (libFuzzer -timeout catches a hang), the status is a Status value and
//     result.status equals it, iterations ≤ min(max_iter, IterMax);
//   * kBadInput exactly when the data break the contract (NaN/Inf where not allowed, l > u,
//     lb > ub, n out of range) — checked independently here;
//   * kOptimal: z, y finite; KKT in long double (host_tests/qp/kkt_check.hpp): stationarity,
//     primal, dual sign and complementarity ≤ 1e−6 scaled (the unit tests use 1e−8 on
//     conditioning ≤ 1e8; here the conditioning is unbounded, see README.md);
//   * kInfeasible: the returned multipliers are a Farkas certificate (σ < 0, no multiplier on an
//     infinite side, residual·10³ < |σ|: no z with ‖z‖₁ ≤ 10³ is feasible; the decoded targets
//     have ‖z‖₁ ≤ 30, and the solver's own test is relative, ≤ 1e−9·(1 + Σ|y|‖a‖));
//   * kIterationLimit: iterations == the cap, z finite;
//   * kNumericalFailure: allowed (reported, e.g. a semidefinite H), nothing claimed.
// Each input is self-contained: with warm_start, a perturbed copy (g changed) is solved first on
// a reset solver and the problem is then warm-started from it.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <Eigen/Eigenvalues>
#include <keel/qp/solver.hpp>
#include <limits>
#include <memory>

#include "kkt_check.hpp"

namespace {

constexpr int kN = 10, kNEq = 4, kNIn = 12;
using Sol = keel::qp::Solver<double, kN, kNEq, kNIn>;
using Prob = keel::qp::Problem<double, kN, kNEq, kNIn>;
using Res = keel::qp::Result<double, kN, kNEq, kNIn>;
using keel::qp::Status;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The decoded problem of the current input, written by fail() in the text format of
// host_tests/qp/regressions/README.md (exact: C99 hex floats), so that a finding can be turned
// into a regression test without the fuzzer (KEEL_FUZZ_QP_DUMP=<file>; default stderr).
struct Current {
  const Prob* P = nullptr;
  const Prob* P0 = nullptr;  // the warm-start predecessor (null: cold)
  const double* zt = nullptr;  // the decoder's target point (feasible unless a side cut it off)
  int max_iter = 0;
} g_cur;

void dumpProblem(std::FILE* f) {
  if (!g_cur.P) return;
  const Prob& P = *g_cur.P;
  const int n = P.n < 1 ? 0 : (P.n > kN ? kN : P.n);
  auto vec = [&](const char* name, const double* x, int len) {
    std::fprintf(f, "%s", name);
    for (int i = 0; i < len; ++i) std::fprintf(f, " %a", x[i]);
    std::fprintf(f, "\n");
  };
  std::fprintf(f, "keel-qp-case 1\nsizes %d %d %d\nmax_iter %d\nwarm %d\n", n, P.n_eq, P.n_in, g_cur.max_iter,
               g_cur.P0 ? 1 : 0);
  std::fprintf(f, "H");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) std::fprintf(f, " %a", i >= j ? P.H(i, j) : P.H(j, i));
  std::fprintf(f, "\n");
  vec("g", P.g.data(), n);
  if (g_cur.P0) vec("g_warm", g_cur.P0->g.data(), n);
  std::fprintf(f, "A_eq");
  for (int i = 0; i < P.n_eq; ++i)
    for (int j = 0; j < n; ++j) std::fprintf(f, " %a", P.A_eq(i, j));
  std::fprintf(f, "\n");
  vec("b_eq", P.b_eq.data(), P.n_eq);
  std::fprintf(f, "C");
  for (int i = 0; i < P.n_in; ++i)
    for (int j = 0; j < n; ++j) std::fprintf(f, " %a", P.C(i, j));
  std::fprintf(f, "\n");
  vec("l", P.l.data(), P.n_in);
  vec("u", P.u.data(), P.n_in);
  vec("lb", P.lb.data(), n);
  vec("ub", P.ub.data(), n);
  if (g_cur.zt) vec("z_target", g_cur.zt, n);
  std::fprintf(f, "end\n");
}

[[noreturn]] void fail(const char* what, Status st, int iters) {
  std::fprintf(stderr, "QP contract violated: %s (status %s, iterations %d)\n", what, keel::qp::toString(st), iters);
  const char* path = std::getenv("KEEL_FUZZ_QP_DUMP");
  std::FILE* f = path ? std::fopen(path, "w") : nullptr;
  dumpProblem(f ? f : stderr);
  if (f) std::fclose(f);
  std::abort();
}

double scaled(FuzzedDataProvider& p, int k) {
  return p.ConsumeFloatingPointInRange<double>(-1.0, 1.0) * std::pow(10.0, k);
}

Sol& solver() {
  static auto s = std::make_unique<Sol>();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider p(data, size);
  auto P = std::make_unique<Prob>();
  auto R = std::make_unique<Res>();
  keel::qp::test::DenseQp q;
  const int n = p.ConsumeIntegralInRange<int>(0, kN + 1);  // 0 and kN + 1: out of capacity
  const int n_eq = p.ConsumeIntegralInRange<int>(0, kNEq);
  const int n_in = p.ConsumeIntegralInRange<int>(0, kNIn);
  const int k = p.ConsumeIntegralInRange<int>(-3, 3);
  // δ relative to the scale of L Lᵀ (10^2k): cond(H) ≲ n·10^12 for δ_rel ≥ 1e−12 ("within the
  // solver's capacities"); δ_rel = 0 gives a possibly singular H (the solver must then either
  // report kNumericalFailure or return a point that satisfies KKT). KEEL_FUZZ_QP_SINGULAR=0
  // leaves that tier out (see README.md: the finding it produces).
  static const bool singular_tier = !std::getenv("KEEL_FUZZ_QP_SINGULAR") || std::getenv("KEEL_FUZZ_QP_SINGULAR")[0] != '0';
  const double deltas[] = {1e-12, 1e-9, 1e-6, 1e-3, 1.0, 0.0};
  const int di = p.ConsumeIntegralInRange<int>(0, singular_tier ? 5 : 4);
  const double delta = deltas[di] * std::pow(10.0, 2 * k);
  const int mode = p.ConsumeIntegralInRange<int>(0, 15);  // 0: inject a NaN/Inf somewhere
  keel::qp::Settings st;
  st.max_iter = p.ConsumeIntegralInRange<int>(0, 600);
  st.warm_start = p.ConsumeBool();
  // Both cold searches (solver.hpp (10)), from a value already drawn: the inputs of the corpus
  // and of host_tests/qp/qp_regression_test.cpp decode to the same problems as before.
  st.cold_form = st.max_iter % 2 ? keel::qp::ColdForm::kOrthogonal : keel::qp::ColdForm::kRangeSpace;
  P->n = n;
  P->n_eq = n_eq;
  P->n_in = n_in;
  const int m = n < 1 ? 1 : (n > kN ? kN : n);
  // H = L Lᵀ + δ I (lower triangle read by the solver; we fill both)
  Eigen::Matrix<double, kN, kN> L = Eigen::Matrix<double, kN, kN>::Zero();
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) L(i, j) = p.ConsumeBool() ? scaled(p, k) : 0.0;
  P->H.setZero();
  P->H.topLeftCorner(m, m) = L.topLeftCorner(m, m) * L.topLeftCorner(m, m).transpose();
  for (int i = 0; i < m; ++i) P->H(i, i) += delta;
  Eigen::Matrix<double, kN, 1> zt;
  for (int j = 0; j < kN; ++j) zt[j] = j < m ? scaled(p, 0) * 3 : 0.0;
  P->g.setZero();
  for (int j = 0; j < m; ++j) P->g[j] = scaled(p, k);
  auto fillRow = [&](double* row, int rows_before, const double* prev_rows) {
    const int copy = p.ConsumeIntegralInRange<int>(0, 7);
    if (copy == 0 && rows_before > 0) {
      const int src = p.ConsumeIntegralInRange<int>(0, rows_before - 1);
      const double f = p.ConsumeBool() ? 1.0 : -2.0;
      for (int j = 0; j < kN; ++j) row[j] = f * prev_rows[src * kN + j];
      return;
    }
    if (copy == 1 && rows_before > 0) {  // a near-duplicate: one entry times 1 + ε (`hard`'s twins,
                                          // the presolve's dominated rows, solver.hpp (9))
      const int src = p.ConsumeIntegralInRange<int>(0, rows_before - 1);
      const int col = p.ConsumeIntegralInRange<int>(0, kN - 1);
      const double eps = (p.ConsumeBool() ? 1.0 : -1.0) * std::pow(10.0, -p.ConsumeIntegralInRange<int>(1, 12));
      for (int j = 0; j < kN; ++j) row[j] = prev_rows[src * kN + j] * (j == col ? 1.0 + eps : 1.0);
      return;
    }
    for (int j = 0; j < kN; ++j) row[j] = (j < m && p.ConsumeBool()) ? scaled(p, k) : 0.0;
  };
  P->A_eq.setZero();
  P->C.setZero();
  for (int i = 0; i < n_eq; ++i) {
    fillRow(P->A_eq.row(i).data(), i, P->A_eq.data());
    P->b_eq[i] = P->A_eq.row(i).dot(zt) + (p.ConsumeIntegralInRange<int>(0, 7) == 0 ? scaled(p, 0) : 0.0);
  }
  for (int i = 0; i < n_in; ++i) {
    fillRow(P->C.row(i).data(), i, P->C.data());
    const double cz = P->C.row(i).dot(zt);
    switch (p.ConsumeIntegralInRange<int>(0, 4)) {
      case 0: P->l[i] = P->u[i] = cz; break;
      case 1: P->l[i] = cz - std::abs(scaled(p, 0)); P->u[i] = cz + std::abs(scaled(p, 0)); break;
      case 2: P->l[i] = -kInf; P->u[i] = cz + scaled(p, 0); break;  // may cut the target off
      case 3: P->l[i] = cz + scaled(p, 0); P->u[i] = kInf; break;
      default: P->l[i] = -kInf; P->u[i] = kInf; break;
    }
  }
  for (int j = 0; j < kN; ++j) {
    P->lb[j] = p.ConsumeBool() ? zt[j] - std::abs(scaled(p, 0)) : -kInf;
    P->ub[j] = p.ConsumeBool() ? zt[j] + std::abs(scaled(p, 0)) : kInf;
  }
  if (mode == 0) {  // break the contract on purpose
    const double bad[] = {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf};
    const double b = bad[p.ConsumeIntegralInRange<int>(0, 2)];
    const int where = p.ConsumeIntegralInRange<int>(0, 5);
    const int i = p.ConsumeIntegralInRange<int>(0, kN - 1);
    if (where == 0) P->H(i, 0 < i ? 0 : i) = b;
    if (where == 1) P->g[i] = b;
    if (where == 2 && n_eq > 0) P->A_eq(i % n_eq, i) = b;
    if (where == 3 && n_eq > 0) P->b_eq[i % n_eq] = b;
    if (where == 4 && n_in > 0) P->C(i % n_in, i) = b;
    if (where == 5 && n_in > 0) std::swap(P->l[i % n_in], P->u[i % n_in]);  // l > u when distinct
  }

  // Independent contract check of the data (types.hpp): what must be kBadInput.
  bool bad = n < 1 || n > kN;
  if (!bad) {
    auto fin = [](double x) { return std::isfinite(x); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) bad |= !fin(P->H(i, j));
    for (int j = 0; j < n; ++j) bad |= !fin(P->g[j]) || std::isnan(P->lb[j]) || std::isnan(P->ub[j]) || P->lb[j] > P->ub[j];
    for (int i = 0; i < n_eq; ++i) {
      bad |= !fin(P->b_eq[i]);
      for (int j = 0; j < n; ++j) bad |= !fin(P->A_eq(i, j));
    }
    for (int i = 0; i < n_in; ++i) {
      bad |= std::isnan(P->l[i]) || std::isnan(P->u[i]) || P->l[i] > P->u[i];
      for (int j = 0; j < n; ++j) bad |= !fin(P->C(i, j));
    }
  }

  Sol& S = solver();
  S.resetWarmStart();  // every input is self-contained (reproducible from its bytes alone)
  g_cur = Current{P.get(), nullptr, zt.data(), st.max_iter};
  std::unique_ptr<Prob> P0;
  if (st.warm_start) {
    // first solve the problem with g perturbed, then the problem itself warm-started from it
    P0 = std::make_unique<Prob>(*P);
    for (int j = 0; j < kN; ++j) P0->g[j] += scaled(p, k) * (p.ConsumeBool() ? 1e-2 : 1.0);
    g_cur.P0 = P0.get();
    S.solve(*P0, st, *R);
  }
  const Status status = S.solve(*P, st, *R);
  const int it = R->iterations;
  const int cap = st.max_iter > Sol::kMaxIterations ? Sol::kMaxIterations : st.max_iter;
  if (R->status != status) fail("result.status differs from the return value", status, it);
  if (int(status) > int(Status::kBadInput)) fail("status out of range", status, it);
  if (it < 0 || it > cap) fail("iterations above the cap", status, it);
  if (bad != (status == Status::kBadInput)) fail(bad ? "contract-breaking data not reported as bad_input"
                                                     : "valid data reported as bad_input", status, it);
  if (bad) return 0;
  q.n = n;
  q.n_eq = n_eq;
  q.n_in = n_in;
  q.H.resize(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) q.H[i * n + j] = i >= j ? P->H(i, j) : P->H(j, i);
  q.g.assign(P->g.data(), P->g.data() + n);
  q.A_eq.resize(n_eq * n);
  q.b_eq.assign(P->b_eq.data(), P->b_eq.data() + n_eq);
  for (int i = 0; i < n_eq; ++i)
    for (int j = 0; j < n; ++j) q.A_eq[i * n + j] = P->A_eq(i, j);
  q.C.resize(n_in * n);
  q.l.assign(P->l.data(), P->l.data() + n_in);
  q.u.assign(P->u.data(), P->u.data() + n_in);
  for (int i = 0; i < n_in; ++i)
    for (int j = 0; j < n; ++j) q.C[i * n + j] = P->C(i, j);
  q.lb.assign(P->lb.data(), P->lb.data() + n);
  q.ub.assign(P->ub.data(), P->ub.data() + n);
  const std::vector<double> z(R->z.data(), R->z.data() + n), ye(R->y_eq.data(), R->y_eq.data() + n_eq),
      yi(R->y_in.data(), R->y_in.data() + n_in), yb(R->y_bnd.data(), R->y_bnd.data() + n);
  if (status == Status::kOptimal) {
    for (double x : z) if (!std::isfinite(x)) fail("non-finite z with status optimal", status, it);
    for (double x : ye) if (!std::isfinite(x)) fail("non-finite y_eq with status optimal", status, it);
    for (double x : yi) if (!std::isfinite(x)) fail("non-finite y_in with status optimal", status, it);
    for (double x : yb) if (!std::isfinite(x)) fail("non-finite y_bnd with status optimal", status, it);
    const keel::qp::test::KktResiduals r = keel::qp::test::kktResiduals(q, z, ye, yi, yb);
    if (!(r.worst() <= 1e-6)) {
      std::fprintf(stderr, "KKT: stat %.3Le prim %.3Le dual %.3Le comp %.3Le\n", r.stat, r.prim, r.dual, r.comp);
      std::fprintf(stderr, "reported primal_residual %.3e dual_residual %.3e\n", double(R->primal_residual),
                   double(R->dual_residual));
      std::fprintf(stderr, "n %d n_eq %d n_in %d delta %g k %d max_iter %d warm %d\n", n, n_eq, n_in, delta, k,
                   st.max_iter, int(st.warm_start));
      for (int i = 0; i < n_eq; ++i)
        std::fprintf(stderr, "eq %d: a.z - b = %.3e (b %.3e, |a| %.3e)\n", i, P->A_eq.row(i).head(n).dot(R->z.head(n)) - P->b_eq[i],
                     P->b_eq[i], P->A_eq.row(i).head(n).norm());
      for (int i = 0; i < n_in; ++i) {
        const double cz = P->C.row(i).head(n).dot(R->z.head(n));
        std::fprintf(stderr, "in %d: l %.3e cz %.3e u %.3e |c| %.3e\n", i, P->l[i], cz, P->u[i], P->C.row(i).head(n).norm());
      }
      {
        Eigen::MatrixXd Hd = P->H.topLeftCorner(n, n).selfadjointView<Eigen::Lower>();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hd);
        std::fprintf(stderr, "eig(H) min %.3e max %.3e\n", es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff());
      }
      for (int j = 0; j < n; ++j) std::fprintf(stderr, "z %d: lb %.3e z %.3e ub %.3e\n", j, P->lb[j], R->z[j], P->ub[j]);
      fail("optimal claimed but KKT residuals > 1e-6", status, it);
    }
  } else if (status == Status::kInfeasible) {
    const keel::qp::test::Certificate c = keel::qp::test::checkCertificate(q, ye, yi, yb);
    if (!c.proves(1e3)) {
      std::fprintf(stderr, "certificate: sigma %.3Le residual %.3Le wrong side %.3Le\n", c.sigma, c.residual,
                   c.wrong_side);
      fail("infeasible claimed without a valid Farkas certificate", status, it);
    }
  } else if (status == Status::kIterationLimit) {
    if (it != cap) fail("iteration_limit before the cap", status, it);
    for (double x : z) if (!std::isfinite(x)) fail("non-finite z at the iteration cap", status, it);
  }
  return 0;
}
