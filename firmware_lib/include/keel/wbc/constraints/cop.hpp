// Centre of pressure (= ZMP on flat ground) inside the support polygon, as linear rows in f.
//
// Derivation. Let the contacts in contact be at p_c ∈ W with forces f_c, and the ground plane be
// z = z_g (z_g = mean height of those contacts; on flat ground all p_c,z = z_g). The CoP is the
// point o = (o_x, o_y, z_g) about which the resultant moment of the contact forces has no
// horizontal component (Sardain & Bessonnet, "Forces acting on a biped robot. Center of
// pressure — zero moment point", IEEE T-SMC-A 34(5), 2004, eq. 9; Vukobratović & Borovac,
// "Zero-moment point — thirty five years of its life", IJHR 1(1), 2004):
//
//   [Σ_c (p_c − o) × f_c]_{x,y} = 0
//   ⇔  o_xy · F = Σ_c ( f_z,c p_c,xy − (p_c,z − z_g) f_c,xy ),   F = Σ_c f_z,c > 0.
//
// With the hull of the contact points (contact/convex_hull.hpp) written as half-planes
// n_e · p ≥ a_e + d (n_e unit inward normal, d ≥ 0 a safety margin), o is inside iff for every e
//
//   n_e · o_xy − (a_e + d) ≥ 0  ⇔ (× F > 0)
//   Σ_c [ f_z,c ( n_e · p_c,xy − a_e − d ) − (p_c,z − z_g) n_eᵀ f_c,xy ] ≥ 0,
//
// one row per edge, linear in f, lower 0, upper +∞. At F = 0 the row reads 0 ≥ 0 (no constraint).
// For coplanar point contacts with f_z ≥ 0 and d = 0 the rows are implied (the CoP is a convex
// combination of the p_c); they bind only with a margin d > 0 or non-coplanar points. Hulls with
// fewer than 3 vertices (one or two points: a segment) have no interior; no rows are written
// (for coplanar point contacts the CoP is then on the segment by construction).
#pragma once

#include "keel/wbc/common.hpp"
#include "keel/wbc/contact/contact_set.hpp"
#include "keel/wbc/contact/convex_hull.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC>
struct CopConstraint {
  static constexpr int kRowsMax = NC;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  S margin = S(0);  ///< d [m]: the CoP is kept this far inside every edge of the polygon
  bool enabled = true;

  ConvexHull2<S, NC> hull;          ///< last support polygon (for logs and checks)
  Eigen::Matrix<S, 2, 1> normal[NC];  ///< its inward normals
  S offset[NC] = {};                  ///< n_e · p ≥ offset_e (margin included)
  S z_ground = S(0);                  ///< z_g [m]

  /// p_WC[c]: contact positions in W [m] (all NC; only those in contact are used).
  template <int NG>
  void write(const ContactSet<S, NC, NG>& contacts, const Eigen::Matrix<S, 3, 1>* p_WC,
             Rows& out) {
    out.uses_v = false;
    out.uses_f = true;
    out.rows = 0;
    Eigen::Matrix<S, 2, 1> pts[NC];
    int n = 0;
    S zsum = S(0);
    for (int c = 0; c < NC; ++c)
      if (contacts.contact[c].inContact()) {
        pts[n++] = p_WC[c].template head<2>();
        zsum += p_WC[c].z();
      }
    hull.size = 0;
    if (!enabled || n == 0) return;
    z_ground = zsum / S(n);
    convexHull(pts, n, hull);
    const int ne = hullHalfPlanes(hull, normal, offset, margin);
    out.A_f.topRows(ne).setZero();  // A_v is not read (uses_v = false, common.hpp)
    for (int e = 0; e < ne; ++e) {
      for (int c = 0; c < NC; ++c) {
        if (!contacts.contact[c].inContact()) continue;
        const S dz = p_WC[c].z() - z_ground;
        out.A_f(e, 3 * c + 0) = -dz * normal[e].x();
        out.A_f(e, 3 * c + 1) = -dz * normal[e].y();
        out.A_f(e, 3 * c + 2) = normal[e].dot(p_WC[c].template head<2>()) - offset[e];
      }
      out.lower[e] = S(0);
      out.upper[e] = kInf<S>;
    }
    out.rows = ne;
  }
};

}  // namespace keel::wbc
