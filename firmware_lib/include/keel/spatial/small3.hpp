// Minimal 3-vectors and 3x3 matrices for the generated straight-line dynamics. Plain aggregates
// with inline operators: the same expression syntax as Eigen (a.cross(b), R.col(k), a.dot(b))
// at a fraction of the compile time, which matters for thousands of generated statements.
// Outputs are stored into Eigen matrices with the store helpers at the bottom.
#pragma once

#include <Eigen/Core>

namespace keel::spatial {

/// 3-vector.
template <typename S>
struct V3 {
  S v[3];
  S& x() { return v[0]; }
  S& y() { return v[1]; }
  S& z() { return v[2]; }
  const S& x() const { return v[0]; }
  const S& y() const { return v[1]; }
  const S& z() const { return v[2]; }
  S operator[](int i) const { return v[i]; }
  [[gnu::always_inline]] static V3 Zero() { return {{S(0), S(0), S(0)}}; }
  [[gnu::always_inline]] V3 cross(const V3& b) const {
    return {{v[1] * b.v[2] - v[2] * b.v[1], v[2] * b.v[0] - v[0] * b.v[2], v[0] * b.v[1] - v[1] * b.v[0]}};
  }
  [[gnu::always_inline]] S dot(const V3& b) const { return v[0] * b.v[0] + v[1] * b.v[1] + v[2] * b.v[2]; }
};

template <typename S>
[[gnu::always_inline]] inline V3<S> operator+(const V3<S>& a, const V3<S>& b) {
  return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]}};
}
template <typename S>
[[gnu::always_inline]] inline V3<S> operator-(const V3<S>& a, const V3<S>& b) {
  return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}};
}
template <typename S>
[[gnu::always_inline]] inline V3<S> operator-(const V3<S>& a) {
  return {{-a.v[0], -a.v[1], -a.v[2]}};
}
template <typename S>
[[gnu::always_inline]] inline V3<S> operator*(const V3<S>& a, S k) {
  return {{a.v[0] * k, a.v[1] * k, a.v[2] * k}};
}

/// 3x3 matrix stored by columns.
template <typename S>
struct M3 {
  V3<S> c[3];
  V3<S>& col(int k) { return c[k]; }
  const V3<S>& col(int k) const { return c[k]; }
  [[gnu::always_inline]] static M3 Identity() { return {{{{S(1), S(0), S(0)}}, {{S(0), S(1), S(0)}}, {{S(0), S(0), S(1)}}}}; }
  /// From nine entries in row-major order.
  [[gnu::always_inline]] static M3 fromRows(S a00, S a01, S a02, S a10, S a11, S a12, S a20, S a21, S a22) {
    return {{{{a00, a10, a20}}, {{a01, a11, a21}}, {{a02, a12, a22}}}};
  }
  /// Row i as a vector.
  [[gnu::always_inline]] V3<S> row(int i) const { return {{c[0].v[i], c[1].v[i], c[2].v[i]}}; }
};

/// R x.
template <typename S>
[[gnu::always_inline]] inline V3<S> operator*(const M3<S>& R, const V3<S>& x) {
  return R.c[0] * x.v[0] + R.c[1] * x.v[1] + R.c[2] * x.v[2];
}
/// A B.
template <typename S>
[[gnu::always_inline]] inline M3<S> operator*(const M3<S>& A, const M3<S>& B) {
  return {{A * B.c[0], A * B.c[1], A * B.c[2]}};
}
template <typename S>
[[gnu::always_inline]] inline M3<S> operator*(const M3<S>& A, S k) {
  return {{A.c[0] * k, A.c[1] * k, A.c[2] * k}};
}
/// R^T x.
template <typename S>
[[gnu::always_inline]] inline V3<S> tmul(const M3<S>& R, const V3<S>& x) {
  return {{R.c[0].dot(x), R.c[1].dot(x), R.c[2].dot(x)}};
}
/// [a]x.
template <typename S>
[[gnu::always_inline]] inline M3<S> skew3(const V3<S>& a) {
  return {{{{S(0), a.v[2], -a.v[1]}}, {{-a.v[2], S(0), a.v[0]}}, {{a.v[1], -a.v[0], S(0)}}}};
}

/// R_WB from the unit quaternion (x, y, z, w) (no normalisation).
template <typename S>
[[gnu::always_inline]] inline M3<S> rotationFromQuaternion(S x, S y, S z, S w) {
  const S tx = S(2) * x, ty = S(2) * y, tz = S(2) * z;
  const S twx = tx * w, twy = ty * w, twz = tz * w;
  const S txx = tx * x, txy = ty * x, txz = tz * x;
  const S tyy = ty * y, tyz = tz * y, tzz = tz * z;
  return M3<S>::fromRows(S(1) - (tyy + tzz), txy - twz, txz + twy,  //
                         txy + twz, S(1) - (txx + tzz), tyz - twx,  //
                         txz - twy, tyz + twx, S(1) - (txx + tyy));
}

// ---- stores into Eigen outputs ----

/// dst(r + i, c) = x[i].
template <typename Mat, typename S>
[[gnu::always_inline]] inline void storeCol(Mat& dst, int r, int c, const V3<S>& x) {
  dst(r, c) = x.v[0];
  dst(r + 1, c) = x.v[1];
  dst(r + 2, c) = x.v[2];
}
/// dst.block<3,3>(r, c) = A.
template <typename Mat, typename S>
[[gnu::always_inline]] inline void storeBlock(Mat& dst, int r, int c, const M3<S>& A) {
  for (int k = 0; k < 3; ++k) storeCol(dst, r, c + k, A.c[k]);
}
/// dst.segment<3>(r) = x.
template <typename Vec, typename S>
[[gnu::always_inline]] inline void storeSeg(Vec& dst, int r, const V3<S>& x) {
  dst[r] = x.v[0];
  dst[r + 1] = x.v[1];
  dst[r + 2] = x.v[2];
}

}  // namespace keel::spatial
