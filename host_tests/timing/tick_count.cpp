// keel_g1_tick_count: the deterministic instruction-count gate of the G1 controller tick (issue 5).
//
//   keel_g1_tick_count gate <budgets.txt> <work dir> <isa>   run by CTest: runs itself under
//       env -i valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no, reads the dumps,
//       checks the budgets and the worst-case bound; exit 0 = pass
//   keel_g1_tick_count measure                          (what runs under valgrind)
//   keel_g1_tick_count report <measure log> <marks> <budgets.txt> <isa>   a cross build (aarch64): the same
//       regions counted under qemu-user by the keel_qemu_insn plugin (qemu_insn_plugin.c; target
//       keel_aarch64_tick_count): the counts, the bound and the ratio to the host's budgets —
//       a measurement, not a gate (the run takes ~2 min under QEMU)
//
// Measured ticks (callgrind Ir = instructions executed, exactly repeatable under env -i):
//   double_support, single_support, contact_switch — the worst tick of each kind of the 10 s
//     synthetic sequence (g1_workload.hpp), "worst" = most QP iterations (first on a tie): the
//     rest of a tick is a fixed sequence of fixed-size loops, so its cost varies only through
//     the QP's iterations and the (bounded) active-set sizes; warm-started as in operation;
//   forced_cap — the contact-switch tick's state, QP cold-started (empty working set, the most
//     iterations a real tick can need) with its iteration cap set one below what that solve needs,
//     so the solver stops at the cap (kIterationLimit) and the controller takes its fallback;
//   at_cap — not budgeted, checked against the bound: the double-support tick's state made
//     infeasible (μ = 0, torque limits at 0.5 %), QP cold at the controller's own cap, which it
//     runs to (its infeasibility certificate needs more iterations), with larger working sets
//     than any feasible tick: the tick at the cap itself, and a calibration of c there.
// Each is one call of Controller::tick(q, v) (model update, assembly, QP, torques), the
// references already applied.
//
// Budgets (budgets.txt, "<name> <avx2> <baseline>" per line: one column per instruction set of
// the QP solver, the controller and the generated dynamics — KEEL_ARCH_FLAGS, cmake/KeelRobot.cmake;
// <isa> names the column, CMake passes the one this build uses): the gate fails when a count
// exceeds its budget by more than 5 %. Budgets are only ever lowered: when a change makes a tick
// cheaper, lower its budget in the same commit (the gate prints a hint below 90 %); never raise
// one to make the gate pass — find what got slower.
//
// Worst-case bound (printed, and checked against every measured tick):
//   T_max(cap) = F + cap · c + E  instructions, where
//   F = max over the tick kinds of the tick with the QP capped at 0 iterations (warm and cold):
//       model update, assembly, QP set-up (Cholesky of the 35×35 block, row packing, the
//       equality block and the warm working set factorised), fallback torques;
//   c = max over calibration solves of the cost of one more GI iteration: the double- and
//       single-support ticks re-solved cold with caps k = 0 … N−1 (N the iterations the cold
//       solve needs), and the infeasible at_cap state with caps k = 0 … cap−1,
//       c = max_k [Ir(k) − Ir(k−1)];
//   E = max over the same solves of Ir(unlimited) − Ir(N − 1): the last iteration, the final
//       refinement and the inverse dynamics of a completed tick.
// Why one iteration's cost is bounded (solver.hpp): one GI step scans every row once
// (≤ n_eq + n_in + n = 18 + 77 + 59 rows, O(nnz) each), computes the step in the range space
// (O(m²), m ≤ 59 the working-set size) and updates the Cholesky factor of S by one appended
// column or one Givens sweep (O(m²)); every loop has a capacity as its trip count bound, so the
// per-iteration count is bounded by a constant; the calibration measures it on real WBC
// problems at the working-set sizes these ticks reach (the bound is empirical in m: a tick
// whose working set grows beyond the calibrated sizes could cost more per iteration — the
// check on forced_cap, a different problem than the calibration ones, guards that).
#include <sys/stat.h>
#include <unistd.h>

#if KEEL_TICK_COUNT_QEMU
// Cross build: no valgrind; the regions are delimited by countMark() only.
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_TOGGLE_COLLECT
#define CALLGRIND_DUMP_STATS_AT(name) ((void)(name))
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#else
#include <valgrind/callgrind.h>
#endif

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "g1_workload.hpp"

namespace {

using namespace keel::timing;
using Ctrl = G1Controller<>;
using Vq = Eigen::Matrix<double, kNq, 1>;
using Vv = Eigen::Matrix<double, kNv, 1>;

/// A point the keel_qemu_insn plugin counts at (qemu_insn_plugin.c): on aarch64 the
/// architectural no-op HINT #100 (0xD5032C9F); elsewhere an empty call. Not inlined, so every
/// mark is the same two-instruction block (`hint #100; ret`).
[[gnu::noinline]] void countMark() {
#if defined(__aarch64__)
  asm volatile("hint #100" ::: "memory");
#else
  asm volatile("" ::: "memory");
#endif
}
int g_marks = 0;  ///< countMark() calls so far (the plugin numbers its marks the same way)

/// One measured region: Ir counted around exactly one tick (callgrind), and between two marks
/// (QEMU plugin). The region line names both marks' ordinals.
void measureTick(Ctrl& c, const G1Input& in, const char* name) {
  const Eigen::Map<const Vq> q(in.q);
  const Eigen::Map<const Vv> v(in.v);
  const Vq qq = q;
  const Vv vv = v;
  CALLGRIND_ZERO_STATS;
  const int m0 = g_marks++;
  countMark();  // outside callgrind's collection: the host counts are the tick's alone
  CALLGRIND_TOGGLE_COLLECT;
  const auto& out = c.tick(qq, vv);
  CALLGRIND_TOGGLE_COLLECT;
  const int m1 = g_marks++;
  countMark();
  CALLGRIND_DUMP_STATS_AT(name);
  std::printf("region %s iterations %d status %s qp %s marks %d %d\n", name, out.qp_iterations,
              keel::wbc::toString(out.status), keel::qp::toString(out.qp_status), m0, m1);
}

int untimedIterations(Ctrl& scratch, const Ctrl& snap, const G1Input& in, bool warm, int cap, keel::qp::Status* st) {
  scratch = snap;
  scratch.qp_settings.warm_start = warm;
  scratch.qp_settings.max_iter = cap;
  const Eigen::Map<const Vq> q(in.q);
  const Eigen::Map<const Vv> v(in.v);
  const auto& out = scratch.tick(q, v);
  if (st) *st = out.qp_status;
  return out.qp_iterations;
}

int measure() {
  auto gen = std::make_unique<SyntheticG1>();
  auto ctrl = std::make_unique<Ctrl>();
  auto snap = std::make_unique<Ctrl>();
  auto scratch = std::make_unique<Ctrl>();
  configureG1(*ctrl, gen->q0);
  {  // the marks' own cost (report subtracts it): two marks around nothing
    const int m0 = g_marks++;
    countMark();
    const int m1 = g_marks++;
    countMark();
    std::printf("empty marks %d %d\n", m0, m1);
  }
  const int cap_default = std::min(ctrl->qp_settings.max_iter, Ctrl::Formulation::Solver::kMaxIterations);
  // Pass 1: find the worst tick of each kind (most QP iterations).
  long worst[3] = {-1, -1, -1};
  int worst_it[3] = {-1, -1, -1};
  G1Input in;
  for (long k = 0; k < SyntheticG1::kSyntheticTicks; ++k) {
    gen->input(k, in);
    applyRefs(*ctrl, in.r);
    const int kind = static_cast<int>(classify(*ctrl));
    const Eigen::Map<const Vq> q(in.q);
    const Eigen::Map<const Vv> v(in.v);
    const auto& out = ctrl->tick(q, v);
    if (out.qp_iterations > worst_it[kind]) {
      worst_it[kind] = out.qp_iterations;
      worst[kind] = k;
    }
  }
  std::printf("cap %d\n", cap_default);
  // Pass 2: the same run on a fresh controller, measuring at the selected ticks.
  *ctrl = Ctrl();
  configureG1(*ctrl, gen->q0);
  const long last = std::max(worst[0], std::max(worst[1], worst[2]));
  for (long k = 0; k <= last; ++k) {
    gen->input(k, in);
    applyRefs(*ctrl, in.r);
    const int kind = static_cast<int>(classify(*ctrl));
    const bool selected = k == worst[kind];
    if (!selected) {
      const Eigen::Map<const Vq> q(in.q);
      const Eigen::Map<const Vv> v(in.v);
      ctrl->tick(q, v);
      continue;
    }
    const char* kname = toString(static_cast<TickKind>(kind));
    std::printf("select %s tick %ld\n", kname, k);
    *snap = *ctrl;
    CALLGRIND_START_INSTRUMENTATION;
    measureTick(*ctrl, in, kname);  // the real tick of the run
    char name[64];
    // fixed cost: QP capped at 0 iterations, warm and cold
    for (int warm = 0; warm < 2; ++warm) {
      *scratch = *snap;
      scratch->qp_settings.max_iter = 0;
      scratch->qp_settings.warm_start = warm != 0;
      std::snprintf(name, sizeof name, "fixed_%s_%s", kname, warm ? "warm" : "cold");
      measureTick(*scratch, in, name);
    }
    keel::qp::Status st;
    const int n_cold = untimedIterations(*scratch, *snap, in, false, cap_default, &st);
    std::printf("cold %s iterations %d status %s\n", kname, n_cold, keel::qp::toString(st));
    if (kind != static_cast<int>(TickKind::kContactSwitch)) {
      // calibration: one more iteration at a time
      for (int cap = 0; cap < n_cold; ++cap) {
        *scratch = *snap;
        scratch->qp_settings.warm_start = false;
        scratch->qp_settings.max_iter = cap;
        std::snprintf(name, sizeof name, "cal_%s_%d", kname, cap);
        measureTick(*scratch, in, name);
      }
      *scratch = *snap;
      scratch->qp_settings.warm_start = false;
      std::snprintf(name, sizeof name, "calfull_%s_%d", kname, n_cold);
      measureTick(*scratch, in, name);
    } else {
      *scratch = *snap;
      scratch->qp_settings.warm_start = false;
      scratch->qp_settings.max_iter = n_cold > 1 ? n_cold - 1 : 1;
      measureTick(*scratch, in, "forced_cap");
    }
    if (kind == static_cast<int>(TickKind::kDoubleSupport)) {
      // A tick that runs the QP to the controller's cap itself: this state made infeasible
      // (μ = 0, torque limits at 0.5 %; G1Stance.QpFallbackOnIterationCapAndInfeasibility's
      // variant 0), cold, so GI adds rows until the cap (its certificate needs more), with
      // working sets larger than the feasible ticks reach. Calibrated one iteration at a time
      // like the others (its increments enter c), then measured at the cap ("at_cap").
      auto infeasible = [&](Ctrl& s) {
        s = *snap;
        makeQpInfeasible(s);
      };
      for (int cap = 0; cap < cap_default; ++cap) {
        infeasible(*scratch);
        scratch->qp_settings.max_iter = cap;
        std::snprintf(name, sizeof name, "cal_infeasible_%d", cap);
        measureTick(*scratch, in, name);
      }
      infeasible(*scratch);  // at the controller's cap
      measureTick(*scratch, in, "at_cap");
    }
    CALLGRIND_STOP_INSTRUMENTATION;
  }
  return 0;
}

/// Ir of every dump in dir (callgrind.out.N files), by the client-request name.
std::map<std::string, std::uint64_t> readDumps(const std::string& dir, int n_max) {
  std::map<std::string, std::uint64_t> r;
  for (int i = 1; i <= n_max; ++i) {
    std::ifstream f(dir + "/cg.out." + std::to_string(i));
    if (!f) break;
    std::string line, name;
    std::uint64_t total = 0;
    bool have = false;
    while (std::getline(f, line)) {
      const std::string trig = "desc: Trigger: Client Request: ";
      if (line.compare(0, trig.size(), trig) == 0) name = line.substr(trig.size());
      if (line.compare(0, 8, "totals: ") == 0) {
        total = std::strtoull(line.c_str() + 8, nullptr, 10);
        have = true;
      }
    }
    if (!name.empty() && have) r[name] = total;
  }
  return r;
}

int evaluate(std::map<std::string, std::uint64_t> ir, const std::string& log, const std::string& budgets_path,
             const std::string& isa, int column);

int gate(const char* self, const std::string& budgets_path, const std::string& dir, const std::string& isa) {
  // The budget column, checked before the (40 s) measurement.
  const int column = isa == "avx2" ? 0 : isa == "baseline" ? 1 : -1;
  if (column < 0) {
    std::printf("FAIL: unknown instruction set '%s' (avx2 or baseline)\n", isa.c_str());
    return 1;
  }
  ::mkdir(dir.c_str(), 0755);
  std::system(("rm -f '" + dir + "'/cg.out*").c_str());
  const std::string log = dir + "/measure.txt";
  const std::string cmd = "env -i /usr/bin/valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no "
                          "--callgrind-out-file='" + dir + "/cg.out' '" + std::string(self) + "' measure > '" + log +
                          "' 2> '" + dir + "/valgrind.txt'";
  std::printf("running: %s\n", cmd.c_str());
  std::fflush(stdout);
  if (std::system(cmd.c_str()) != 0) {
    std::printf("FAIL: valgrind run failed (see %s/valgrind.txt)\n", dir.c_str());
    return 1;
  }
  return evaluate(readDumps(dir, 10000), log, budgets_path, isa, column);
}

/// The measured regions against the bound and (column ≥ 0) the budgets: exit status 0 = pass.
/// log: the measure run's output (region lines: iterations; the cap).
int evaluate(std::map<std::string, std::uint64_t> ir, const std::string& log, const std::string& budgets_path,
             const std::string& isa, int column) {
  std::map<std::string, int> iters;
  std::map<std::string, std::string> qp_status;  // the QP's status per region
  int cap = 0;
  {
    std::ifstream f(log);
    std::string line;
    while (std::getline(f, line)) {
      std::istringstream is(line);
      std::string w, name, kw;
      is >> w;
      if (w == "region") {
        int it;
        std::string kst, st, kqp, qst;
        is >> name >> kw >> it >> kst >> st >> kqp >> qst;
        iters[name] = it;
        qp_status[name] = qst;
      } else if (w == "cap") {
        is >> cap;
      }
      std::printf("  %s\n", line.c_str());
    }
  }
  bool ok = true;
  const char* kinds[3] = {"double_support", "single_support", "contact_switch"};
  for (const char* k : kinds)
    if (!ir.count(k)) {
      std::printf("FAIL: no measurement for %s\n", k);
      ok = false;
    }
  for (const char* k : {"forced_cap", "at_cap"})
    if (!ir.count(k)) {
      std::printf("FAIL: no %s measurement\n", k);
      ok = false;
    }
  if (!ok) return 1;
  // Bound.
  std::uint64_t F = 0, c = 0, E = 0;
  for (const auto& kv : ir)
    if (kv.first.compare(0, 6, "fixed_") == 0 || (kv.first.compare(0, 4, "cal_") == 0 && kv.first.size() > 2 &&
                                                   kv.first.substr(kv.first.size() - 2) == "_0"))
      F = std::max(F, kv.second);
  const char* calibrated[4] = {"double_support", "single_support", "contact_switch", "infeasible"};
  for (const char* k : calibrated) {
    const std::string base = std::string("cal_") + k + "_";
    int n = 0;
    while (ir.count(base + std::to_string(n))) ++n;
    std::uint64_t ck = 0;  // this calibration's largest increment
    for (int i = 1; i < n; ++i) {
      const std::uint64_t a = ir[base + std::to_string(i)], b = ir[base + std::to_string(i - 1)];
      if (a > b) ck = std::max(ck, a - b);
    }
    c = std::max(c, ck);
    const std::string full = std::string("calfull_") + k + "_" + std::to_string(n);
    if (n > 0 && ir.count(full)) {
      const std::uint64_t last_capped = ir[base + std::to_string(n - 1)];
      if (ir[full] > last_capped) E = std::max(E, ir[full] - last_capped);
      std::printf("calibration %s: cold solve %d iterations, capped 0: %" PRIu64 ", full: %" PRIu64
                  ", largest step %" PRIu64 "\n",
                  k, n, ir[base + "0"], ir[full], ck);
    } else if (n > 0) {
      std::printf("calibration %s: capped 0 … %d: %" PRIu64 " … %" PRIu64 ", largest step %" PRIu64 "\n", k, n - 1,
                  ir[base + "0"], ir[base + std::to_string(n - 1)], ck);
    }
  }
  if (c == 0) {
    std::printf("FAIL: no per-iteration calibration\n");
    return 1;
  }
  std::printf("\nworst-case bound: T_max(cap) = F + cap*c + E, F = %" PRIu64 ", c = %" PRIu64 " per GI iteration, E = %" PRIu64
              "\n",
              F, c, E);
  const std::uint64_t tmax = F + std::uint64_t(cap) * c + E;
  std::printf("  at the controller's iteration cap %d: T_max = %" PRIu64 " instructions\n", cap, tmax);
  for (int k : {5, 10, 20, 50}) std::printf("  at cap %d: %" PRIu64 "\n", k, F + std::uint64_t(k) * c + E);
  // Budgets, both host columns: the gate checks its own, the report (column < 0) compares with both.
  std::map<std::string, std::uint64_t> budget_avx2, budget_base;
  {
    std::ifstream f(budgets_path);
    if (!f) {
      std::printf("FAIL: cannot read %s\n", budgets_path.c_str());
      return 1;
    }
    if (column >= 0)
      std::printf("budgets: column %s of %s\n", isa.c_str(), budgets_path.c_str());
    else
      std::printf("%s: no budgets (not a gate); ratios to the host's columns of %s\n", isa.c_str(),
                  budgets_path.c_str());
    std::string line;
    while (std::getline(f, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream is(line);
      std::string name;
      std::uint64_t b[2];
      if (!(is >> name >> b[0] >> b[1])) {
        std::printf("FAIL: %s: expected '<name> <avx2> <baseline>', got '%s'\n", budgets_path.c_str(), line.c_str());
        return 1;
      }
      budget_avx2[name] = b[0];
      budget_base[name] = b[1];
    }
  }
  if (column >= 0)
    std::printf("\n%-16s %12s %6s %12s %12s %8s\n", "tick", "Ir", "iters", "bound(iters)", "budget", "ratio");
  else
    std::printf("\n%-16s %12s %6s %12s %12s %8s %12s %8s\n", "tick", "instructions", "iters", "bound(iters)",
                "x86 avx2", "ratio", "x86 base", "ratio");
  const char* gated[4] = {"double_support", "single_support", "contact_switch", "forced_cap"};
  for (const char* g : gated) {
    const std::uint64_t x = ir[g];
    const int it = iters.count(g) ? iters[g] : 0;
    const std::uint64_t bound = F + std::uint64_t(it) * c + E;
    const std::uint64_t b0 = budget_avx2[g], b1 = budget_base[g];
    const std::uint64_t b = column == 0 ? b0 : b1;  // the gate's column
    const double ratio = b ? double(x) / double(b) : 0.0;
    if (column < 0)
      std::printf("%-16s %12" PRIu64 " %6d %12" PRIu64 " %12" PRIu64 " %8.3f %12" PRIu64 " %8.3f\n", g, x, it, bound, b0,
                  b0 ? double(x) / double(b0) : 0.0, b1, b1 ? double(x) / double(b1) : 0.0);
    else
      std::printf("%-16s %12" PRIu64 " %6d %12" PRIu64 " %12" PRIu64 " %8.3f\n", g, x, it, bound, b, ratio);
    if (x > bound) {
      std::printf("FAIL: %s costs more than the bound F + %d*c + E\n", g, it);
      ok = false;
    }
    if (column < 0) {  // report: no budgets, but a count must exist
      if (x == 0) {
        std::printf("FAIL: %s counted 0 instructions\n", g);
        ok = false;
      }
      continue;
    }
    if (x > tmax) {
      std::printf("FAIL: %s above T_max(cap)\n", g);
      ok = false;
    }
    if (!b) {
      std::printf("FAIL: no budget for %s in %s\n", g, budgets_path.c_str());
      ok = false;
    } else if (double(x) > 1.05 * double(b)) {
      std::printf("FAIL: %s is %.1f %% over its budget (limit 5 %%)\n", g, 100.0 * (ratio - 1.0));
      ok = false;
    } else if (double(x) < 0.9 * double(b)) {
      std::printf("note: %s is %.1f %% under its budget: lower the budget to %" PRIu64 "\n", g, 100.0 * (1.0 - ratio), x);
    }
  }
  // The tick at the controller's cap itself (measure(): an infeasible state, cold): it must have
  // stopped at the cap and cost no more than T_max(cap).
  {
    const std::uint64_t x = ir["at_cap"];
    const int it = iters.count("at_cap") ? iters["at_cap"] : -1;
    std::printf("\nat_cap (the QP run to the controller's cap %d): %d iterations, QP %s, %" PRIu64
                " instructions, T_max(cap) %" PRIu64 " (ratio %.3f)\n",
                cap, it, qp_status["at_cap"].c_str(), x, tmax, tmax ? double(x) / double(tmax) : 0.0);
    if (it != cap || qp_status["at_cap"] != "iteration_limit") {
      std::printf("FAIL: at_cap did not stop at the cap (%d iterations, QP %s)\n", it, qp_status["at_cap"].c_str());
      ok = false;
    }
    if (x > tmax) {
      std::printf("FAIL: at_cap costs more than T_max(cap)\n");
      ok = false;
    }
  }
  // The deadline: T_max at the controller's cap within the instruction budget of one period
  // (instruction_budgets.txt deadline_tmax; a requirement, not a measurement: it is not lowered
  // with the counts). The largest cap that fits is printed beside it.
  {
    const std::uint64_t d0 = budget_avx2["deadline_tmax"], d1 = budget_base["deadline_tmax"];
    auto fits = [&](std::uint64_t d) -> long long {
      return d > F + E ? static_cast<long long>((d - F - E) / c) : -1;
    };
    if (column < 0) {
      std::printf("\ndeadline: T_max(%d) = %" PRIu64 " against the host's deadline_tmax %" PRIu64 " / %" PRIu64
                  " (ratio %.3f / %.3f; largest cap within it %lld / %lld)\n",
                  cap, tmax, d0, d1, d0 ? double(tmax) / double(d0) : 0.0, d1 ? double(tmax) / double(d1) : 0.0,
                  fits(d0), fits(d1));
    } else {
      const std::uint64_t d = column == 0 ? d0 : d1;
      if (!d) {
        std::printf("FAIL: no deadline_tmax in %s\n", budgets_path.c_str());
        ok = false;
      } else {
        std::printf("\ndeadline: T_max(%d) = %" PRIu64 " <= deadline_tmax %" PRIu64 " (ratio %.3f; the largest cap "
                    "within it is %lld)\n",
                    cap, tmax, d, double(tmax) / double(d), fits(d));
        if (tmax > d) {
          std::printf("FAIL: at the controller's QP cap %d the tick's bound T_max exceeds deadline_tmax: lower the cap "
                      "(keel::wbc::kControllerQpIterationCap) or make the tick cheaper\n",
                      cap);
          ok = false;
        }
      }
    }
  }
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

/// Cross build: the regions of a measure run under qemu-user with the keel_qemu_insn plugin.
/// log: the program's output (region lines with their marks' ordinals); marks: the plugin's
/// "mark <ordinal> <count>" lines. A region's count is the difference of its two marks minus
/// that of the empty region (the marks' own cost).
int report(const std::string& log, const std::string& marks_path, const std::string& budgets_path,
           const std::string& isa) {
  std::map<long, std::uint64_t> mark;
  {
    std::ifstream f(marks_path);
    std::string line;
    while (std::getline(f, line)) {
      std::istringstream is(line);
      std::string w;
      long k;
      std::uint64_t n;
      if (is >> w >> k >> n && w == "mark") mark[k] = n;
    }
  }
  if (mark.empty()) {
    std::printf("FAIL: no marks in %s (was the program run under the keel_qemu_insn plugin?)\n", marks_path.c_str());
    return 1;
  }
  auto between = [&](long a, long b, std::uint64_t* out) {
    if (!mark.count(a) || !mark.count(b) || mark[b] < mark[a]) return false;
    *out = mark[b] - mark[a];
    return true;
  };
  std::map<std::string, std::uint64_t> ir;
  std::uint64_t empty = 0;
  bool have_empty = false;
  {
    std::ifstream f(log);
    if (!f) {
      std::printf("FAIL: cannot read %s\n", log.c_str());
      return 1;
    }
    std::string line;
    while (std::getline(f, line)) {
      std::istringstream is(line);
      std::string w, name, tok;
      is >> w;
      if (w == "empty") {
        long a, b;
        if (is >> tok >> a >> b) have_empty = between(a, b, &empty);
        continue;
      }
      if (w != "region") continue;
      is >> name;
      long a = -1, b = -1;
      while (is >> tok)
        if (tok == "marks") is >> a >> b;
      std::uint64_t n;
      if (!between(a, b, &n) || !have_empty || n < empty) {
        std::printf("FAIL: region %s: marks %ld %ld not found or before the empty region\n", name.c_str(), a, b);
        return 1;
      }
      ir[name] = n - empty;
    }
  }
  std::printf("%zu regions; the marks' own cost (empty region): %" PRIu64 " instructions, subtracted\n", ir.size(),
              empty);
  return evaluate(ir, log, budgets_path, isa, -1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "measure") == 0) return measure();
  if (argc == 5 && std::strcmp(argv[1], "gate") == 0) {
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return 2;
    self[n] = 0;
    return gate(self, argv[2], argv[3], argv[4]);
  }
  if (argc == 6 && std::strcmp(argv[1], "report") == 0) return report(argv[2], argv[3], argv[4], argv[5]);
  std::fprintf(stderr,
               "usage: keel_g1_tick_count gate <budgets.txt> <work dir> <avx2|baseline> | measure | report <measure log> "
               "<marks> <budgets.txt> <isa name>\n");
  return 2;
}
