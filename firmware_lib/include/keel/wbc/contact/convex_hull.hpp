// Planar convex hull by Andrew's monotone chain (A. M. Andrew, "Another efficient algorithm for
// convex hulls in two dimensions", Information Processing Letters 9(5), 1979; see also
// de Berg et al., Computational Geometry, 3rd ed., §1.1). Fixed capacity, no heap, O(n²) sort
// (insertion sort: n is the number of contact points, ≤ 8 on the G1).
//
// Output: the strictly convex vertices in counter-clockwise order, starting at the
// lexicographically smallest (x, then y). Duplicates (within `tol`) are merged and collinear
// points on edges are dropped. Degenerate inputs: 0 points → 0 vertices; all points equal →
// 1 vertex; all points collinear → 2 vertices (the two extremes).
#pragma once

#include <Eigen/Core>

namespace keel::wbc {

template <typename S, int NMax>
struct ConvexHull2 {
  static constexpr int kMaxVertices = NMax;
  int size = 0;                                  ///< number of vertices, 0 ≤ size ≤ NMax
  Eigen::Matrix<S, 2, 1> vertex[NMax > 0 ? NMax : 1];  ///< CCW vertices [m]
};

/// z-component of (a − o) × (b − o): > 0 when o → a → b turns left.
template <typename S>
S cross2(const Eigen::Matrix<S, 2, 1>& o, const Eigen::Matrix<S, 2, 1>& a,
         const Eigen::Matrix<S, 2, 1>& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Convex hull of points[0..n) (n ≤ NMax; extra points are ignored). `tol` [m] is the distance
/// below which two points are the same and a point counts as on a line (collinear).
template <typename S, int NMax>
void convexHull(const Eigen::Matrix<S, 2, 1>* points, int n, ConvexHull2<S, NMax>& hull,
                S tol = S(1e-9)) {
  using V2 = Eigen::Matrix<S, 2, 1>;
  if (n > NMax) n = NMax;
  if (n < 0) n = 0;
  // 1. Sort lexicographically (insertion sort; stable, n ≤ NMax).
  V2 p[NMax > 0 ? NMax : 1];
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const V2 x = points[i];
    int j = m;
    while (j > 0 && (p[j - 1].x() > x.x() || (p[j - 1].x() == x.x() && p[j - 1].y() > x.y()))) {
      p[j] = p[j - 1];
      --j;
    }
    p[j] = x;
    ++m;
  }
  // 2. Merge duplicates (within tol; after sorting, equal points are adjacent up to tol-sized
  //    reorderings in y, so compare against every kept point).
  int u = 0;
  for (int i = 0; i < m; ++i) {
    bool dup = false;
    for (int k = 0; k < u; ++k)
      if ((p[i] - p[k]).cwiseAbs().maxCoeff() <= tol) dup = true;
    if (!dup) p[u++] = p[i];
  }
  hull.size = 0;
  if (u == 0) return;
  if (u == 1) {
    hull.vertex[0] = p[0];
    hull.size = 1;
    return;
  }
  // 3. Lower then upper chain. A turn counts as "left" only if the point is more than tol from
  //    the line through the two previous hull points (cross = distance · base length).
  V2 h[2 * (NMax > 0 ? NMax : 1)];
  int k = 0;
  auto left = [&](const V2& o, const V2& a, const V2& b) {
    return cross2(o, a, b) > tol * (a - o).norm();
  };
  for (int i = 0; i < u; ++i) {
    while (k >= 2 && !left(h[k - 2], h[k - 1], p[i])) --k;
    h[k++] = p[i];
  }
  const int lower = k + 1;
  for (int i = u - 2; i >= 0; --i) {
    while (k >= lower && !left(h[k - 2], h[k - 1], p[i])) --k;
    h[k++] = p[i];
  }
  // The last point equals the first. k − 1 vertices; collinear input gives 2.
  int nv = k - 1;
  if (nv < 2) nv = 2;  // all collinear: [first, last] survive the lower chain
  if (nv > NMax) nv = NMax;
  for (int i = 0; i < nv; ++i) hull.vertex[i] = h[i];
  hull.size = nv;
}

/// Half-planes n_e · p ≥ d_e (n_e unit inward normal) of a hull with ≥ 3 vertices, one per edge
/// v_e → v_{e+1}; `margin` [m] moves every edge inward (d_e += margin). Returns the count
/// (0 for hulls of 1 or 2 vertices: they have no interior).
template <typename S, int NMax>
int hullHalfPlanes(const ConvexHull2<S, NMax>& hull, Eigen::Matrix<S, 2, 1>* normal, S* offset,
                   S margin = S(0)) {
  if (hull.size < 3) return 0;
  for (int e = 0; e < hull.size; ++e) {
    const Eigen::Matrix<S, 2, 1>& a = hull.vertex[e];
    const Eigen::Matrix<S, 2, 1>& b = hull.vertex[e + 1 < hull.size ? e + 1 : 0];
    const Eigen::Matrix<S, 2, 1> d = b - a;
    const Eigen::Matrix<S, 2, 1> n = Eigen::Matrix<S, 2, 1>(-d.y(), d.x()) / d.norm();  // CCW → left is inside
    normal[e] = n;
    offset[e] = n.dot(a) + margin;
  }
  return hull.size;
}

}  // namespace keel::wbc
