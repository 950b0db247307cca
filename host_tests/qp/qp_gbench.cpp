// Google Benchmark of Keel's QP solver on the shared WBC fixtures (one benchmark per family,
// cold and warm). Each iteration solves the next instance of the file in order (wrapping), so
// the warm benchmarks see consecutive ticks. Only solve() is timed (manual timing): the
// instance is copied into a cache-resident working Problem first. Run pinned and short:
//   taskset -c 1 keel_qp_gbench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"

namespace {

using namespace keel::qp;
using namespace keel::qp::test;

template <int N, int NE, int NI>
void solveFamily(benchmark::State& state, const char* name, bool warm, ColdForm form = ColdForm::kRangeSpace) {
  InstanceFile f;
  std::string err;
  if (!readInstances(std::string(KEEL_QP_FIXTURES_DIR) + "/" + name + ".bin", f, &err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  std::vector<std::unique_ptr<Problem<double, N, NE, NI>>> probs;
  for (const DenseQp& q : f.qps) {
    probs.push_back(std::make_unique<Problem<double, N, NE, NI>>());
    toProblem(q, *probs.back());
  }
  auto solver = std::make_unique<Solver<double, N, NE, NI>>();
  auto res = std::make_unique<Result<double, N, NE, NI>>();
  Settings st;
  st.warm_start = warm;
  st.cold_form = form;
  std::size_t k = 0;
  long failures = 0, iters = 0;
  auto work = std::make_unique<Problem<double, N, NE, NI>>();
  for (auto _ : state) {
    // The controller fills its Problem right before solve(): copy the instance (untimed) into
    // one working Problem so that it is cache-resident, then time solve() alone.
    *work = *probs[k];
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = solver->solve(*work, st, *res);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(res->z.data());
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    failures += s != Status::kOptimal && s != Status::kInfeasible;
    iters += res->iterations;
    if (++k == probs.size()) {
      k = 0;
      solver->resetWarmStart();  // the first tick of a pass starts cold, as in keel-qp-bench
    }
  }
  state.counters["failures"] = double(failures);
  state.counters["iter/solve"] = benchmark::Counter(double(iters), benchmark::Counter::kAvgIterations);
}

void BM_TrajA_Cold(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_traj", false); }
void BM_TrajA_Warm(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_traj", true); }
void BM_TrajB_Cold(benchmark::State& s) { solveFamily<67, 18, 29>(s, "wbcB_traj", false); }
void BM_TrajB_Warm(benchmark::State& s) { solveFamily<67, 18, 29>(s, "wbcB_traj", true); }
void BM_Switch_Cold(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_switch", false); }
void BM_Switch_Warm(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_switch", true); }
void BM_Single_Cold(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_single", false); }
void BM_Hard_Cold(benchmark::State& s) { solveFamily<59, 18, 109>(s, "wbcA_hard", false); }
void BM_Infeasible_Cold(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_infeasible", false); }
// The J-form cold search (Settings::cold_form, solver.hpp (10)).
constexpr ColdForm kJ = ColdForm::kOrthogonal;
void BM_TrajA_Cold_J(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_traj", false, kJ); }
void BM_Switch_Cold_J(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_switch", false, kJ); }
void BM_Hard_Cold_J(benchmark::State& s) { solveFamily<59, 18, 109>(s, "wbcA_hard", false, kJ); }
void BM_Infeasible_Cold_J(benchmark::State& s) { solveFamily<59, 18, 69>(s, "wbcA_infeasible", false, kJ); }

BENCHMARK(BM_TrajA_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_TrajA_Warm)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_TrajB_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_TrajB_Warm)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Switch_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Switch_Warm)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Single_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Hard_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Infeasible_Cold)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_TrajA_Cold_J)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Switch_Cold_J)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Hard_Cold_J)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Infeasible_Cold_J)->Unit(benchmark::kMicrosecond)->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
