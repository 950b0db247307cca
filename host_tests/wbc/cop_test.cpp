// CoP rows against a direct CoP computation from the contact moments.
#include <gtest/gtest.h>

#include <keel/wbc/constraints/cop.hpp>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

namespace {

constexpr int kNc = 8, kNv = 10;
using V3 = Eigen::Vector3d;
using Cop = keel::wbc::CopConstraint<double, kNv, kNc>;

// The point o = (o_x, o_y, z_g) where the horizontal moment Σ (p_c − o) × f_c vanishes, from the
// cross products themselves (the moment is affine in o: sample it at three points, solve 2×2).
Eigen::Vector2d directCop(const V3* p, const V3* f, const bool* on, double zg) {
  auto moment = [&](double ox, double oy) {
    V3 n = V3::Zero();
    for (int c = 0; c < kNc; ++c)
      if (on[c]) n += (p[c] - V3(ox, oy, zg)).cross(f[c]);
    return Eigen::Vector2d(n.x(), n.y());
  };
  const Eigen::Vector2d n0 = moment(0, 0);
  Eigen::Matrix2d A;
  A.col(0) = moment(1, 0) - n0;
  A.col(1) = moment(0, 1) - n0;
  return A.inverse() * (-n0);
}

struct Scene {
  keel::wbc::ContactSet<double, kNc, 2> contacts;
  V3 p[kNc];
  V3 f[kNc];
  bool on[kNc];
  Eigen::Matrix<double, 3 * kNc, 1> fvec;
};

Scene randomScene(std::mt19937& rng, double z_spread) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0.1, 1.0);
  Scene s;
  for (int c = 0; c < kNc; ++c) {
    s.contacts.group_of[c] = c < 4 ? 0 : 1;
    s.on[c] = (rng() % 4) != 0;
    s.contacts.contact[c].setInContact(s.on[c]);
    s.p[c] = V3(0.2 * u(rng), 0.2 * u(rng), z_spread * u(rng));
    s.f[c] = s.on[c] ? V3(20 * u(rng), 20 * u(rng), 100 * pos(rng)) : V3::Zero();
    s.fvec.segment<3>(3 * c) = s.f[c];
  }
  return s;
}

TEST(CopConstraint, RowsEqualTotalForceTimesSignedDistance) {
  std::mt19937 rng(3);
  int nonempty = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double z_spread = (trial % 2) ? 0.02 : 0.0;  // flat ground and non-coplanar contacts
    Scene s = randomScene(rng, z_spread);
    Cop cop;
    cop.margin = (trial % 3) * 0.01;
    Cop::Rows rows;
    cop.write(s.contacts, s.p, rows);
    int n_on = 0;
    double zg = 0, F = 0;
    for (int c = 0; c < kNc; ++c)
      if (s.on[c]) {
        ++n_on;
        zg += s.p[c].z();
        F += s.f[c].z();
      }
    if (n_on < 3) {
      EXPECT_EQ(rows.rows, 0);
      continue;
    }
    zg /= n_on;
    ASSERT_EQ(rows.rows, cop.hull.size);
    ++nonempty;
    const Eigen::Vector2d o = directCop(s.p, s.f, s.on, zg);
    for (int e = 0; e < rows.rows; ++e) {
      const double row = rows.A_f.row(e).dot(s.fvec);
      const double dist = cop.normal[e].dot(o) - cop.offset[e];  // signed distance minus margin
      EXPECT_NEAR(row, F * dist, 1e-9 * F) << "trial " << trial << " edge " << e;
      EXPECT_EQ(rows.lower[e], 0.0);
      EXPECT_TRUE(std::isinf(rows.upper[e]));
      EXPECT_TRUE(rows.A_v.row(e).isZero());
      // the inactive contacts have zero columns
      for (int c = 0; c < kNc; ++c)
        if (!s.on[c]) EXPECT_TRUE((rows.A_f.block<1, 3>(e, 3 * c).isZero()));
    }
    // Coplanar, no margin: the CoP of non-negative normal forces is always inside.
    if (z_spread == 0 && cop.margin == 0)
      for (int e = 0; e < rows.rows; ++e) EXPECT_GE(rows.A_f.row(e).dot(s.fvec), -1e-9 * F);
  }
  EXPECT_GT(nonempty, 1000);
}

TEST(CopConstraint, SinglePointLoadAtCornerViolatesMargin) {
  // Square of 4 contacts; all the force on one corner puts the CoP on the corner: zero distance
  // to two edges, so with a margin those two rows are negative and the others positive.
  keel::wbc::ContactSet<double, kNc, 2> contacts;
  V3 p[kNc];
  for (int c = 0; c < kNc; ++c) {
    contacts.group_of[c] = c < 4 ? 0 : 1;
    contacts.contact[c].setInContact(c < 4);
    p[c] = V3(c & 1 ? 0.1 : 0.0, c & 2 ? 0.1 : 0.0, 0);
  }
  Eigen::Matrix<double, 3 * kNc, 1> f = Eigen::Matrix<double, 3 * kNc, 1>::Zero();
  f[3 * 0 + 2] = 100;  // corner (0, 0)
  Cop cop;
  cop.margin = 0.01;
  Cop::Rows rows;
  cop.write(contacts, p, rows);
  ASSERT_EQ(rows.rows, 4);
  int negative = 0;
  for (int e = 0; e < 4; ++e) {
    const double r = rows.A_f.row(e).dot(f);
    if (r < 0) {
      ++negative;
      EXPECT_NEAR(r, -100 * 0.01, 1e-12);
    } else {
      EXPECT_NEAR(r, 100 * (0.1 - 0.01), 1e-12);
    }
  }
  EXPECT_EQ(negative, 2);
}

}  // namespace
