// Reader/writer for the shared WBC QP fixtures (../shared/qp/FORMAT.md §2–3): instance files
// (magic WBCQP02, CSR blocks) and reference/solution files (magic WBCREF1). Host-side only.
#pragma once

#include <string>
#include <vector>

#include "keel/qp/types.hpp"

namespace keel::qp::test {

/// One instance, dense and row-major (M[i*n + j]).
struct DenseQp {
  int n = 0, n_eq = 0, n_in = 0;
  std::vector<double> H, g, A_eq, b_eq, C, l, u, lb, ub;
};

struct InstanceFile {
  int n = 0, n_eq = 0, n_in = 0, variant = 0, family = 0;
  std::vector<DenseQp> qps;
};

/// One WBCREF1 record. A record is infeasible exactly when obj is NaN.
struct RefRecord {
  std::vector<double> z, y_eq, y_in, y_bnd;
  double obj = 0, kkt_stat = 0, kkt_prim = 0, kkt_dual = 0, agree = 0;
  bool infeasible() const { return obj != obj; }
};

struct RefFile {
  int n = 0, n_eq = 0, n_in = 0;
  std::vector<RefRecord> recs;
};

/// Reads a WBCQP02 file; returns false with a message naming the file and offset on error.
bool readInstances(const std::string& path, InstanceFile& out, std::string* err);
/// Reads a WBCREF1 file.
bool readRefs(const std::string& path, RefFile& out, std::string* err);
/// Writes a WBCREF1 file (the solutions of keel-qp-bench).
bool writeRefs(const std::string& path, const RefFile& refs, std::string* err);

/// Copies a dense instance into a fixed-capacity Problem (sizes must fit).
template <typename Scalar, int N, int NE, int NI>
bool toProblem(const DenseQp& d, Problem<Scalar, N, NE, NI>& p) {
  if (d.n > N || d.n_eq > NE || d.n_in > NI) return false;
  p.n = d.n;
  p.n_eq = d.n_eq;
  p.n_in = d.n_in;
  p.H.setZero();
  p.A_eq.setZero();
  p.C.setZero();
  for (int i = 0; i < d.n; ++i) {
    for (int j = 0; j < d.n; ++j) p.H(i, j) = Scalar(d.H[i * d.n + j]);
    p.g[i] = Scalar(d.g[i]);
    p.lb[i] = Scalar(d.lb[i]);
    p.ub[i] = Scalar(d.ub[i]);
  }
  for (int i = 0; i < d.n_eq; ++i) {
    for (int j = 0; j < d.n; ++j) p.A_eq(i, j) = Scalar(d.A_eq[i * d.n + j]);
    p.b_eq[i] = Scalar(d.b_eq[i]);
  }
  for (int i = 0; i < d.n_in; ++i) {
    for (int j = 0; j < d.n; ++j) p.C(i, j) = Scalar(d.C[i * d.n + j]);
    p.l[i] = Scalar(d.l[i]);
    p.u[i] = Scalar(d.u[i]);
  }
  return true;
}

}  // namespace keel::qp::test
