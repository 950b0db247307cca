// Quintic Hermite segment: the polynomial of degree 5 with given position, velocity and
// acceleration at both ends of [0, T] (the minimum-jerk interpolant between those boundary
// states; Flash & Hogan, "The coordination of arm movements", J. Neurosci. 5(7), 1985).
//
//   x(t) = Σ_{i=0..5} a_i t^i,  a_0 = x0, a_1 = v0, a_2 = α0/2, and a_3..a_5 from the end conditions
//   (the 3×3 system solved in closed form below).
#pragma once

namespace keel::wbc::gait {

/// One scalar quintic segment on [0, T]; evaluation clamps t to [0, T] (outside it the end
/// state is held, with zero velocity/acceleration only if the end state has them).
template <typename S>
struct Quintic {
  S a[6] = {S(0), S(0), S(0), S(0), S(0), S(0)};
  S T = S(1);  ///< duration [s], > 0

  /// x0, v0, acc0 at t = 0 and x1, v1, acc1 at t = T (units of x, x/s, x/s²).
  static Quintic hermite(S x0, S v0, S acc0, S x1, S v1, S acc1, S T) {
    Quintic q;
    q.T = T;
    const S T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    q.a[0] = x0;
    q.a[1] = v0;
    q.a[2] = acc0 / S(2);
    // residual end conditions after the first three terms
    const S h = x1 - (x0 + v0 * T + q.a[2] * T2);
    const S dv = v1 - (v0 + acc0 * T);
    const S da = acc1 - acc0;
    q.a[3] = (S(20) * h - S(8) * dv * T + da * T2) / (S(2) * T3);
    q.a[4] = (S(-30) * h + S(14) * dv * T - S(2) * da * T2) / (S(2) * T4);
    q.a[5] = (S(12) * h - S(6) * dv * T + da * T2) / (S(2) * T5);
    return q;
  }

  /// Position, velocity, acceleration at t ∈ [0, T] (clamped) [x], [x/s], [x/s²].
  void eval(S t, S* x, S* v, S* acc) const {
    if (t < S(0)) t = S(0);
    if (t > T) t = T;
    *x = a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
    *v = a[1] + t * (S(2) * a[2] + t * (S(3) * a[3] + t * (S(4) * a[4] + t * S(5) * a[5])));
    *acc = S(2) * a[2] + t * (S(6) * a[3] + t * (S(12) * a[4] + t * S(20) * a[5]));
  }
};

}  // namespace keel::wbc::gait
