#include "engine/spatial/contacts.h"

#include <gtest/gtest.h>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::spatial {
namespace {

TEST(ContactsTest, TranslationTravelIsExact) {
  // A unit cube moving along x by 3 towards a block 1.25 in ahead: contact from 1.25 to 3.
  const SpatialWorld world({BoxObject("BLOCK", ObjectKind::kFixture, {1, 1, 1},
                                      RigidTransform(Eigen::Vector3d(2.25, 0.4, 0)))});
  const SpatialObject cube = BoxObject("CUBE", ObjectKind::kVolume, {1, 1, 1}, {});
  const ContactHistory h = TranslationContacts(world, cube, {3, 0, 0});
  ASSERT_FALSE(h.clear);
  ASSERT_EQ(h.contacts.size(), 1u);
  EXPECT_NEAR(h.contacts[0].travel.Hull().lo, 1.25, 2e-6);
  EXPECT_NEAR(h.contacts[0].travel.Hull().hi, 3.0, 1e-12);
  EXPECT_NEAR(*h.FirstContact(), 1.25, 2e-6);
  // The contact volume in the path frame (origin at the cube's center) starts at the block's face.
  EXPECT_NEAR(h.contacts[0].box_P.lo.z(), 1.75, 1e-6);
  // Moving the other way: clear at stage 1.
  EXPECT_TRUE(TranslationContacts(world, cube, {-3, 0, 0}).clear);
}

TEST(ContactsTest, TheHandComingDownOnThePistonTouchesAtTheGap) {
  const SceneModel scene = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/piston_start.yaml");
  const RobotModel robot = LoadRobot(std::string(LAMA_SOURCE_DIR) + "/robots/little_robot.yaml");
  const ScenePoses poses = NominalScenePoses(scene);
  const SpatialWorld world = BuildSceneWorld(scene, poses);
  const Eigen::Vector3d top =
      poses.X_WP[static_cast<std::size_t>(scene.FindPart("PISTON"))].translation() +
      Eigen::Vector3d(0, 0, 0.275);
  // Fingers 0.4 apart (narrower than the piston), tips 0.3 above its top, moving down 1 in.
  const SpatialObject hand =
      HandObject(robot.hand, RigidTransform(top + Eigen::Vector3d(0, 0, 0.3)), 0.4);
  const ContactHistory h = TranslationContacts(world, hand, {0, 0, -1});
  ASSERT_FALSE(h.contacts.empty());
  EXPECT_NEAR(*h.FirstContact(), 0.3, 2e-6);
  for (const PotentialContact& c : h.contacts) {
    if (c.world_label == "PISTON BODY") {
      EXPECT_NEAR(c.travel.Hull().lo, 0.3, 2e-6);
    }
  }
  // Both fingers reach the piston at the same travel: ambiguous is about other objects only.
  EXPECT_GT(h.stats.pair_tests, 0);
  EXPECT_EQ(h.stats.queries, 2);
}

TEST(ContactsTest, ARodSlidingOntoAPinAlongItsAxisTouchesNothingWhenCentered) {
  const SceneModel scene = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
  const Part& rod = scene.part(scene.FindPart("ROD"));
  const Part& pin = scene.part(scene.FindPart("PIN"));
  // The pin along x; the rod's small-end hole coaxial, 0.1 in beyond the pin's tip.
  const RigidTransform X_W_pin(RotationY(kPi / 2), Eigen::Vector3d::Zero());
  const RigidTransform X_C_hole = rod.component(rod.FindComponent("PIN-END-HOLE")).X_PC;
  auto rod_at = [&](const Eigen::Vector3d& offset) {
    const RigidTransform X_W_hole(RotationY(kPi / 2),
                                  Eigen::Vector3d(0.275 + 0.08 + 0.1, 0, 0) + offset);
    return PartObject(rod, X_W_hole * X_C_hole.inverse(), 0);
  };
  const SpatialWorld world({PartObject(pin, X_W_pin, 1)});
  const ContactHistory centered =
      TranslationContacts(world, rod_at(Eigen::Vector3d::Zero()), {-0.3, 0, 0});
  EXPECT_TRUE(centered.contacts.empty());
  // 0.01 in off the axis, the small end's face meets the pin's tip after 0.1 in.
  const ContactHistory off = TranslationContacts(world, rod_at({0, 0.01, 0}), {-0.3, 0, 0});
  ASSERT_EQ(off.contacts.size(), 1u);
  EXPECT_EQ(off.contacts[0].moving_label, "PISTON-ROD PIN-END-CYL");
  EXPECT_NEAR(off.contacts[0].travel.Hull().lo, 0.1, 2e-6);
}

TEST(ContactsTest, RotationRangesContainEveryTouchingAngle) {
  // A bar turning about z through its end sweeps into a post.
  const SpatialWorld world({BoxObject("POST", ObjectKind::kFixture, {0.2, 0.2, 1},
                                      RigidTransform(Eigen::Vector3d(0.0, 0.8, 0)))});
  const SpatialObject bar = BoxObject("BAR", ObjectKind::kVolume, {1.0, 0.1, 0.3},
                                      RigidTransform(Eigen::Vector3d(0.5, 0, 0)));
  const double angle = kPi;
  const ContactHistory h = RotationContacts(world, bar, {}, angle);
  ASSERT_EQ(h.contacts.size(), 1u);
  int touching = 0;
  for (int k = 0; k <= 360; ++k) {
    const double a = angle * k / 360;
    const SpatialObject turned = bar.Moved(RigidTransform(RotationZ(a), Eigen::Vector3d::Zero()));
    if (!Intersect(world, turned).empty()) {
      ++touching;
      EXPECT_TRUE(h.contacts[0].travel.Contains(a, 1e-9)) << a;
    }
  }
  EXPECT_GT(touching, 5);
  // The annulus sections alone would give most of the half turn (the axis passes through the
  // bar's end); refined, the range is the true one, about 80 to 97 degrees, within the tolerance.
  EXPECT_LT(h.contacts[0].travel.Measure(), Degrees(25));
  EXPECT_GT(h.contacts[0].travel.Hull().lo, Degrees(75));
}

// The same for a negative turn, and about an axis that is not W's z: the sweep is the same
// however the rotation frame is placed, only the direction of turning matters.
TEST(ContactsTest, NegativeTurnsAndTiltedAxesFindTheSameContacts) {
  const SpatialWorld world({BoxObject("POST", ObjectKind::kFixture, {0.2, 0.2, 1},
                                      RigidTransform(Eigen::Vector3d(0.0, -0.8, 0)))});
  const SpatialObject bar = BoxObject("BAR", ObjectKind::kVolume, {1.0, 0.1, 0.3},
                                      RigidTransform(Eigen::Vector3d(0.5, 0, 0)));
  const ContactHistory h = RotationContacts(world, bar, {}, -kPi);
  ASSERT_EQ(h.contacts.size(), 1u);
  EXPECT_GT(h.contacts[0].travel.Hull().lo, Degrees(75));
  EXPECT_LT(h.contacts[0].travel.Hull().lo, Degrees(90));
  EXPECT_TRUE(RotationContacts(world, bar, {}, kPi / 2).clear);
  // Turning by +a about -z is turning by -a about +z.
  const RigidTransform X_WA(RotationX(kPi), Eigen::Vector3d::Zero());
  const ContactHistory flipped = RotationContacts(world, bar, X_WA, kPi);
  ASSERT_EQ(flipped.contacts.size(), 1u);
  EXPECT_NEAR(flipped.contacts[0].travel.Hull().lo, h.contacts[0].travel.Hull().lo, 2e-3);
  // A whole world turned about x: the axis along W's y.
  const RigidTransform X_tilt(RotationX(kPi / 2), Eigen::Vector3d(0.3, 0.2, 0.1));
  const SpatialWorld tilted({world.object(0).Moved(X_tilt)});
  const ContactHistory t = RotationContacts(tilted, bar.Moved(X_tilt), X_tilt, -kPi);
  ASSERT_EQ(t.contacts.size(), 1u);
  EXPECT_NEAR(t.contacts[0].travel.Hull().lo, h.contacts[0].travel.Hull().lo, 2e-3);
}

}  // namespace
}  // namespace lama::spatial
