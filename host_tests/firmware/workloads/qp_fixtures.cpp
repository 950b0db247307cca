// Workload: the G1 whole-body-control QP on consecutive instances of a trajectory of the shared
// fixtures (../shared/qp, family `traj`, variant A: n = 59, n_eq = 18, n_in = 69), solved with
// warm starts as a controller does tick after tick (keel::qp::Solver, Goldfarb-Idnani).
//
// Checked on the target against the certified references embedded with the instances
// (FORMAT.md §3.3: |z - z_ref|_inf <= 1e-8 is a fair tolerance on traj), so the image's status
// says the solve is right, not only that it matches the host. Hashed (bitwise): z, the
// multipliers, the objective and the iteration counts.
#include <cstdint>

#include "keel/qp/solver.hpp"
#include "qp_blob.hpp"
#include "replay.hpp"

namespace keel::firmware {
namespace fixtures {
extern const int wbcA_traj_count;
extern const unsigned char wbcA_traj_instances[];
extern const unsigned char wbcA_traj_refs[];
extern const std::uint32_t wbcA_traj_instances_size;
}  // namespace fixtures

namespace {

using Solver = keel::qp::Solver<double, 59, 18, 69>;
// Workspaces are static (.bss): the size report counts them as RAM.
Solver solver;
Solver::ProblemType qp;
Solver::ResultType res;

constexpr double kZTol = 1e-8;  // FORMAT.md §3.3 (traj family)

}  // namespace

int runQpFixtures(Replay& r) {
  QpBlob blob(fixtures::wbcA_traj_instances, fixtures::wbcA_traj_instances_size);
  if (!blob.ok()) return 10;
  const int n = blob.n(), neq = blob.nEq(), nin = blob.nIn();
  const unsigned char* ref = fixtures::wbcA_traj_refs;
  if (QpBlob::i32(ref + 8) != n || QpBlob::i32(ref + 12) != neq || QpBlob::i32(ref + 16) != nin) return 11;
  const int ref_len = 2 * n + neq + nin + 5;  // doubles per reference record

  keel::qp::Settings settings;  // defaults: warm start on, tolerances 1e-9
  int status = 0;
  double worst_dz = 0.0;
  int total_iter = 0;
  for (int k = 0; k < fixtures::wbcA_traj_count; ++k) {
    if (!blob.next(qp)) return 12;
    r.tickBegin();
    const keel::qp::Status st = solver.solve(qp, settings, res);
    r.tickEnd();
    if (st != keel::qp::Status::kOptimal) status = 1;
    const unsigned char* rec = ref + 24 + 8 * ref_len * k;
    for (int i = 0; i < n; ++i) {
      const double d = res.z[i] - QpBlob::f64(rec + 8 * i);
      const double ad = d < 0 ? -d : d;
      if (!(ad <= worst_dz)) worst_dz = ad;  // also catches NaN
    }
    total_iter += res.iterations;
    r.hash("qp_z", res.z.data(), n);
    r.hash("qp_y", res.y_eq.data(), neq);
    r.hash("qp_y", res.y_in.data(), nin);
    r.hash("qp_y", res.y_bnd.data(), n);
    const double meta[2] = {res.objective, static_cast<double>(res.iterations)};
    r.hash("qp_obj_iter", meta, 2);
  }
  r.value("qp_z0_last", res.z[0]);
  r.value("qp_objective_last", res.objective);
  r.value("qp_iterations_total", static_cast<double>(total_iter));
  r.value("qp_max_abs_z_minus_ref", worst_dz);
  if (!(worst_dz <= kZTol)) status = 1;
  return status;
}

}  // namespace keel::firmware
