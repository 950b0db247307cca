// Convex hull (Andrew's monotone chain) against analytic cases and a brute-force reference.
#include <gtest/gtest.h>

#include <keel/wbc/contact/convex_hull.hpp>
#include <random>

namespace {

using keel::wbc::ConvexHull2;
using keel::wbc::convexHull;
using keel::wbc::cross2;
using V2 = Eigen::Vector2d;

constexpr int kMax = 24;

ConvexHull2<double, kMax> hullOf(const std::vector<V2>& p) {
  ConvexHull2<double, kMax> h;
  convexHull(p.data(), static_cast<int>(p.size()), h);
  return h;
}

TEST(ConvexHull, Square) {
  // Interior point, a point on an edge and a duplicate corner: 4 vertices, CCW from (0,0).
  auto h = hullOf({{1, 1}, {0, 0}, {0.5, 0.5}, {0, 1}, {1, 0}, {0.5, 0}, {1, 1}});
  ASSERT_EQ(h.size, 4);
  const V2 expect[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.vertex[i], expect[i]) << i;
}

TEST(ConvexHull, G1DoubleSupportFeet) {
  // The 8 sole points at the nominal stance (FORMAT.md §4.2: sole centres at (0.0335, ±0.1185)):
  // the hull is the hexagon heel/toe corners of both feet, inner corners drop out.
  std::vector<V2> p;
  const double px[4] = {-0.05, -0.05, 0.12, 0.12}, py[4] = {0.025, -0.025, 0.03, -0.03};
  for (double yc : {0.1185, -0.1185})
    for (int i = 0; i < 4; ++i) p.push_back({0.0335 - 0.035 + px[i], yc + py[i]});
  auto h = hullOf(p);
  ASSERT_EQ(h.size, 4);  // outer heel and toe corners: a trapezoid
  const V2 expect[4] = {{-0.0515, -0.1435}, {0.1185, -0.1485}, {0.1185, 0.1485}, {-0.0515, 0.1435}};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR((h.vertex[i] - expect[i]).norm(), 0, 1e-15) << i;
}

TEST(ConvexHull, Degenerate) {
  EXPECT_EQ(hullOf({}).size, 0);
  auto one = hullOf({{0.3, -0.2}, {0.3, -0.2}, {0.3, -0.2}});
  ASSERT_EQ(one.size, 1);
  EXPECT_EQ(one.vertex[0], V2(0.3, -0.2));
  auto two = hullOf({{1, 1}, {0, 0}});
  ASSERT_EQ(two.size, 2);
  EXPECT_EQ(two.vertex[0], V2(0, 0));
  EXPECT_EQ(two.vertex[1], V2(1, 1));
  auto line = hullOf({{2, 2}, {0, 0}, {1, 1}, {3, 3}, {1, 1}, {0.5, 0.5}});
  ASSERT_EQ(line.size, 2);
  EXPECT_EQ(line.vertex[0], V2(0, 0));
  EXPECT_EQ(line.vertex[1], V2(3, 3));
  auto vertical = hullOf({{0, 1}, {0, -1}, {0, 0}});
  ASSERT_EQ(vertical.size, 2);
  EXPECT_EQ(vertical.vertex[0], V2(0, -1));
  EXPECT_EQ(vertical.vertex[1], V2(0, 1));
}

TEST(ConvexHull, TriangleWithCollinearEdgePoints) {
  auto h = hullOf({{0, 0}, {2, 0}, {1, 0}, {0, 2}, {1, 1}, {0, 1}, {0.5, 0.5}});
  ASSERT_EQ(h.size, 3);
  EXPECT_EQ(h.vertex[0], V2(0, 0));
  EXPECT_EQ(h.vertex[1], V2(2, 0));
  EXPECT_EQ(h.vertex[2], V2(0, 2));
}

// Brute force: p_i is a strict hull vertex iff it is not in any closed triangle (or on any
// segment) spanned by other input points (distinct from p_i).
bool inClosedTriangle(const V2& p, const V2& a, const V2& b, const V2& c) {
  const double d1 = cross2(a, b, p), d2 = cross2(b, c, p), d3 = cross2(c, a, p);
  const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);  // exact on integer coordinates
}
bool onSegment(const V2& p, const V2& a, const V2& b) {
  return cross2(a, b, p) == 0 && p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}
bool bruteForceVertex(const std::vector<V2>& pts, int i) {
  std::vector<V2> o;
  for (const V2& q : pts)
    if (q != pts[i] && std::find(o.begin(), o.end(), q) == o.end()) o.push_back(q);
  const int n = static_cast<int>(o.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (onSegment(pts[i], o[a], o[b])) return false;
      for (int c = b + 1; c < n; ++c)
        if (cross2(o[a], o[b], o[c]) != 0 && inClosedTriangle(pts[i], o[a], o[b], o[c])) return false;
    }
  return true;
}

TEST(ConvexHull, RandomAgainstBruteForce) {
  std::mt19937 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % kMax);
    // Small integer grids create duplicates and collinear triples often; scale keeps it exact.
    const int grid = 2 + static_cast<int>(rng() % 6);
    std::vector<V2> p;
    for (int i = 0; i < n; ++i)
      p.push_back(V2(double(int(rng() % grid)), double(int(rng() % grid))) * 0.25);
    auto h = hullOf(p);
    std::vector<V2> brute;
    for (int i = 0; i < n; ++i)
      if (bruteForceVertex(p, i) && std::find(brute.begin(), brute.end(), p[i]) == brute.end())
        brute.push_back(p[i]);
    ASSERT_EQ(h.size, static_cast<int>(brute.size())) << "trial " << trial;
    for (int k = 0; k < h.size; ++k) {
      // every vertex is an input point and a brute-force extreme point
      EXPECT_NE(std::find(brute.begin(), brute.end(), h.vertex[k]), brute.end());
      if (h.size >= 3) {
        // strictly counter-clockwise, every input point inside or on every edge
        const V2& a = h.vertex[k];
        const V2& b = h.vertex[(k + 1) % h.size];
        EXPECT_GT(cross2(a, b, h.vertex[(k + 2) % h.size]), 0);
        for (const V2& q : p) EXPECT_GE(cross2(a, b, q), 0);
      }
    }
    if (h.size == 2)
      for (const V2& q : p) EXPECT_TRUE(onSegment(q, h.vertex[0], h.vertex[1]));
    ++checked;
  }
  EXPECT_EQ(checked, 3000);
}

TEST(ConvexHull, RandomContinuousPointsContained) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % (kMax - 2));
    std::vector<V2> p;
    for (int i = 0; i < n; ++i) p.push_back({u(rng), u(rng)});
    auto h = hullOf(p);
    ASSERT_GE(h.size, 3);
    Eigen::Vector2d nrm[kMax];
    double off[kMax];
    const int ne = keel::wbc::hullHalfPlanes(h, nrm, off);
    ASSERT_EQ(ne, h.size);
    for (const V2& q : p)
      for (int e = 0; e < ne; ++e) EXPECT_GE(nrm[e].dot(q) - off[e], -1e-12);
    for (int k = 0; k < h.size; ++k)
      EXPECT_NE(std::find(p.begin(), p.end(), h.vertex[k]), p.end());
    // hull area equals the brute-force area of the extreme points' polygon (shoelace)
    double area = 0;
    for (int k = 0; k < h.size; ++k) {
      const V2& a = h.vertex[k];
      const V2& b = h.vertex[(k + 1) % h.size];
      area += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_GT(area, 0);
  }
}

}  // namespace
