// Test-only QP "solvers" for controller plumbing tests (not for production):
// EqualityKktSolver solves min ½zᵀHz + gᵀz s.t. A_eq z = b_eq by one dense KKT solve (it ignores
// the inequality rows and bounds), allocation-free on fixed capacity; a global switch makes it
// report a chosen failure status instead.
#pragma once

#include <Eigen/LU>
#include <keel/qp/types.hpp>

namespace keel::test {

struct SolverSwitch {
  static inline bool fail = false;
  static inline keel::qp::Status failure = keel::qp::Status::kIterationLimit;
  static inline bool nan_solution = false;
};

template <typename S, int N, int NEq, int NIn>
class EqualityKktSolver {
 public:
  keel::qp::Status solve(const keel::qp::Problem<S, N, NEq, NIn>& p, const keel::qp::Settings&,
                         keel::qp::Result<S, N, NEq, NIn>& r) {
    r.iterations = 1;
    if (SolverSwitch::fail) {
      r.status = SolverSwitch::failure;
      r.z.setConstant(S(1e30));
      return r.status;
    }
    K_.setIdentity();
    rhs_.setZero();
    K_.topLeftCorner(p.n, p.n) = p.H.topLeftCorner(p.n, p.n);
    K_.block(N, 0, p.n_eq, p.n) = p.A_eq.topLeftCorner(p.n_eq, p.n);
    K_.block(0, N, p.n, p.n_eq) = p.A_eq.topLeftCorner(p.n_eq, p.n).transpose();
    K_.block(N, N, p.n_eq, p.n_eq).setZero();
    rhs_.head(p.n) = -p.g.head(p.n);
    rhs_.segment(N, p.n_eq) = p.b_eq.head(p.n_eq);
    lu_.compute(K_);
    sol_ = lu_.solve(rhs_);
    r.z = sol_.template head<N>();
    if (SolverSwitch::nan_solution) r.z[0] = std::numeric_limits<S>::quiet_NaN();
    r.y_eq = sol_.template segment<NEq>(N);
    r.status = keel::qp::Status::kOptimal;
    r.objective = S(0.5) * r.z.dot(p.H * r.z) + p.g.dot(r.z);
    return r.status;
  }

 private:
  Eigen::Matrix<S, N + NEq, N + NEq> K_;
  Eigen::Matrix<S, N + NEq, 1> rhs_, sol_;
  Eigen::PartialPivLU<Eigen::Matrix<S, N + NEq, N + NEq>> lu_;
};

}  // namespace keel::test
