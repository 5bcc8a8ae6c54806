#include "engine/constraints/placement.h"

#include <gtest/gtest.h>

#include "engine/common/units.h"

namespace lama {
namespace {

PlacementConstraint Make(PlacementRelation rel, const Primitive& a, FeatureKind fa,
                         const Primitive& b, FeatureKind fb, const RigidTransform& X_B_base = {}) {
  PlacementConstraint c;
  c.relation = rel;
  c.related = *GetFeature(a, fa);
  c.base = *GetFeature(b, fb);
  c.base.X_CF = X_B_base * c.base.X_CF;
  return c;
}

TEST(PlacementTest, Figure3_2AgainstFillsARowAndTheHalfSumDistance) {
  // (AGAINST (A LEFT) (B FRONT)): A's y axis becomes B's -x axis, and A's center lies on the
  // constraint plane half the sum of the two sizes along B's x from B's center.
  const Primitive A = Primitive::Cuboid(0.4, 0.6, 0.8);
  const Primitive B = Primitive::Cuboid(1.0, 1.2, 1.4);
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kAgainst, A, FeatureKind::kLeft, B, FeatureKind::kFront)});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT((r.X_BO.rotation().col(1) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_NEAR(r.X_BO.translation().x(), (1.0 + 0.6) / 2, 1e-12);
  // The free directions are completed towards the hint (the base's center).
  EXPECT_NEAR(r.X_BO.translation().y(), 0, 1e-12);
  EXPECT_NEAR(r.X_BO.translation().z(), 0, 1e-12);
}

TEST(PlacementTest, TwoPerpendicularAgainstsFixEverythingButOneTranslation) {
  const Primitive A = Primitive::Cuboid(0.2, 0.2, 0.2);
  const Primitive B = Primitive::Cuboid(2, 2, 2);
  // A's BOTTOM on B's TOP and A's BACK aligned with B's BACK face plane (ALIGNED+, coplanar).
  const RigidTransform hint(RotationZ(0.3), Eigen::Vector3d(0.5, 0.7, 3));
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kAgainst, A, FeatureKind::kBottom, B, FeatureKind::kTop),
       Make(PlacementRelation::kAlignedPlus, A, FeatureKind::kBack, B, FeatureKind::kBack)},
      hint);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.X_BO.translation().z(), 1.1, 1e-12);
  EXPECT_NEAR(r.X_BO.translation().x(), -0.9, 1e-12);
  EXPECT_NEAR(r.X_BO.translation().y(), 0.7, 1e-12);  // the free direction keeps the hint
  EXPECT_TRUE(r.X_BO.rotation().isIdentity(1e-12));
}

TEST(PlacementTest, OverlapIsEnforced) {
  // A hint far off the face is pulled back until the faces overlap (III.2.4, Fig 3.4a).
  const Primitive A = Primitive::Cuboid(0.2, 0.2, 0.2);
  const Primitive B = Primitive::Cuboid(1, 1, 1);
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kAgainst, A, FeatureKind::kBottom, B, FeatureKind::kTop)},
      RigidTransform(Eigen::Vector3d(5, 0, 0)));
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.X_BO.translation().x(), 0.5 + 0.1, 1e-12);
}

TEST(PlacementTest, CylinderSideAgainstAFace) {
  const Primitive cyl = Primitive::Cylinder(0.3, 1.0);
  const Primitive table = Primitive::Cuboid(10, 10, 1);
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kAgainst, cyl, FeatureKind::kSide, table, FeatureKind::kTop)});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.X_BO.rotation().col(2).z(), 0, 1e-12);  // lying down
  EXPECT_NEAR(r.X_BO.translation().z(), 0.5 + 0.3, 1e-12);
}

TEST(PlacementTest, ConflictsAreReported) {
  const Primitive A = Primitive::Cuboid(0.2, 0.2, 0.2);
  const Primitive B = Primitive::Cuboid(1, 1, 1);
  // BOTTOM against TOP and TOP against TOP cannot both hold.
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kAgainst, A, FeatureKind::kBottom, B, FeatureKind::kTop),
       Make(PlacementRelation::kAgainst, A, FeatureKind::kTop, B, FeatureKind::kTop)});
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.message.empty());
}

TEST(PlacementTest, FacingOnlyConstrainsOrientation) {
  const Primitive A = Primitive::Cuboid(0.2, 0.2, 0.2);
  const Primitive B = Primitive::Cuboid(1, 1, 1);
  const RigidTransform hint(Eigen::Vector3d(3, 4, 5));
  PlacementResult r = SolvePlacement(
      {Make(PlacementRelation::kFacingMinus, A, FeatureKind::kTop, B, FeatureKind::kTop)}, hint);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.X_BO.rotation().col(2).z(), -1, 1e-12);
  EXPECT_LT((r.X_BO.translation() - hint.translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace lama
