#include "engine/spatial/convex_polyhedron.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"

namespace lama::spatial {
namespace {

TEST(ConvexPolyhedronTest, BoxVolumeAndContainment) {
  const ConvexPolyhedron box = ConvexPolyhedron::FromBox({{0, 0, 0}, {1, 2, 3}});
  EXPECT_EQ(box.vertices().size(), 8u);
  EXPECT_EQ(box.faces().size(), 6u);
  EXPECT_NEAR(box.Volume(), 6.0, 1e-12);
  EXPECT_TRUE(box.Contains({0.5, 1, 1.5}));
  EXPECT_FALSE(box.Contains({1.5, 1, 1.5}));
}

TEST(ConvexPolyhedronTest, ClippingABoxByAPlaneKeepsTheRightVolume) {
  const ConvexPolyhedron box = ConvexPolyhedron::FromBox({{-1, -1, -1}, {1, 1, 1}});
  // x + y + z <= 0 halves the cube.
  const ConvexPolyhedron half = box.Clipped({Eigen::Vector3d(1, 1, 1).normalized(), 0.0});
  EXPECT_NEAR(half.Volume(), 4.0, 1e-12);
  // A corner cut: x + y + z <= 2 removes a tetrahedron of volume 1/6.
  const ConvexPolyhedron cut =
      box.Clipped({Eigen::Vector3d(1, 1, 1).normalized(), 2 / std::sqrt(3.0)});
  EXPECT_NEAR(cut.Volume(), 8.0 - 1.0 / 6.0, 1e-12);
  EXPECT_EQ(cut.faces().size(), 7u);
  // Touching from outside leaves nothing; a plane beyond leaves everything.
  EXPECT_TRUE(box.Clipped({Eigen::Vector3d::UnitX(), -1.0}).IsEmpty());
  EXPECT_NEAR(box.Clipped({Eigen::Vector3d::UnitX(), 1.0}).Volume(), 8.0, 1e-12);
}

TEST(ConvexPolyhedronTest, PrismOfACylinderIsCircumscribed) {
  const Primitive cyl = Primitive::Cylinder(0.5, 2.0);
  const ConvexPolyhedron outer = ConvexPolyhedron::FromPrimitive(cyl, {}, PolygonFit::kOuter);
  const ConvexPolyhedron inner = ConvexPolyhedron::FromPrimitive(cyl, {}, PolygonFit::kInner);
  const double exact = kPi * 0.25 * 2.0;
  EXPECT_GT(outer.Volume(), exact);
  EXPECT_LT(inner.Volume(), exact);
  // Octagon areas: circumscribed 8 r^2 tan(pi/8), inscribed 2 sqrt(2) r^2.
  EXPECT_NEAR(outer.Volume(), 8 * 0.25 * std::tan(kPi / 8) * 2.0, 1e-12);
  EXPECT_NEAR(inner.Volume(), 2 * std::sqrt(2.0) * 0.25 * 2.0, 1e-12);
  EXPECT_EQ(outer.faces().size(), 10u);
}

TEST(ConvexPolyhedronTest, IntersectionOfRotatedBoxesContainsSampledCommonPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const RigidTransform X_a(RotationFromAngles(u(rng) * 3, u(rng) * 3, u(rng) * 3),
                             Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.5);
    const RigidTransform X_b(RotationFromAngles(u(rng) * 3, u(rng) * 3, u(rng) * 3),
                             Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.5);
    const Box3 ba = Box3::Around(Eigen::Vector3d::Zero(), {0.6, 0.4, 0.3});
    const Box3 bb = Box3::Around(Eigen::Vector3d::Zero(), {0.5, 0.5, 0.2});
    const ConvexPolyhedron a = ConvexPolyhedron::FromBox(ba, X_a);
    const ConvexPolyhedron b = ConvexPolyhedron::FromBox(bb, X_b);
    const ConvexPolyhedron c = a.Intersect(b);
    int inside_both = 0;
    for (int s = 0; s < 2000; ++s) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      const bool in_a = ba.Contains(X_a.inverse() * p);
      const bool in_b = bb.Contains(X_b.inverse() * p);
      if (in_a && in_b) {
        ++inside_both;
        EXPECT_TRUE(c.Contains(p, 1e-9));
      } else {
        EXPECT_FALSE(c.Contains(p, -1e-9)) << "trial " << trial;
      }
    }
    // The volume agrees with the Monte Carlo estimate.
    EXPECT_NEAR(c.Volume(), 8.0 * inside_both / 2000, 0.08);
  }
}

TEST(ConvexPolyhedronTest, SubtractGivesDisjointPiecesOfTheDifference) {
  const ConvexPolyhedron a = ConvexPolyhedron::FromBox({{0, 0, 0}, {2, 2, 2}});
  const ConvexPolyhedron h =
      ConvexPolyhedron::FromPrimitive(Primitive::Cylinder(0.5, 4.0, true),
                                      RigidTransform(Eigen::Vector3d(1, 1, 1)), PolygonFit::kInner);
  const std::vector<ConvexPolyhedron> pieces = a.Subtract(h);
  double v = 0;
  for (const auto& p : pieces) v += p.Volume();
  EXPECT_NEAR(v, 8.0 - h.Intersect(a).Volume(), 1e-9);
  EXPECT_LE(pieces.size(), h.faces().size());
}

}  // namespace
}  // namespace lama::spatial
