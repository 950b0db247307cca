// Regression cases found by the QP fuzzer (host_tests/fuzz/fuzz_qp.cpp), one file each in
// host_tests/qp/regressions/ (format and provenance: regressions/README.md). Every case is
// solved exactly as the fuzzer did (a cold solve with g_warm first when the case says so, then
// the case warm-started) and the returned status is checked for truth independently of the
// solver, in long double (kkt_check.hpp):
//   optimal          ⇒ scaled KKT residuals ≤ 1e-8 (as qp_random_test.cpp);
//   infeasible       ⇒ the multipliers are a Farkas certificate proving that no z with
//                      ‖z‖₁ ≤ 10³(1 + ‖z_target‖₁) is feasible, and the fuzzer's target point,
//                      when it satisfies every row to 1e-12 (scaled), is NOT contradicted;
//   iteration_limit  ⇒ iterations = min(max_iter, IterMax) (never above the cap) and the
//                      iterate satisfies the equalities (scaled ≤ 1e-8);
//   numerical_failure is a truthful answer on these problems (cond(H) ≈ 1e12…1e16, or a tiny H);
//   bad_input exactly when the data break the contract (checked here: NaN/Inf, l > u, lb > ub).
// On the solver before the fix every case fails one of these checks (status optimal with a row
// violated by 1e-5…1e-2, infeasible with a certificate residual of 0.1…10 at σ ≈ −1, 89
// iterations at a cap of 88, numerical_failure for l > u with a singular H). Every case runs with
// both cold searches (Settings::cold_form, solver.hpp (10)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <tuple>
#include <string>

#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"
#include "qp_case_io.hpp"

#ifndef KEEL_QP_REGRESSIONS_DIR
#error "KEEL_QP_REGRESSIONS_DIR must be defined"
#endif

namespace keel::qp::test {
namespace {

constexpr int kN = 10, kNE = 4, kNI = 12;  // the fuzzer's capacities (fuzz_qp.cpp)
using Sol = Solver<double, kN, kNE, kNI>;
using Prob = Problem<double, kN, kNE, kNI>;
using Res = Result<double, kN, kNE, kNI>;
using LD = long double;

// Largest violation of the rows at z, each scaled by 1 + |b| + Σ|a_j z_j| (kkt_check.hpp's
// primal scaling), in long double.
LD scaledViolation(const DenseQp& q, const std::vector<double>& z) {
  const int n = q.n;
  LD worst = 0;
  auto row = [&](const double* a, double lo, double hi) {
    LD ax = 0, mag = 0;
    for (int j = 0; j < n; ++j) {
      ax += LD(a[j]) * LD(z[j]);
      mag += std::fabs(LD(a[j]) * LD(z[j]));
    }
    LD v = 0;
    if (ax > LD(hi)) v = (ax - LD(hi)) / (1 + std::fabs(LD(hi)) + mag);
    if (ax < LD(lo)) v = (LD(lo) - ax) / (1 + std::fabs(LD(lo)) + mag);
    worst = v > worst ? v : worst;
  };
  for (int i = 0; i < q.n_eq; ++i) row(&q.A_eq[i * n], q.b_eq[i], q.b_eq[i]);
  for (int i = 0; i < q.n_in; ++i) row(&q.C[i * n], q.l[i], q.u[i]);
  std::vector<double> e(n, 0.0);
  for (int j = 0; j < n; ++j) {
    e.assign(n, 0.0);
    e[j] = 1;
    row(e.data(), q.lb[j], q.ub[j]);
  }
  return worst;
}

LD equalityViolation(const DenseQp& q, const std::vector<double>& z) {
  DenseQp e = q;
  e.n_in = 0;
  e.C.clear();
  e.l.clear();
  e.u.clear();
  e.lb.assign(q.n, -std::numeric_limits<double>::infinity());
  e.ub.assign(q.n, std::numeric_limits<double>::infinity());
  return scaledViolation(e, z);
}

class QpRegression : public ::testing::TestWithParam<std::tuple<const char*, ColdForm>> {};

TEST_P(QpRegression, StatusIsTrue) {
  const std::string path = std::string(KEEL_QP_REGRESSIONS_DIR) + "/" + std::get<0>(GetParam()) + ".txt";
  QpCase c;
  std::string err;
  ASSERT_TRUE(readCase(path, c, &err)) << err;
  const DenseQp& q = c.qp;
  auto P = std::make_unique<Prob>();
  auto R = std::make_unique<Res>();
  auto S = std::make_unique<Sol>();
  ASSERT_TRUE(toProblem(q, *P));
  Settings st;
  st.cold_form = std::get<1>(GetParam());
  st.max_iter = c.max_iter;
  st.warm_start = !c.g_warm.empty();
  if (!c.g_warm.empty()) {
    auto P0 = std::make_unique<Prob>(*P);
    for (int j = 0; j < q.n; ++j) P0->g[j] = c.g_warm[j];
    S->solve(*P0, st, *R);
  }
  const Status status = S->solve(*P, st, *R);
  const int n = q.n;
  const std::vector<double> z(R->z.data(), R->z.data() + n), ye(R->y_eq.data(), R->y_eq.data() + q.n_eq),
      yi(R->y_in.data(), R->y_in.data() + q.n_in), yb(R->y_bnd.data(), R->y_bnd.data() + n);
  SCOPED_TRACE(std::string("status ") + toString(status) + ", iterations " + std::to_string(R->iterations));
  // kBadInput exactly when the data break the contract (types.hpp), checked here independently
  bool bad = false;
  for (double x : q.H) bad |= !std::isfinite(x);
  for (double x : q.g) bad |= !std::isfinite(x);
  for (double x : q.A_eq) bad |= !std::isfinite(x);
  for (double x : q.b_eq) bad |= !std::isfinite(x);
  for (double x : q.C) bad |= !std::isfinite(x);
  for (int i = 0; i < q.n_in; ++i) bad |= std::isnan(q.l[i]) || std::isnan(q.u[i]) || q.l[i] > q.u[i];
  for (int j = 0; j < n; ++j) bad |= std::isnan(q.lb[j]) || std::isnan(q.ub[j]) || q.lb[j] > q.ub[j];
  ASSERT_EQ(status == Status::kBadInput, bad);
  if (bad) return;
  const bool target_feasible = !c.z_target.empty() && scaledViolation(q, c.z_target) <= 1e-12L;
  switch (status) {
    case Status::kOptimal: {
      const KktResiduals r = kktResiduals(q, z, ye, yi, yb);
      EXPECT_LE(r.stat, 1e-8L);
      EXPECT_LE(r.prim, 1e-8L);
      EXPECT_LE(r.dual, 1e-8L);
      EXPECT_LE(r.comp, 1e-8L);
      break;
    }
    case Status::kInfeasible: {
      EXPECT_FALSE(target_feasible) << "infeasible claimed, but the target point satisfies every row";
      LD zt1 = 0;
      for (double x : c.z_target) zt1 += std::fabs(LD(x));
      const Certificate cert = checkCertificate(q, ye, yi, yb);
      EXPECT_TRUE(cert.proves(1e3L * (1 + zt1)))
          << "sigma " << double(cert.sigma) << " residual " << double(cert.residual) << " wrong side "
          << double(cert.wrong_side);
      break;
    }
    case Status::kIterationLimit: {
      const int cap = c.max_iter < Sol::kMaxIterations ? c.max_iter : Sol::kMaxIterations;
      EXPECT_EQ(R->iterations, cap);
      EXPECT_LE(equalityViolation(q, z), 1e-8L);
      break;
    }
    case Status::kNumericalFailure:
      break;  // truthful: nothing is claimed
    case Status::kBadInput:
      break;
  }
  EXPECT_LE(R->iterations, Sol::kMaxIterations);
  EXPECT_LE(R->iterations, c.max_iter);
}

// The J-form cold search's fallback (solver.hpp (10)): on these ill-conditioned problems its
// answer often does not verify (finalize() or the certificate check refuses it). The call is
// then repeated once in the range-space form, cold, with the iterations left. Each case's
// problem is solved cold (g_warm is not used here); wherever the J-form attempt is retried
// (Result::retried), the answer is the range-space solver's own: the same status, bitwise the
// same z and multipliers, and the iterations of both attempts counted.
TEST(QpRegressionFallback, OrthogonalSearchThatDoesNotVerifyIsRetriedInRangeSpace) {
  int retried = 0;
  for (const char* name : {"optimal_eq_violated_warm_n2", "optimal_eq_violated_warm_n6",
                           "optimal_stationarity_bounds_n5", "infeasible_unverified_n1", "infeasible_unverified_n3",
                           "infeasible_unverified_y274_n3", "iterations_above_cap_n2",
                           "optimal_complementarity_warm_n2", "optimal_complementarity_cold_n3",
                           "optimal_eq_violated_floor_n2"}) {
    SCOPED_TRACE(name);
    QpCase c;
    std::string err;
    ASSERT_TRUE(readCase(std::string(KEEL_QP_REGRESSIONS_DIR) + "/" + name + ".txt", c, &err)) << err;
    auto P = std::make_unique<Prob>();
    ASSERT_TRUE(toProblem(c.qp, *P));
    auto Ro = std::make_unique<Res>();
    auto Rr = std::make_unique<Res>();
    Settings st;
    st.max_iter = c.max_iter;
    st.warm_start = false;
    st.cold_form = ColdForm::kRangeSpace;
    const Status range = Sol().solve(*P, st, *Rr);
    EXPECT_FALSE(Rr->retried);
    st.cold_form = ColdForm::kOrthogonal;
    const Status orth = Sol().solve(*P, st, *Ro);
    if (!Ro->retried) continue;
    ++retried;
    if (Rr->iterations == c.max_iter) continue;  // the range-space path alone used the whole cap
    EXPECT_EQ(orth, range) << toString(orth) << " " << toString(range);
    EXPECT_EQ(std::memcmp(Ro->z.data(), Rr->z.data(), sizeof(double) * kN), 0);
    EXPECT_EQ(std::memcmp(Ro->y_in.data(), Rr->y_in.data(), sizeof(double) * kNI), 0);
    EXPECT_GE(Ro->iterations, Rr->iterations);
  }
  std::printf("J-form attempts retried in range space: %d of 10\n", retried);
  EXPECT_GE(retried, 3);
}

INSTANTIATE_TEST_SUITE_P(
    FuzzFindings, QpRegression,
    ::testing::Combine(::testing::Values("optimal_eq_violated_warm_n2", "optimal_eq_violated_warm_n6",
                                         "optimal_stationarity_bounds_n5", "infeasible_unverified_n1",
                                         "infeasible_unverified_n3", "infeasible_unverified_y274_n3",
                                         "iterations_above_cap_n2", "badinput_semidefinite_h_n4",
                                         "optimal_complementarity_warm_n2", "optimal_complementarity_cold_n3",
                                         "optimal_eq_violated_floor_n2"),
                       ::testing::Values(ColdForm::kRangeSpace, ColdForm::kOrthogonal)),
    [](const ::testing::TestParamInfo<std::tuple<const char*, ColdForm>>& i) {
      return std::string(std::get<0>(i.param)) +
             (std::get<1>(i.param) == ColdForm::kRangeSpace ? "_RangeSpace" : "_Orthogonal");
    });

}  // namespace
}  // namespace keel::qp::test
namespace keel::qp::test {
namespace {

// The whole fallback chain of solve() (solver.hpp (10), "Ill-conditioned H"): a warm start that
// does not verify is repeated cold in the J form (the default), and a J-form answer that does
// not verify once more in range space. Random small QPs with H = MMᵀ·10⁻²ᵏ + 10⁻¹⁴I (cond up to
// 10¹⁸) and, on odd trials, near-twin rows of C, each solved, then warm-started after a change of
// g. Wherever the second call took three attempts, its answer is the range-space solver's own
// on that problem, cold (status, bitwise z and multipliers), unless the earlier attempts used
// up the cap; at least one of them is optimal.
TEST(QpRegressionFallback, FailedWarmStartAndJFormAreRetriedInRangeSpace) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int three = 0, three_optimal = 0, compared = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 3 + trial % 6, ne = trial % 3, ni = 4 + trial % 8;
    auto P = std::make_unique<Prob>();
    P->n = n;
    P->n_eq = ne;
    P->n_in = ni;
    P->H.setZero();
    P->g.setZero();
    P->A_eq.setZero();
    P->C.setZero();
    Eigen::MatrixXd M(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) M(a, b) = U(rng);
    const Eigen::MatrixXd H =
        M * M.transpose() * std::pow(10.0, -2.0 * (trial % 8)) + 1e-14 * Eigen::MatrixXd::Identity(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) P->H(a, b) = H(a, b);
    for (int a = 0; a < n; ++a) P->g[a] = U(rng);
    for (int e = 0; e < ne; ++e) {
      for (int a = 0; a < n; ++a) P->A_eq(e, a) = U(rng);
      P->b_eq[e] = U(rng);
    }
    for (int r = 0; r < ni; ++r) {
      for (int a = 0; a < n; ++a) P->C(r, a) = U(rng);
      if (r > 0 && trial % 2)
        for (int a = 0; a < n; ++a) P->C(r, a) = P->C(r - 1, a) + 1e-9 * U(rng);
      P->l[r] = -std::numeric_limits<double>::infinity();
      P->u[r] = 0.1 * U(rng);
    }
    for (int a = 0; a < n; ++a) {
      P->lb[a] = -10;
      P->ub[a] = 10;
    }
    auto S = std::make_unique<Sol>();
    auto R = std::make_unique<Res>();
    Settings st;  // the defaults: warm start, the J-form cold search
    ASSERT_EQ(st.cold_form, ColdForm::kOrthogonal);
    S->solve(*P, st, *R);
    for (int a = 0; a < n; ++a) P->g[a] += 0.3 * U(rng);
    const Status s = S->solve(*P, st, *R);
    ASSERT_GE(R->attempts, 1);
    ASSERT_LE(R->attempts, 3);
    EXPECT_EQ(R->retried, R->attempts > 1);
    if (R->attempts < 3) continue;
    ++three;
    three_optimal += s == Status::kOptimal;
    if (R->iterations >= st.max_iter) continue;
    Settings rs = st;
    rs.warm_start = false;
    rs.cold_form = ColdForm::kRangeSpace;
    auto Rr = std::make_unique<Res>();
    const Status sr = Sol().solve(*P, rs, *Rr);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(s, sr) << toString(s) << " " << toString(sr);
    EXPECT_EQ(std::memcmp(R->z.data(), Rr->z.data(), sizeof(double) * kN), 0);
    EXPECT_EQ(std::memcmp(R->y_in.data(), Rr->y_in.data(), sizeof(double) * kNI), 0);
    EXPECT_GE(R->iterations, Rr->iterations);
    ++compared;
  }
  std::printf("three attempts: %d of 2000 warm-started calls (%d optimal, %d compared)\n", three, three_optimal,
              compared);
  EXPECT_GE(three_optimal, 1);
}

}  // namespace
}  // namespace keel::qp::test
