// keel-qp-bench, the user tool (host_tests/qp/README.md), run as users run it: exit status,
// summary, and the solution file it writes, read back and compared with the shared references
// (../shared/qp, FORMAT.md §3), not with the tool's own error column.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "fixture_io.hpp"

namespace {

using keel::qp::test::readRefs;
using keel::qp::test::RefFile;

struct ToolRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

ToolRun runTool(const std::string& args) {
  ToolRun r;
  const std::string cmd = std::string(KEEL_QP_BENCH) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, got);
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string fixture(const std::string& name) { return std::string(KEEL_QP_FIXTURES_DIR) + "/" + name; }

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// Runs the tool on wbcA_<family>.bin with its reference and `extra` options, writing the solutions
// to a fresh file, and reads that file and the reference back.
ToolRun runWithSolutions(const std::string& family, const std::string& extra, RefFile& got, RefFile& ref,
                         std::string& err) {
  const std::string out = ::testing::TempDir() + "keel_qp_bench_" + family + ".bin";
  std::remove(out.c_str());
  const std::string ref_path = fixture("wbcA_" + family + "_ref.bin");
  const ToolRun r = runTool(fixture("wbcA_" + family + ".bin") + " --ref " + ref_path + " " + extra + " --out " + out);
  if (!readRefs(out, got, &err) || !readRefs(ref_path, ref, &err)) got.recs.clear();
  return r;
}

TEST(QpBenchCli, SwitchWarmWritesSolutionsThatMatchTheReference) {
  RefFile got, ref;
  std::string err;
  const ToolRun r = runWithSolutions("switch", "--warm --reps 1 --quiet", got, ref, err);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "summary: 300 instances, warm")) << r.output;
  EXPECT_TRUE(contains(r.output, "failures 0")) << r.output;
  ASSERT_TRUE(err.empty()) << err;
  ASSERT_EQ(got.n, ref.n);
  ASSERT_EQ(got.n_eq, ref.n_eq);
  ASSERT_EQ(got.n_in, ref.n_in);
  ASSERT_EQ(got.recs.size(), ref.recs.size());
  double worst = 0;
  for (std::size_t k = 0; k < ref.recs.size(); ++k) {
    ASSERT_FALSE(got.recs[k].infeasible()) << "instance " << k;
    for (int j = 0; j < ref.n; ++j) worst = std::fmax(worst, std::fabs(got.recs[k].z[j] - ref.recs[k].z[j]));
    // the file's own columns: agree = max|z − z_ref| as written, the long-double KKT columns finite
    EXPECT_LE(got.recs[k].agree, 1e-6) << "instance " << k;
    EXPECT_TRUE(std::isfinite(got.recs[k].kkt_stat) && std::isfinite(got.recs[k].kkt_prim)) << "instance " << k;
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(QpBenchCli, InfeasibleFamilyIsReportedInfeasibleWithCertificates) {
  RefFile got, ref;
  std::string err;
  const ToolRun r = runWithSolutions("infeasible", "--reps 1 --quiet", got, ref, err);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "failures 0")) << r.output;
  ASSERT_TRUE(err.empty()) << err;
  ASSERT_EQ(got.recs.size(), ref.recs.size());
  int infeasible = 0;
  for (std::size_t k = 0; k < ref.recs.size(); ++k) {
    EXPECT_EQ(got.recs[k].infeasible(), ref.recs[k].infeasible()) << "instance " << k;
    if (!got.recs[k].infeasible()) continue;
    ++infeasible;
    // kkt_stat holds the certificate residual ‖Aᵀy‖∞ (σ(y) = −1), kkt_dual the wrong-side part
    EXPECT_LT(got.recs[k].kkt_stat, 1e-9) << "instance " << k;
    EXPECT_EQ(got.recs[k].kkt_dual, 0.0) << "instance " << k;
  }
  EXPECT_GT(infeasible, 0);
}

TEST(QpBenchCli, HardWithTheOrthogonalColdSearchMatchesTheReference) {
  // --cold-form orthogonal (solver.hpp (10)): every hard instance optimal, within FORMAT.md's
  // 1e-4 of the reference in the solution file the tool wrote.
  RefFile got, ref;
  std::string err;
  const ToolRun r = runWithSolutions("hard", "--cold-form orthogonal --reps 1 --quiet", got, ref, err);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "summary: 100 instances, cold")) << r.output;
  EXPECT_TRUE(contains(r.output, "failures 0")) << r.output;
  ASSERT_TRUE(err.empty()) << err;
  ASSERT_EQ(got.recs.size(), ref.recs.size());
  double worst = 0;
  for (std::size_t k = 0; k < ref.recs.size(); ++k) {
    ASSERT_FALSE(got.recs[k].infeasible()) << "instance " << k;
    for (int j = 0; j < ref.n; ++j) worst = std::fmax(worst, std::fabs(got.recs[k].z[j] - ref.recs[k].z[j]));
  }
  EXPECT_LE(worst, 1e-4);
}

TEST(QpBenchCli, IterationCapZeroFailsEveryHardInstanceAndSaysSo) {
  // hard needs 30–144 GI iterations per instance: with a cap of 0 none can be optimal, and the
  // tool must count each as a failure and exit 1 (not 0).
  const ToolRun r = runTool(fixture("wbcA_hard.bin") + " --ref " + fixture("wbcA_hard_ref.bin") +
                        " --max-iter 0 --reps 1 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "summary: 100 instances, cold")) << r.output;
  EXPECT_TRUE(contains(r.output, "failures 100")) << r.output;
}

TEST(QpBenchCli, BadArgumentsAreRefusedWithAMessage) {
  const std::string traj = fixture("wbcA_traj.bin");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"", "usage: keel-qp-bench"},
      {traj + " --max-iter abc", "--max-iter needs a whole number in [0, 1000000] (got \"abc\")"},
      {traj + " --max-iter -1", "--max-iter needs a whole number"},
      {traj + " --max-iter 10x", "--max-iter needs a whole number"},
      {traj + " --reps 0", "--reps needs a whole number in [1, 1000000] (got \"0\")"},
      {traj + " --reps", "usage: keel-qp-bench"},
      {traj + " --frobnicate", "usage: keel-qp-bench"},
      {traj + " " + traj, "usage: keel-qp-bench"},
      {"/nonexistent/keel.bin", "/nonexistent/keel.bin: cannot open"},
      {fixture("wbcA_traj_ref.bin"), "not a WBCQP02 file"},
      {traj + " --ref /nonexistent/ref.bin", "/nonexistent/ref.bin"},
      // variant B has 67 variables: its references do not fit variant A's instances
      {traj + " --ref " + fixture("wbcB_traj_ref.bin"), "sizes do not match"},
      {traj + " --cold-form qr", "--cold-form must be range or orthogonal, not 'qr'"},
      {traj + " --cold-form", "usage: keel-qp-bench"},
  };
  for (const Case& c : cases) {
    const ToolRun r = runTool(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << c.args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "summary:")) << c.args << "\n" << r.output;
  }
}

}  // namespace
