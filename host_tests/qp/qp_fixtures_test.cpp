// The shared WBC QP families (../shared/qp, FORMAT.md): every feasible instance solved to
// max|z − z_ref| ≤ 1e-6 (1e-4 on `hard`, FORMAT.md §3.3) with scaled KKT residuals ≤ 1e-8
// computed independently in long double (kkt_check.hpp); every infeasible instance reported
// infeasible with a Farkas certificate that is checked; traj and switch also warm-started tick
// after tick. Every cold family again with the J-form cold search (Settings::cold_form =
// kOrthogonal, solver.hpp (10)), to the same tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"

namespace keel::qp::test {
namespace {

const std::string kDir = KEEL_QP_FIXTURES_DIR;

struct Family {
  const char* file;
  double ztol;
  bool warm;
};

template <int N, int NE, int NI>
void runFamily(const Family& fam, bool warm, ColdForm form = ColdForm::kRangeSpace) {
  InstanceFile f;
  RefFile ref;
  std::string err;
  ASSERT_TRUE(readInstances(kDir + "/" + fam.file + ".bin", f, &err)) << err;
  ASSERT_TRUE(readRefs(kDir + "/" + fam.file + "_ref.bin", ref, &err)) << err;
  ASSERT_EQ(ref.recs.size(), f.qps.size());
  auto solver = std::make_unique<Solver<double, N, NE, NI>>();
  auto prob = std::make_unique<Problem<double, N, NE, NI>>();
  auto res = std::make_unique<Result<double, N, NE, NI>>();
  Settings st;
  st.warm_start = warm;
  st.cold_form = form;
  int warm_used = 0;
  for (std::size_t k = 0; k < f.qps.size(); ++k) {
    SCOPED_TRACE(std::string(fam.file) + " instance " + std::to_string(k) + (warm ? " warm" : " cold"));
    ASSERT_TRUE(toProblem(f.qps[k], *prob));
    const Status s = solver->solve(*prob, st, *res);
    const RefRecord& rr = ref.recs[k];
    std::vector<double> z(res->z.data(), res->z.data() + f.n), ye(res->y_eq.data(), res->y_eq.data() + f.n_eq),
        yi(res->y_in.data(), res->y_in.data() + f.n_in), yb(res->y_bnd.data(), res->y_bnd.data() + f.n);
    if (rr.infeasible()) {
      ASSERT_EQ(s, Status::kInfeasible);
      const Certificate c = checkCertificate(f.qps[k], ye, yi, yb);
      EXPECT_NEAR(double(c.sigma), -1.0, 1e-9);
      EXPECT_EQ(double(c.wrong_side), 0.0);
      // No feasible z with ‖z‖₁ ≤ 1e9 (|ddq| ≤ 225, |f| ≤ 613 on every family: ‖z‖₁ < 2e4).
      EXPECT_TRUE(c.proves(1e9)) << "certificate residual " << double(c.residual);
      continue;
    }
    ASSERT_EQ(s, Status::kOptimal) << toString(s);
    double e = 0;
    for (int j = 0; j < f.n; ++j) e = std::max(e, std::fabs(z[j] - rr.z[j]));
    EXPECT_LE(e, fam.ztol);
    const KktResiduals r = kktResiduals(f.qps[k], z, ye, yi, yb);
    EXPECT_LE(double(r.stat), 1e-8);
    EXPECT_LE(double(r.prim), 1e-8);
    EXPECT_LE(double(r.dual), 1e-8);
    EXPECT_LE(double(r.comp), 1e-8);
    // The solver's own residuals agree with the independent ones.
    EXPECT_NEAR(double(res->primal_residual), double(r.prim_abs), 1e-9 + 1e-6 * double(r.prim_abs));
    EXPECT_LE(double(res->dual_residual), 1e-6 * (1 + double(r.stat_abs) * 1e6));
    warm_used += res->warm_started;
  }
  if (warm) EXPECT_EQ(warm_used, int(f.qps.size()) - 1);
}

TEST(QpFixtures, TrajACold) { runFamily<59, 18, 69>({"wbcA_traj", 1e-6, false}, false); }
TEST(QpFixtures, TrajAWarm) { runFamily<59, 18, 69>({"wbcA_traj", 1e-6, true}, true); }
TEST(QpFixtures, TrajBCold) { runFamily<67, 18, 29>({"wbcB_traj", 1e-6, false}, false); }
TEST(QpFixtures, TrajBWarm) { runFamily<67, 18, 29>({"wbcB_traj", 1e-6, true}, true); }
TEST(QpFixtures, SwitchCold) { runFamily<59, 18, 69>({"wbcA_switch", 1e-6, false}, false); }
TEST(QpFixtures, SwitchWarm) { runFamily<59, 18, 69>({"wbcA_switch", 1e-6, true}, true); }
TEST(QpFixtures, SingleCold) { runFamily<59, 18, 69>({"wbcA_single", 1e-6, false}, false); }
TEST(QpFixtures, HardCold) { runFamily<59, 18, 109>({"wbcA_hard", 1e-4, false}, false); }
TEST(QpFixtures, InfeasibleCold) { runFamily<59, 18, 69>({"wbcA_infeasible", 0, false}, false); }
// One capacity for every layout (run-time sizes below capacity): the controller's use.
TEST(QpFixtures, TrajABigCapacity) { runFamily<67, 18, 109>({"wbcA_traj", 1e-6, true}, true); }
TEST(QpFixtures, TrajBBigCapacity) { runFamily<67, 18, 109>({"wbcB_traj", 1e-6, true}, true); }

constexpr ColdForm kJ = ColdForm::kOrthogonal;
TEST(QpFixturesOrthogonal, TrajACold) { runFamily<59, 18, 69>({"wbcA_traj", 1e-6, false}, false, kJ); }
TEST(QpFixturesOrthogonal, TrajAWarm) { runFamily<59, 18, 69>({"wbcA_traj", 1e-6, true}, true, kJ); }
TEST(QpFixturesOrthogonal, TrajBCold) { runFamily<67, 18, 29>({"wbcB_traj", 1e-6, false}, false, kJ); }
TEST(QpFixturesOrthogonal, SwitchCold) { runFamily<59, 18, 69>({"wbcA_switch", 1e-6, false}, false, kJ); }
TEST(QpFixturesOrthogonal, SingleCold) { runFamily<59, 18, 69>({"wbcA_single", 1e-6, false}, false, kJ); }
TEST(QpFixturesOrthogonal, HardCold) { runFamily<59, 18, 109>({"wbcA_hard", 1e-4, false}, false, kJ); }
TEST(QpFixturesOrthogonal, InfeasibleCold) { runFamily<59, 18, 69>({"wbcA_infeasible", 0, false}, false, kJ); }
TEST(QpFixturesOrthogonal, TrajABigCapacity) { runFamily<67, 18, 109>({"wbcA_traj", 1e-6, false}, false, kJ); }

}  // namespace
}  // namespace keel::qp::test
