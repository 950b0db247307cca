// Symmetric 3x3 matrices (rotational inertias) stored as their 6 independent entries, and the
// few operations the generated dynamics needs on them. Fixed size, no heap, header only.
#pragma once

#include "keel/spatial/small3.hpp"

namespace keel::spatial {

/// Symmetric 3x3 matrix [xx xy xz; xy yy yz; xz yz zz], e.g. a rotational inertia [kg m^2].
template <typename S>
struct Sym3 {
  S xx, yy, zz, xy, xz, yz;
  M3<S> matrix() const { return M3<S>::fromRows(xx, xy, xz, xy, yy, yz, xz, yz, zz); }
};

template <typename S>
[[gnu::always_inline]] inline Sym3<S> operator+(const Sym3<S>& a, const Sym3<S>& b) {
  return {a.xx + b.xx, a.yy + b.yy, a.zz + b.zz, a.xy + b.xy, a.xz + b.xz, a.yz + b.yz};
}

/// I w.
template <typename S>
[[gnu::always_inline]] inline V3<S> operator*(const Sym3<S>& I, const V3<S>& w) {
  return {{I.xx * w.v[0] + I.xy * w.v[1] + I.xz * w.v[2], I.xy * w.v[0] + I.yy * w.v[1] + I.yz * w.v[2],
           I.xz * w.v[0] + I.yz * w.v[1] + I.zz * w.v[2]}};
}

/// R I R^T: a body-axes inertia in the axes of another frame (R = R_WB).
template <typename S>
[[gnu::always_inline]] inline Sym3<S> rotate(const M3<S>& R, const Sym3<S>& I) {
  // (R I) has columns R * (column k of I); then entry (i, j) of (R I) R^T = row_i(R I) . row_j(R).
  const M3<S> RI = R * I.matrix();
  const V3<S> r0 = R.row(0), r1 = R.row(1), r2 = R.row(2);
  const V3<S> a0 = RI.row(0), a1 = RI.row(1), a2 = RI.row(2);
  return {a0.dot(r0), a1.dot(r1), a2.dot(r2), a0.dot(r1), a0.dot(r2), a1.dot(r2)};
}

/// R^T I R (a World-axes inertia in body axes, R = R_WB).
template <typename S>
[[gnu::always_inline]] inline Sym3<S> rotateTranspose(const M3<S>& R, const Sym3<S>& I) {
  const V3<S> i0 = I * R.c[0], i1 = I * R.c[1], i2 = I * R.c[2];
  return {R.c[0].dot(i0), R.c[1].dot(i1), R.c[2].dot(i2), R.c[0].dot(i1), R.c[0].dot(i2), R.c[1].dot(i2)};
}

/// Parallel-axis theorem (Steiner): I_O = I_c + m (|c|^2 1 - c c^T) from the inertia about the
/// CoM, with c = p_OCom and h = m c the first moment [kg m].
template <typename S>
[[gnu::always_inline]] inline Sym3<S> shiftFromCom(const Sym3<S>& I_c, const V3<S>& c, const V3<S>& h) {
  return {I_c.xx + h.y() * c.y() + h.z() * c.z(), I_c.yy + h.x() * c.x() + h.z() * c.z(),
          I_c.zz + h.x() * c.x() + h.y() * c.y(), I_c.xy - h.x() * c.y(), I_c.xz - h.x() * c.z(),
          I_c.yz - h.y() * c.z()};
}

/// Inverse shift: I_c = I_O - m (|c|^2 1 - c c^T).
template <typename S>
[[gnu::always_inline]] inline Sym3<S> shiftToCom(const Sym3<S>& I_O, const V3<S>& c, const V3<S>& h) {
  return {I_O.xx - h.y() * c.y() - h.z() * c.z(), I_O.yy - h.x() * c.x() - h.z() * c.z(),
          I_O.zz - h.x() * c.x() - h.y() * c.y(), I_O.xy + h.x() * c.y(), I_O.xz + h.x() * c.z(),
          I_O.yz + h.y() * c.z()};
}

}  // namespace keel::spatial
