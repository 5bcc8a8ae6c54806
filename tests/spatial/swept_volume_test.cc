#include "engine/spatial/swept_volume.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"
#include "engine/spatial/planar_hull.h"

namespace lama::spatial {
namespace {

// Points spread through a convex polyhedron: its vertices, and random convex combinations of them.
std::vector<Eigen::Vector3d> Sample(const ConvexPolyhedron& p, std::mt19937& rng, int n) {
  std::vector<Eigen::Vector3d> out = p.vertices();
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    double total = 0;
    for (const Eigen::Vector3d& v : p.vertices()) {
      const double w = std::pow(u(rng), 4);
      q += w * v;
      total += w;
    }
    out.push_back(q / total);
  }
  return out;
}

RigidTransform RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> a(-kPi, kPi), p(-1, 1);
  return RigidTransform(RotationFromAngles(a(rng), a(rng), a(rng)),
                        Eigen::Vector3d(p(rng), p(rng), p(rng)));
}

TEST(SweptVolumeTest, TranslationSweepContainsTheObjectAt100PosesAlongTheMotion) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    const Primitive prim =
        trial % 2 ? Primitive::Cylinder(0.3, 0.8) : Primitive::Cuboid(0.5, 0.3, 0.9);
    const ConvexPolyhedron poly = ConvexPolyhedron::FromPrimitive(prim, RandomPose(rng));
    const Eigen::Vector3d motion(d(rng), d(rng), d(rng));
    const ConvexPolyhedron swept = SweptByTranslation(poly, motion);
    const FramedBox box = PathBox(poly.vertices(), poly.Centroid(), motion);
    const FramedBox tight = PathBox(poly.vertices(), poly.Centroid(), motion, true);
    const std::vector<Eigen::Vector3d> points = Sample(poly, rng, 40);
    for (int k = 0; k <= 99; ++k) {
      const Eigen::Vector3d shift = motion * (k / 99.0);
      for (const Eigen::Vector3d& p : points) {
        EXPECT_TRUE(swept.Contains(p + shift, 1e-9));
        EXPECT_TRUE(box.Contains(p + shift, 1e-9));
        EXPECT_TRUE(tight.Contains(p + shift, 1e-9));
      }
    }
    // The exact sweep is the hull: its volume is the object's plus the extruded silhouette, never
    // more than the path box's; the minimum-area box is never larger than the plain one.
    EXPECT_LE(swept.Volume(), box.Volume() + 1e-9);
    EXPECT_LE(tight.Volume(), box.Volume() + 1e-9);
  }
}

TEST(SweptVolumeTest, ExactSweepOfABoxAlongAnAxisIsALongerBox) {
  const ConvexPolyhedron box = ConvexPolyhedron::FromBox({{0, 0, 0}, {1, 1, 1}});
  const ConvexPolyhedron swept = SweptByTranslation(box, {2, 0, 0});
  EXPECT_NEAR(swept.Volume(), 3.0, 1e-12);
  // Diagonally: the hull of two unit cubes offset by (1, 1, 0).
  EXPECT_NEAR(SweptByTranslation(box, {1, 1, 0}).Volume(), 1.0 + 2.0 * 1.0, 1e-12);
}

TEST(SweptVolumeTest, MinimumAreaRectangleOfATurnedSquare) {
  std::vector<Eigen::Vector2d> square;
  for (int k = 0; k < 4; ++k) {
    const double a = 0.3 + k * kPi / 2;
    square.emplace_back(std::cos(a), std::sin(a));
  }
  const OrientedRectangle r = MinimumAreaRectangle(square);
  EXPECT_NEAR(r.Area(), 2.0, 1e-12);  // side sqrt(2), while its axis-aligned box is larger
  for (const auto& p : square) EXPECT_TRUE(r.Contains(p, 1e-12));
}

TEST(SweptVolumeTest, RotationSweepContainsTheObjectAt100Angles) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ang(-3, 3);
  for (int trial = 0; trial < 30; ++trial) {
    const Primitive prim =
        trial % 2 ? Primitive::Cylinder(0.3, 0.8) : Primitive::Cuboid(0.5, 0.3, 0.9);
    // Half the trials put the axis through the object (the theta > pi split).
    RigidTransform X_WC = RandomPose(rng);
    if (trial % 4 < 2) X_WC = RigidTransform(X_WC.rotation(), Eigen::Vector3d(0.05, -0.05, 0.2));
    const ConvexPolyhedron poly = ConvexPolyhedron::FromPrimitive(prim, X_WC);
    const RigidTransform X_WA(RotationFromAngles(0.1 * trial, 0.2, 0), Eigen::Vector3d(0, 0, 0.1));
    const double angle = ang(rng);
    SpatialObject obj;
    obj.solids.push_back(MakeSolid("S", poly));
    const SpatialObject swept = SweepRotation(obj, X_WA, angle);
    const std::vector<AnnulusSection> sections = SweptByRotation(poly, X_WA, angle);
    const Eigen::Vector3d axis = X_WA.rotation().col(2);
    const std::vector<Eigen::Vector3d> points = Sample(poly, rng, 20);
    for (int k = 0; k <= 99; ++k) {
      const RigidTransform turn(
          RotationAbout(axis, angle * k / 99.0),
          X_WA.translation() - RotationAbout(axis, angle * k / 99.0) * X_WA.translation());
      for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d q = turn * p;
        bool in_section = false;
        for (const AnnulusSection& s : sections)
          in_section = in_section || s.Contains(X_WA.inverse() * q, 1e-9);
        EXPECT_TRUE(in_section) << trial << " " << k;
        bool in_prisms = false;
        for (const Solid& s : swept.solids) in_prisms = in_prisms || s.poly_W.Contains(q, 1e-9);
        EXPECT_TRUE(in_prisms) << trial << " " << k;
      }
    }
  }
}

TEST(SweptVolumeTest, AxisThroughTheObjectSplitsItAtThetaPi) {
  // A box straddling the axis: two half sections, each with its own exact z range (Fig 4.19).
  // The box is tilted so that its halves have different z ranges.
  const ConvexPolyhedron box =
      ConvexPolyhedron::FromBox(Box3::Around(Eigen::Vector3d::Zero(), {0.5, 0.5, 0.1}),
                                RigidTransform(RotationX(0.4), Eigen::Vector3d::Zero()));
  const std::vector<AnnulusSection> s = SectionsOf(box, RigidTransform());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].theta.width, kPi, 1e-9);
  EXPECT_NEAR(s[0].r.lo, 0.0, 1e-12);
  // The half with y >= 0 is raised by the tilt, the other lowered.
  EXPECT_GT(s[0].z.lo, s[1].z.lo + 0.1);
  EXPECT_LT(s[0].z.Length(), box.BoundingBox().Size().z());
  // Off the axis the smallest radius is the distance to the nearest face, not to a vertex.
  const ConvexPolyhedron off = ConvexPolyhedron::FromBox({{1, -1, 0}, {2, 1, 1}});
  const std::vector<AnnulusSection> o = SectionsOf(off, RigidTransform());
  ASSERT_EQ(o.size(), 1u);
  EXPECT_NEAR(o[0].r.lo, 1.0, 1e-12);
  EXPECT_NEAR(o[0].r.hi, std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(o[0].theta.width, 2 * std::atan(1.0), 1e-12);
}

TEST(SweptVolumeTest, ACylinderSlidingAlongItsAxisKeepsItsThroughHole) {
  // A tube moving along its axis: its bore stays empty, so a pin in the bore is not hit.
  Part tube;
  tube.name = "TUBE";
  Component c;
  c.name = "CYL";
  c.primitive = Primitive::Cylinder(0.2, 0.3);
  tube.components.push_back(c);
  c.name = "BORE";
  c.primitive = Primitive::Cylinder(0.1, 0.3, true);
  c.parent = 0;
  tube.components.push_back(c);
  const SpatialObject moving = PartObject(tube, {}, 0);
  const SpatialObject swept = SweepTranslation(moving, {0, 0, 1});
  ASSERT_EQ(swept.holes.size(), 1u);
  ASSERT_EQ(swept.solids[0].holes.size(), 1u);
  ASSERT_TRUE(swept.solids[0].cylinder);
  EXPECT_NEAR(swept.solids[0].cylinder->half_length, 0.65, 1e-12);
  // Moving sideways the bore is not a channel: it is dropped.
  EXPECT_TRUE(SweepTranslation(moving, {1, 0, 0}).solids[0].holes.empty());
}

}  // namespace
}  // namespace lama::spatial
