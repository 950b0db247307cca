// Contract of the solver call: bad input, semidefinite H, the iteration cap and its best iterate,
// zero allocations per solve (counting malloc/new replacement), determinism, float build.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>

#include "alloc_counter.hpp"
#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"

namespace keel::qp::test {
namespace {

using S69 = Solver<double, 59, 18, 69>;
using P69 = Problem<double, 59, 18, 69>;
using R69 = Result<double, 59, 18, 69>;
using S109 = Solver<double, 59, 18, 109>;
using P109 = Problem<double, 59, 18, 109>;
using R109 = Result<double, 59, 18, 109>;
const std::string kDir = KEEL_QP_FIXTURES_DIR;
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

const InstanceFile& file(const std::string& name) {
  static std::map<std::string, InstanceFile> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    InstanceFile f;
    std::string err;
    if (!readInstances(kDir + "/" + name + ".bin", f, &err) || f.qps.empty()) {
      // Every test here indexes the instances: stop with the reason instead of reading past an
      // empty list (a fixture directory that is missing or not ../shared/qp).
      std::fprintf(stderr, "keel_qp_api_test: cannot use the fixture %s: %s\n", name.c_str(),
                   err.empty() ? "no instances" : err.c_str());
      std::exit(1);
    }
    it = cache.emplace(name, std::move(f)).first;
  }
  return it->second;
}

TEST(QpApi, BadInput) {
  const DenseQp& q = file("wbcA_traj").qps[0];
  auto s = std::make_unique<S69>();
  auto r = std::make_unique<R69>();
  Settings st;
  auto expectBad = [&](auto mutate, const char* what) {
    auto p = std::make_unique<P69>();
    ASSERT_TRUE(toProblem(q, *p));
    mutate(*p);
    EXPECT_EQ(s->solve(*p, st, *r), Status::kBadInput) << what;
    EXPECT_EQ(r->status, Status::kBadInput) << what;
  };
  expectBad([](P69& p) { p.H(7, 3) = kNan; }, "NaN in H (lower triangle; the upper one is never read)");
  expectBad([](P69& p) { p.H(50, 2) = kNan; }, "NaN in H (off the dense block)");
  expectBad([](P69& p) { p.H(50, 50) = kInf; }, "Inf in H");
  expectBad([](P69& p) { p.g[2] = kNan; }, "NaN in g");
  expectBad([](P69& p) { p.A_eq(4, 40) = kInf; }, "Inf in A_eq");
  expectBad([](P69& p) { p.b_eq[1] = kNan; }, "NaN in b_eq");
  expectBad([](P69& p) { p.C(60, 10) = kNan; }, "NaN in C");
  expectBad([](P69& p) { p.l[3] = 1; p.u[3] = 0; }, "l > u");
  expectBad([](P69& p) { p.l[3] = kInf; }, "l = +inf");
  expectBad([](P69& p) { p.u[3] = -kInf; }, "u = -inf");
  expectBad([](P69& p) { p.l[5] = kNan; }, "NaN in l");
  expectBad([](P69& p) { p.lb[5] = 2; p.ub[5] = 1; }, "lb > ub");
  expectBad([](P69& p) { p.n = 60; }, "n above capacity");
  expectBad([](P69& p) { p.n = 0; }, "n = 0");
  expectBad([](P69& p) { p.n_in = 70; }, "n_in above capacity");
  expectBad([](P69& p) { p.n_eq = -1; }, "negative n_eq");
}

TEST(QpApi, RowScanFindsANonFiniteEntryInEveryColumn) {
  // The row packing (solver_impl.hpp, appendNonZeros) is also the finiteness check of A_eq and C:
  // it skips the quads of columns whose bits are all zero but for the sign (with AVX2 by one
  // vptest, else by ORs of the bit patterns), so a NaN or ±∞ must be found in any column: the
  // dense block, the diagonal block and the last, incomplete quad (columns 56–58). Rows: a
  // friction row (two non-zeros, every other quad skipped), a torque-limit row (dense) and the
  // last equality row.
  const DenseQp& q = file("wbcA_traj").qps[0];
  auto s = std::make_unique<S69>();
  auto r = std::make_unique<R69>();
  auto base = std::make_unique<P69>();
  auto p = std::make_unique<P69>();
  ASSERT_TRUE(toProblem(q, *base));
  Settings st;
  ASSERT_EQ(s->solve(*base, st, *r), Status::kOptimal);
  const double values[] = {kNan, -kNan, kInf, -kInf};
  int checked = 0;
  for (int which = 0; which < 3; ++which) {
    for (int j = 0; j < base->n; ++j) {
      for (double x : values) {
        *p = *base;
        if (which == 0) p->C(0, j) = x;
        else if (which == 1) p->C(45, j) = x;
        else p->A_eq(base->n_eq - 1, j) = x;
        s->resetWarmStart();
        EXPECT_EQ(s->solve(*p, st, *r), Status::kBadInput) << "row kind " << which << ", column " << j << ", value " << x;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3 * 59 * 4);
}

TEST(QpApi, SemidefiniteHessianIsANumericalFailure) {
  // Documented behaviour: no silent regularisation; a pivot ≤ 100·ε·max H_ii fails the call.
  const DenseQp& q = file("wbcA_traj").qps[0];
  auto s = std::make_unique<S69>();
  auto r = std::make_unique<R69>();
  auto p = std::make_unique<P69>();
  ASSERT_TRUE(toProblem(q, *p));
  p->H(45, 45) = 0;  // a force variable with zero curvature (diagonal block)
  EXPECT_EQ(s->solve(*p, Settings{}, *r), Status::kNumericalFailure);
  ASSERT_TRUE(toProblem(q, *p));
  // rank-one deficiency inside the dense block: H_dd ← H_dd − λ_min-direction
  p->H.row(7).head(35) = p->H.row(8).head(35);
  p->H.col(7).head(35) = p->H.col(8).head(35);
  EXPECT_EQ(s->solve(*p, Settings{}, *r), Status::kNumericalFailure);
  ASSERT_TRUE(toProblem(q, *p));
  p->H(0, 0) = -1;  // indefinite
  EXPECT_EQ(s->solve(*p, Settings{}, *r), Status::kNumericalFailure);
}

TEST(QpApi, IterationCapReturnsBestIterateSatisfyingEqualities) {
  const InstanceFile& f = file("wbcA_hard");
  auto s = std::make_unique<S109>();
  auto r = std::make_unique<R109>();
  auto p = std::make_unique<P109>();
  for (ColdForm form : {ColdForm::kRangeSpace, ColdForm::kOrthogonal})
  for (int cap : {0, 1, 5, 20}) {
    for (int k = 0; k < 10; ++k) {
      SCOPED_TRACE("cap " + std::to_string(cap) + " instance " + std::to_string(k) +
                   (form == ColdForm::kOrthogonal ? " J form" : " range space"));
      const DenseQp& q = f.qps[k];
      ASSERT_TRUE(toProblem(q, *p));
      Settings st;
      st.max_iter = cap;
      st.warm_start = false;
      st.cold_form = form;
      ASSERT_EQ(s->solve(*p, st, *r), Status::kIterationLimit);
      EXPECT_GE(r->iterations, cap);
      // equalities hold (scaled as in kkt_check.hpp), independently in long double
      long double worst = 0;
      for (int i = 0; i < q.n_eq; ++i) {
        long double ax = 0, mag = 0;
        for (int j = 0; j < q.n; ++j) {
          ax += (long double)q.A_eq[i * q.n + j] * r->z[j];
          mag += std::fabs((long double)q.A_eq[i * q.n + j] * r->z[j]);
        }
        const long double v = std::fabs(ax - q.b_eq[i]) / (1 + std::fabs(q.b_eq[i]) + mag);
        worst = v > worst ? v : worst;
      }
      EXPECT_LE(double(worst), 1e-12);
      // reported violation = the independent one, and it is > 0 (not optimal yet)
      std::vector<double> z(r->z.data(), r->z.data() + q.n), ye(r->y_eq.data(), r->y_eq.data() + q.n_eq),
          yi(r->y_in.data(), r->y_in.data() + q.n_in), yb(r->y_bnd.data(), r->y_bnd.data() + q.n);
      const KktResiduals kk = kktResiduals(q, z, ye, yi, yb);
      EXPECT_GT(double(kk.prim_abs), 0.0);
      EXPECT_NEAR(double(r->primal_residual), double(kk.prim_abs), 1e-9 * (1 + double(kk.prim_abs)));
      // the best iterate is dual feasible and stationary with its multipliers
      EXPECT_LE(double(kk.dual), 1e-12);
      EXPECT_LE(double(kk.stat), 1e-8);
    }
  }
}

TEST(QpApi, ZeroAllocationsPerSolve) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  const InstanceFile& f = file("wbcA_switch");
  const InstanceFile& h = file("wbcA_hard");
  auto s = std::make_unique<S69>();
  auto r = std::make_unique<R69>();
  auto p = std::make_unique<P69>();
  auto sh = std::make_unique<S109>();
  auto rh = std::make_unique<R109>();
  auto ph = std::make_unique<P109>();
  Settings st;
  st.cold_form = ColdForm::kRangeSpace;  // the J form: below
  for (int k = 0; k < 300; k += 7) {
    ASSERT_TRUE(toProblem(f.qps[k], *p));
    keel::test::AllocationGuard guard;
    s->solve(*p, st, *r);
    EXPECT_EQ(guard.count(), 0u) << "switch instance " << k;
  }
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(toProblem(h.qps[k], *ph));
    keel::test::AllocationGuard guard;
    EXPECT_EQ(sh->solve(*ph, st, *rh), Status::kOptimal);
    EXPECT_EQ(guard.count(), 0u) << "hard instance " << k;
  }
  Settings orth;
  orth.warm_start = false;
  orth.cold_form = ColdForm::kOrthogonal;
  for (int k = 5; k < 10; ++k) {
    ASSERT_TRUE(toProblem(h.qps[k], *ph));
    keel::test::AllocationGuard guard;
    EXPECT_EQ(sh->solve(*ph, orth, *rh), Status::kOptimal);
    EXPECT_EQ(guard.count(), 0u) << "hard instance " << k << ", J-form cold search";
    EXPECT_FALSE(rh->retried);
  }
}

TEST(QpApi, DeterministicBitwise) {
  const InstanceFile& f = file("wbcA_switch");
  auto a = std::make_unique<S69>();
  auto b = std::make_unique<S69>();
  auto ra = std::make_unique<R69>();
  auto rb = std::make_unique<R69>();
  auto p = std::make_unique<P69>();
  Settings st;
  for (int k = 140; k < 220; ++k) {
    ASSERT_TRUE(toProblem(f.qps[k], *p));
    a->solve(*p, st, *ra);
    b->solve(*p, st, *rb);
    EXPECT_EQ(std::memcmp(ra->z.data(), rb->z.data(), sizeof(double) * 59), 0) << k;
    EXPECT_EQ(std::memcmp(ra->y_in.data(), rb->y_in.data(), sizeof(double) * 69), 0) << k;
    EXPECT_EQ(ra->iterations, rb->iterations);
  }
}

TEST(QpApi, OrthogonalColdSearchIsDeterministicBitwise) {
  const InstanceFile& f = file("wbcA_hard");
  auto a = std::make_unique<S109>();
  auto b = std::make_unique<S109>();
  auto ra = std::make_unique<R109>();
  auto rb = std::make_unique<R109>();
  auto p = std::make_unique<P109>();
  Settings st;
  st.warm_start = false;
  st.cold_form = ColdForm::kOrthogonal;
  for (int k = 0; k < 100; k += 9) {
    ASSERT_TRUE(toProblem(f.qps[k], *p));
    ASSERT_EQ(a->solve(*p, st, *ra), Status::kOptimal);
    ASSERT_EQ(b->solve(*p, st, *rb), Status::kOptimal);
    EXPECT_EQ(std::memcmp(ra->z.data(), rb->z.data(), sizeof(double) * 59), 0) << k;
    EXPECT_EQ(std::memcmp(ra->y_in.data(), rb->y_in.data(), sizeof(double) * 109), 0) << k;
    EXPECT_EQ(ra->iterations, rb->iterations);
  }
}

TEST(QpApi, ActiveSetAndMultiplierSignsAreConsistent) {
  const InstanceFile& f = file("wbcA_switch");
  auto s = std::make_unique<S69>();
  auto r = std::make_unique<R69>();
  auto p = std::make_unique<P69>();
  for (int k = 0; k < 300; k += 11) {
    const DenseQp& q = f.qps[k];
    ASSERT_TRUE(toProblem(q, *p));
    ASSERT_EQ(s->solve(*p, Settings{}, *r), Status::kOptimal);
    int active = q.n_eq;
    for (int i = 0; i < q.n_in; ++i) {
      double cz = 0;
      for (int j = 0; j < q.n; ++j) cz += q.C[i * q.n + j] * r->z[j];
      const ActiveSide a = r->active_in[i];
      if (a == ActiveSide::kInactive) {
        EXPECT_EQ(r->y_in[i], 0.0);
        continue;
      }
      ++active;
      if (a == ActiveSide::kUpper) {
        EXPECT_GE(r->y_in[i], 0.0);
        EXPECT_NEAR(cz, q.u[i], 1e-8 * (1 + std::fabs(q.u[i])));
      } else if (a == ActiveSide::kLower) {
        EXPECT_LE(r->y_in[i], 0.0);
        EXPECT_NEAR(cz, q.l[i], 1e-8 * (1 + std::fabs(q.l[i])));
      } else {
        EXPECT_EQ(q.l[i], q.u[i]);
      }
    }
    EXPECT_LE(r->working_set_size, q.n);
    EXPECT_GE(r->working_set_size, active);  // bounds are all infinite here
  }
}

TEST(QpApi, FloatBuildSolvesTraj) {
  // Single precision (MCU build): same algorithm, tolerances floored at 64·ε_float.
  const InstanceFile& f = file("wbcA_traj");
  RefFile ref;
  std::string err;
  ASSERT_TRUE(readRefs(kDir + "/wbcA_traj_ref.bin", ref, &err)) << err;
  using SF = Solver<float, 59, 18, 69>;
  auto s = std::make_unique<SF>();
  auto p = std::make_unique<Problem<float, 59, 18, 69>>();
  auto r = std::make_unique<Result<float, 59, 18, 69>>();
  Settings st;
  st.tol_primal = 1e-5;
  st.cold_form = ColdForm::kRangeSpace;  // tick 0; the J form: below
  int optimal = 0;
  double worst = 0;
  for (int k = 0; k < 300; k += 10) {
    ASSERT_TRUE(toProblem(f.qps[k], *p));
    const Status stt = s->solve(*p, st, *r);
    optimal += stt == Status::kOptimal;
    for (int j = 0; j < 59; ++j)
      worst = std::max(worst, std::fabs(double(r->z[j]) - ref.recs[k].z[j]) / (1 + std::fabs(ref.recs[k].z[j])));
  }
  EXPECT_EQ(optimal, 30);
  EXPECT_LE(worst, 1e-3);
  std::printf("float: worst relative error %.3e\n", worst);
  // The same instances cold, with the J-form search (solver.hpp (10)).
  st.warm_start = false;
  st.cold_form = ColdForm::kOrthogonal;
  optimal = 0;
  worst = 0;
  for (int k = 0; k < 300; k += 10) {
    ASSERT_TRUE(toProblem(f.qps[k], *p));
    const Status stt = s->solve(*p, st, *r);
    optimal += stt == Status::kOptimal && !r->retried;
    for (int j = 0; j < 59; ++j)
      worst = std::max(worst, std::fabs(double(r->z[j]) - ref.recs[k].z[j]) / (1 + std::fabs(ref.recs[k].z[j])));
  }
  EXPECT_EQ(optimal, 30);
  EXPECT_LE(worst, 1e-3);
  std::printf("float, J-form cold: worst relative error %.3e\n", worst);
}

}  // namespace
}  // namespace keel::qp::test
