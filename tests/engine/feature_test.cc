#include "engine/geometry/feature.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"

namespace lama {
namespace {

Primitive TestCuboid() { return Primitive::Cuboid(0.3, 0.5, 0.7); }
Primitive TestCylinder() { return Primitive::Cylinder(0.25, 0.9); }

// For a face feature: its origin is on the solid's boundary, stepping along the normal leaves the
// solid and stepping against it enters; the face's in-plane axes are perpendicular to the normal
// and the frame is right-handed.
void ExpectFaceIsOutward(const Primitive& prim, const Feature& f) {
  const Eigen::Vector3d o = f.X_CF.translation();
  const Eigen::Vector3d n = f.normal_C();
  EXPECT_TRUE(prim.ContainsPoint(o, 1e-12)) << ToString(f.kind);
  EXPECT_FALSE(prim.ContainsPoint(o + 1e-3 * n)) << ToString(f.kind);
  EXPECT_TRUE(prim.ContainsPoint(o - 1e-3 * n)) << ToString(f.kind);
  EXPECT_NEAR(f.X_CF.rotation().col(0).dot(n), 0, 1e-15);
  EXPECT_NEAR(f.X_CF.rotation().determinant(), 1, 1e-12);
}

TEST(FeatureTest, CuboidFacesHaveTheThesisNames) {
  const Primitive c = TestCuboid();
  const std::pair<FeatureKind, Eigen::Vector3d> expected[] = {
      {FeatureKind::kTop, Eigen::Vector3d::UnitZ()},
      {FeatureKind::kBottom, -Eigen::Vector3d::UnitZ()},
      {FeatureKind::kFront, Eigen::Vector3d::UnitX()},
      {FeatureKind::kBack, -Eigen::Vector3d::UnitX()},
      {FeatureKind::kLeft, Eigen::Vector3d::UnitY()},
      {FeatureKind::kRight, -Eigen::Vector3d::UnitY()}};
  for (const auto& [kind, normal] : expected) {
    std::optional<Feature> f = GetFeature(c, kind);
    ASSERT_TRUE(f) << ToString(kind);
    EXPECT_TRUE(f->is_face());
    EXPECT_LT((f->normal_C() - normal).norm(), 1e-15) << ToString(kind);
    // The face center is half the cuboid's size along the normal.
    EXPECT_NEAR(f->X_CF.translation().dot(normal), c.HalfExtents().dot(normal.cwiseAbs()), 1e-15);
    ExpectFaceIsOutward(c, *f);
  }
  EXPECT_FALSE(GetFeature(c, FeatureKind::kSide));
}

TEST(FeatureTest, FaceExtentsCoverTheFace) {
  const Primitive c = TestCuboid();
  for (FeatureKind kind : FeatureKindsOf(c.type)) {
    std::optional<Feature> f = GetFeature(c, kind);
    ASSERT_TRUE(f);
    if (!f->is_face()) continue;
    // The four corners of the face rectangle are vertices of the cuboid.
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const Eigen::Vector3d corner =
            f->X_CF * Eigen::Vector3d(sx * f->half_extents.x(), sy * f->half_extents.y(), 0);
        EXPECT_LT((corner.cwiseAbs() - c.HalfExtents()).norm(), 1e-15) << ToString(kind);
      }
    }
  }
}

TEST(FeatureTest, CylinderFeatures) {
  const Primitive c = TestCylinder();
  std::optional<Feature> top = GetFeature(c, FeatureKind::kTop);
  std::optional<Feature> bottom = GetFeature(c, FeatureKind::kBottom);
  std::optional<Feature> side = GetFeature(c, FeatureKind::kSide);
  std::optional<Feature> center = GetFeature(c, FeatureKind::kCenter);
  ASSERT_TRUE(top && bottom && side && center);
  EXPECT_LT((top->normal_C() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((bottom->normal_C() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(top->radius, 0.25);
  ExpectFaceIsOutward(c, *top);
  ExpectFaceIsOutward(c, *bottom);
  EXPECT_EQ(side->shape, FeatureShape::kCylinderSide);
  EXPECT_LT((side->axis_C() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(side->length, 0.9);
  EXPECT_TRUE(center->X_CF.IsApprox(RigidTransform(), 0));
  for (FeatureKind k :
       {FeatureKind::kFront, FeatureKind::kBack, FeatureKind::kLeft, FeatureKind::kRight}) {
    EXPECT_FALSE(GetFeature(c, k)) << ToString(k);
  }
}

TEST(FeatureTest, FramesAndNormalsUnderArbitraryRotations) {
  // Placing a primitive at X_WC moves every feature's frame to X_WC * X_CF; the world normal is
  // the rotated normal and stays outward for the placed solid.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> pos(-2, 2);
  for (const Primitive& prim : {TestCuboid(), TestCylinder()}) {
    for (int trial = 0; trial < 100; ++trial) {
      const RigidTransform X_WC = RigidTransform::FromAnglesOffset(
          {ang(rng), ang(rng) / 2, ang(rng)}, {pos(rng), pos(rng), pos(rng)});
      const RigidTransform X_CW = X_WC.inverse();
      for (FeatureKind kind : FeatureKindsOf(prim.type)) {
        const Feature f = *GetFeature(prim, kind);
        const RigidTransform X_WF = X_WC * f.X_CF;
        const Eigen::Vector3d n_W = X_WF.rotation().col(2);
        EXPECT_LT((n_W - X_WC.RotateVector(f.normal_C())).norm(), 1e-12);
        if (!f.is_face()) continue;
        const Eigen::Vector3d o_W = X_WF.translation();
        EXPECT_TRUE(prim.ContainsPoint(X_CW * o_W, 1e-9));
        EXPECT_FALSE(prim.ContainsPoint(X_CW * (o_W + 1e-3 * n_W)));
        EXPECT_TRUE(prim.ContainsPoint(X_CW * (o_W - 1e-3 * n_W)));
      }
    }
  }
}

TEST(PrimitiveTest, PolygonPrismContainsCylinderAndBoxIsExact) {
  const Primitive c = Primitive::Cylinder(0.2, 1.0);
  ASSERT_EQ(c.Vertices().size(), 16u);
  double max_x = 0;
  for (const Eigen::Vector3d& v : c.Vertices()) max_x = std::max(max_x, v.x());
  // Circumscribed octagon with faces normal to x and y: the box is exactly +-r.
  EXPECT_NEAR(max_x, 0.2, 1e-15);
  for (const Plane& p : c.FacePlanes()) {
    // Every face plane is at least r from the axis (the circle is inside every half-space).
    if (std::abs(p.normal.z()) < 0.5) {
      EXPECT_NEAR(p.offset, 0.2, 1e-15);
    }
    for (const Eigen::Vector3d& v : c.Vertices()) EXPECT_LE(p.normal.dot(v), p.offset + 1e-12);
  }
}

TEST(PrimitiveTest, VolumesAndValidation) {
  EXPECT_DOUBLE_EQ(Primitive::Cuboid(1, 2, 3).Volume(), 6.0);
  EXPECT_NEAR(Primitive::Cylinder(1, 2).Volume(), 2 * kPi, 1e-12);
  EXPECT_EQ(Primitive::Cuboid(1, 2, 3).Validate(), "");
  EXPECT_NE(Primitive::Cuboid(1, 0, 3).Validate(), "");
  EXPECT_NE(Primitive::Cylinder(-1, 2).Validate(), "");
  EXPECT_NE(Primitive::Cylinder(1, std::nan("")).Validate(), "");
}

}  // namespace
}  // namespace lama
