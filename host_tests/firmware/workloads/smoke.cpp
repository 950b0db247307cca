// Generic workload, independent of the robot code: fixed-size Eigen linear algebra of the sizes a
// G1 tick uses (nv = 35) plus the libm functions generated dynamics call. It proves the
// cross-build, the harness and the bitwise comparison before (and besides) the controller.
//
// Channels:
//   linalg  per tick: M = L0 L0^T + 35 I from an integer LCG (exact inputs), y = M^-1 b by an
//           in-place LDL^T with symmetric pivoting (Eigen LDLT<Ref>, Golub & Van Loan 4.1/4.4),
//           and the residual |M y - b|.
// Found by the no-heap link (keel_forbid_heap), worth knowing for all firmware code: for 35x35
// fixed-size matrices, `A * B` (matrix-matrix) and LLT go through Eigen's blocked GEMM/TRSM
// kernels, whose workspace macro has a malloc branch (not taken for fixed sizes at run time, but
// linked). `A.lazyProduct(B)`, matrix-vector products and LDLT<Ref> link without any allocator.
//   sqrt    sqrt on 64 values per tick: IEEE-754 requires correct rounding, so it is bitwise.
//   libm    sin, cos, atan2, exp on 64 angles in [-pi, pi] per tick: reported, not compared
//           (`info`), with a few `near` values. Measured on 20000 angles: newlib (M7) and glibc
//           (x86-64, aarch64) differ by 1 ulp for 2.8 % (sin), 3.4 % (cos), 24 % (atan2) of them;
//           exp agreed on all. Code that must be bitwise across targets cannot call them.
//   keel_trig  keel::math::sincos, keel::math::atan2 and keel::math::exp on the same arguments:
//           basic operations only, so bitwise (hash).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "keel/math/atan2.hpp"
#include "keel/math/exp.hpp"
#include "keel/math/sincos.hpp"
#include "replay.hpp"

namespace keel::firmware {
namespace {

constexpr int kN = 35;
constexpr int kTicks = 8;
constexpr int kAngles = 64;

/// Numerical Recipes LCG; returns a double in [-1, 1) with 31 exact bits.
struct Lcg {
  std::uint32_t s;
  double next() {
    s = s * 1664525u + 1013904223u;
    return static_cast<double>(static_cast<std::int32_t>(s)) / 2147483648.0;
  }
};

// Workspaces are static (in .bss), as a controller's are: the size report counts them as RAM.
Eigen::Matrix<double, kN, kN> L0, M;
Eigen::Matrix<double, kN, 1> b, y, res;

}  // namespace

int runWorkload(Replay& r) {
  Lcg rng{12345u};
  int status = 0;
  double worst_residual = 0.0;
  for (int t = 0; t < kTicks; ++t) {
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) L0(i, j) = rng.next();
    for (int i = 0; i < kN; ++i) b(i) = rng.next();
    double angles[kAngles];
    for (int k = 0; k < kAngles; ++k) angles[k] = 3.141592653589793 * rng.next();

    r.tickBegin();
    M.noalias() = L0.lazyProduct(L0.transpose());
    M.diagonal().array() += double(kN);
    Eigen::LDLT<Eigen::Ref<Eigen::Matrix<double, kN, kN>>> llt(M);  // factors M in place
    y = llt.solve(b);
    double fm[4 * kAngles], sq[kAngles], kt[4 * kAngles];
    for (int k = 0; k < kAngles; ++k) {
      const double a = angles[k];
      fm[4 * k + 0] = std::sin(a);
      fm[4 * k + 1] = std::cos(a);
      fm[4 * k + 2] = std::atan2(a, 1.0 - a);
      fm[4 * k + 3] = std::exp(a);
      sq[k] = std::sqrt(a + 4.0);
      keel::math::sincos(a, kt[4 * k], kt[4 * k + 1]);
      kt[4 * k + 2] = keel::math::atan2(a, 1.0 - a);
      kt[4 * k + 3] = keel::math::exp(a);
    }
    r.tickEnd();

    if (llt.info() != Eigen::Success) status = 1;
    // Residual against the unfactored matrix (rebuilt: M now holds L).
    M.noalias() = L0.lazyProduct(L0.transpose());
    M.diagonal().array() += double(kN);
    res = M * y - b;
    const double rn = res.cwiseAbs().maxCoeff();
    if (rn > worst_residual) worst_residual = rn;
    r.hash("linalg", y);
    r.hash("sqrt", sq, kAngles);
    r.info("libm", fm, 4 * kAngles);
    r.hash("keel_trig", kt, 4 * kAngles);
    if (t == 0) {
      r.value("y0", y(0));
      r.value("sqrt_a0", sq[0]);
      r.value("keel_sin_a0", kt[0]);
      for (int k = 0; k < 4; ++k) {
        r.near("sin_a", fm[4 * k + 0]);
        r.near("cos_a", fm[4 * k + 1]);
        r.near("atan2_a", fm[4 * k + 2]);
        r.near("exp_a", fm[4 * k + 3]);
      }
    }
  }
  r.value("worst_residual", worst_residual);
  // |M y - b| for a well-conditioned 35x35 SPD system is a few ulps of |b| ~ 1.
  if (!(worst_residual < 1e-13)) status = 1;
  return status;
}

}  // namespace keel::firmware
