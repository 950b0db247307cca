// keel-qp-bench: solve every instance of a WBCQP02 file with Keel's QP solver.
//
//   keel-qp-bench FILE [--ref REFFILE] [--warm] [--max-iter N] [--out SOLUTIONS]
//                 [--reps K] [--cold-form range|orthogonal] [--quiet]
//
// --cold-form: the search of a cold solve (keel::qp::ColdForm, solver.hpp (10)); the default is
// the library's, orthogonal (the J form).
// Per instance: status, iterations, time (best of K passes, default 7, each pass restarting from
// the same solver state, so --warm times tick k warm-started from the solution of tick k−1),
// error max|z − z_ref| when --ref is given. Summary: median / p99 / max µs, failures (a status
// other than optimal on a feasible reference or other than infeasible on an infeasible one), and
// the max error against the reference. --out writes the solutions in the WBCREF1 layout
// (FORMAT.md §3): z, y_eq, y_in, y_bnd, obj, kkt_stat, kkt_prim, kkt_dual (long double checks
// of our own answer), agree = max|z − z_ref| (NaN without --ref). Infeasible answers store
// NaN in z/obj/agree and the Farkas certificate in y.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli_number.hpp"
#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"

namespace {

using namespace keel::qp;
using namespace keel::qp::test;

struct Options {
  std::string file, ref, out;
  bool warm = false, quiet = false;
  ColdForm cold_form = Settings{}.cold_form;  // the library's default (orthogonal)
  int max_iter = -1, reps = 7;
};

void usage() {
  std::fprintf(stderr,
               "usage: keel-qp-bench FILE [--ref REFFILE] [--warm] [--max-iter N] [--out SOLUTIONS]"
               " [--reps K] [--cold-form range|orthogonal] [--quiet]\n");
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(p * v.size())) - 1;
  return v[std::min(k, v.size() - 1)];
}

template <int N, int NE, int NI>
int run(const Options& o, const InstanceFile& f, const RefFile* ref) {
  using S = Solver<double, N, NE, NI>;
  using P = Problem<double, N, NE, NI>;
  using R = Result<double, N, NE, NI>;
  auto solver = std::make_unique<S>();
  auto work = std::make_unique<S>();
  auto prob = std::make_unique<P>();
  auto res = std::make_unique<R>();
  Settings st;
  st.warm_start = o.warm;
  st.cold_form = o.cold_form;
  if (o.max_iter >= 0) st.max_iter = o.max_iter;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RefFile outrefs;
  outrefs.n = f.n;
  outrefs.n_eq = f.n_eq;
  outrefs.n_in = f.n_in;
  std::vector<double> times;
  int failures = 0;
  double maxerr = 0;
  long double maxkkt = 0;
  int iters_max = 0;
  long long iters_sum = 0;
  if (!o.quiet) std::printf("%5s %-18s %5s %9s %11s %11s\n", "inst", "status", "iter", "us", "err", "kkt");
  for (std::size_t k = 0; k < f.qps.size(); ++k) {
    toProblem(f.qps[k], *prob);
    if (!o.warm) solver->resetWarmStart();
    double best = 1e300;
    for (int rep = 0; rep < o.reps; ++rep) {
      *work = *solver;
      const auto t0 = std::chrono::steady_clock::now();
      work->solve(*prob, st, *res);
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    *solver = *work;
    times.push_back(best);
    iters_max = std::max(iters_max, res->iterations);
    iters_sum += res->iterations;
    const int n = f.n;
    RefRecord rec;
    rec.z.assign(res->z.data(), res->z.data() + n);
    rec.y_eq.assign(res->y_eq.data(), res->y_eq.data() + f.n_eq);
    rec.y_in.assign(res->y_in.data(), res->y_in.data() + f.n_in);
    rec.y_bnd.assign(res->y_bnd.data(), res->y_bnd.data() + n);
    const bool infeasible = res->status == Status::kInfeasible;
    double err = nan;
    long double kkt = 0;
    if (infeasible) {
      const Certificate c = checkCertificate(f.qps[k], rec.y_eq, rec.y_in, rec.y_bnd);
      rec.z.assign(n, nan);
      rec.obj = nan;
      rec.kkt_stat = double(c.residual);
      rec.kkt_prim = nan;
      rec.kkt_dual = double(c.wrong_side);
      rec.agree = nan;
      kkt = c.residual;
    } else {
      const KktResiduals r = kktResiduals(f.qps[k], rec.z, rec.y_eq, rec.y_in, rec.y_bnd);
      rec.obj = res->objective;
      rec.kkt_stat = double(r.stat_abs);
      rec.kkt_prim = double(r.prim_abs);
      rec.kkt_dual = double(r.dual);
      kkt = r.worst();
      maxkkt = std::max(maxkkt, kkt);
      rec.agree = nan;
    }
    bool fail = false;
    if (ref) {
      const RefRecord& rr = ref->recs[k];
      if (rr.infeasible()) {
        fail = !infeasible;
      } else {
        fail = res->status != Status::kOptimal;
        err = 0;
        for (int j = 0; j < n; ++j) err = std::max(err, std::fabs(rec.z[j] - rr.z[j]));
        if (!infeasible) maxerr = std::max(maxerr, err);
        rec.agree = err;
      }
    } else {
      fail = res->status != Status::kOptimal && res->status != Status::kInfeasible;
    }
    failures += fail;
    outrefs.recs.push_back(rec);
    if (!o.quiet)
      std::printf("%5zu %-18s %5d %9.2f %11.3e %11.3e%s\n", k, toString(res->status), res->iterations, best, err,
                  double(kkt), fail ? "  FAIL" : "");
  }
  std::printf("summary: %zu instances, %s, median %.2f us, p99 %.2f us, max %.2f us, failures %d, "
              "max |z - z_ref| %.3e, max scaled KKT %.3e, iterations mean %.1f max %d\n",
              f.qps.size(), o.warm ? "warm" : "cold", percentile(times, 0.5), percentile(times, 0.99),
              percentile(times, 1.0), failures, maxerr, double(maxkkt),
              double(iters_sum) / std::max<std::size_t>(1, f.qps.size()), iters_max);
  if (!o.out.empty()) {
    std::string err;
    if (!writeRefs(o.out, outrefs, &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--ref") o.ref = next();
    else if (a == "--out") o.out = next();
    else if (a == "--warm") o.warm = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--cold-form") {
      const std::string v = next();
      if (v == "range") o.cold_form = ColdForm::kRangeSpace;
      else if (v == "orthogonal") o.cold_form = ColdForm::kOrthogonal;
      else {
        std::fprintf(stderr, "keel-qp-bench: --cold-form must be range or orthogonal, not '%s'\n", v.c_str());
        return 2;
      }
    }
    else if (a == "--max-iter") {
      if (!keel::test::wholeArg("keel-qp-bench", "--max-iter", next(), 0, 1000000, o.max_iter)) return 2;
    } else if (a == "--reps") {
      if (!keel::test::wholeArg("keel-qp-bench", "--reps", next(), 1, 1000000, o.reps)) return 2;
    }
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      usage();
      return 2;
    } else if (o.file.empty()) o.file = a;
    else {
      usage();
      return 2;
    }
  }
  if (o.file.empty()) {
    usage();
    return 2;
  }
  std::string err;
  InstanceFile f;
  if (!readInstances(o.file, f, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  RefFile ref;
  if (!o.ref.empty()) {
    if (!readRefs(o.ref, ref, &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    if (ref.n != f.n || ref.n_eq != f.n_eq || ref.n_in != f.n_in || ref.recs.size() != f.qps.size()) {
      std::fprintf(stderr, "%s: sizes do not match %s\n", o.ref.c_str(), o.file.c_str());
      return 2;
    }
  }
  const RefFile* r = o.ref.empty() ? nullptr : &ref;
  if (f.n <= 59 && f.n_eq <= 18 && f.n_in <= 69) return run<59, 18, 69>(o, f, r);
  if (f.n <= 59 && f.n_eq <= 18 && f.n_in <= 109) return run<59, 18, 109>(o, f, r);
  if (f.n <= 67 && f.n_eq <= 18 && f.n_in <= 29) return run<67, 18, 29>(o, f, r);
  if (f.n <= 67 && f.n_eq <= 18 && f.n_in <= 109) return run<67, 18, 109>(o, f, r);
  std::fprintf(stderr, "%s: sizes %d/%d/%d exceed the built capacities (67/18/109)\n", o.file.c_str(), f.n, f.n_eq,
               f.n_in);
  return 2;
}
