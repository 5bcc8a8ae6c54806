// Grasp sets and pruning on small hand-made parts: counts, frames, set operations, holes, PGSET[1]
// pruning with the wrist turned away from a side obstacle (IV.4.2, Fig 4.10).

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/model/loader.h"
#include "planner/pickplace/pickplace.h"

namespace lama::pickplace {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A scene of the given parts on a table; every part is aluminium.
SceneModel Scene(std::string parts) {
  for (std::size_t at = parts.find("    components:"); at != std::string::npos;
       at = parts.find("    components:", at + 40))
    parts.insert(at, "    material: aluminium\n");
  return LoadSceneText(
      "lama: scene\nunits: in\ninclude: [materials.yaml]\nworkcell: {table: {size: [12, 12, "
      "1]}}\n" +
          parts,
      "test.yaml", std::string(LAMA_SOURCE_DIR) + "/scenes");
}

RobotModel Robot() { return LoadRobot(std::string(LAMA_SOURCE_DIR) + "/robots/little_robot.yaml"); }

TEST(Gset, CuboidHasTwelveLgsetsAndTwoAccessible) {
  const SceneModel scene = Scene(
      "parts:\n  - name: BLOCK\n    components: [{name: B, type: cuboid, size: [0.4, 0.6, 1.0]}]\n"
      "placements: [{part: BLOCK, pose: {position: [0, 0, 0.5]}}]\n");
  const RobotModel robot = Robot();
  const GraspWorld w = MakeGraspWorld(scene, robot, spatial::NominalScenePoses(scene), 0);
  const std::vector<PrunedGset> gs = GraspSets(w, RigidTransform(Eigen::Vector3d(0, 0, 0.5)));
  int lgsets = 0, accessible = 0, pgset2 = 0;
  for (const PrunedGset& g : gs) {
    if (g.gset.kind == GsetKind::kLgset) ++lgsets;
    if (g.gset.kind == GsetKind::kPgset2) ++pgset2;
    if (g.accessible) {
      ++accessible;
      EXPECT_EQ(g.gset.kind, GsetKind::kLgset);
      EXPECT_NE(g.gset.side.find("from TOP"), std::string::npos);
      // The wrist stands FZ above the tips: tips lower than the top minus FZ put it in the block.
      EXPECT_NEAR(g.legal.Bounds().lo.y(), 0.5 - robot.hand.finger_size.z(), 1e-6);
      EXPECT_NEAR(g.legal.Bounds().hi.y(), 0.5, 1e-9);
    }
  }
  EXPECT_EQ(lgsets, 12);
  EXPECT_EQ(pgset2, 12);
  EXPECT_EQ(accessible, 2);  // IV.5: "a cuboid has only two LGSETs accessible at any time"
}

TEST(Gset, SetOperationsWithinAType) {
  const SceneModel scene = Scene(
      "parts:\n  - name: BLOCK\n    components: [{name: B, type: cuboid, size: [0.4, 0.6, "
      "1.0]}]\n");
  const std::vector<Gset> gs = GsetsOfComponent(scene.part(0), 0, RigidTransform(), 0.8);
  Gset a = gs[0], b = gs[0];
  b.range = spatial::BoxSet2(spatial::Box2({0, 0}, {1, 1}));
  const double area = a.range.Volume();
  EXPECT_NEAR(Intersection(a, b).range.Volume(), area / 4, 1e-12);
  EXPECT_NEAR(Difference(a, b).range.Volume(), 3 * area / 4, 1e-12);
  EXPECT_NEAR(Union(a, b).range.Volume(), area + 1 - area / 4, 1e-12);
  EXPECT_THROW(Intersection(gs[0], gs[1]), InternalError);  // different surfaces
}

TEST(Gset, HoleRemovesGraspableSurface) {
  // VII.2 item 3: a hole through the grasped faces removes the finger-tip positions over it.
  const SceneModel scene = Scene(
      "parts:\n  - name: PLATE\n    components:\n"
      "      - {name: B, type: cuboid, size: [0.2, 1.0, 1.0]}\n"
      "      - {name: H, type: cylinder-hole, radius: 0.1, length: 0.2, link: {to: B, angles: [0, "
      "pi/2, 0]}}\n");
  const Part& part = scene.part(0);
  for (const Gset& g : GsetsOfComponent(part, 0, RigidTransform(), 0.8)) {
    if (g.kind != GsetKind::kLgset || g.side.rfind("FRONT/BACK", 0) != 0) continue;
    EXPECT_NEAR(g.range.Volume(), 1.0 - 0.2 * 0.2, 1e-9) << g.side;
    EXPECT_FALSE(g.range.Contains(Eigen::Vector2d(0, 0)));
    EXPECT_TRUE(g.range.Contains(Eigen::Vector2d(0.3, 0.3)));
  }
}

TEST(Gset, StandingCylinderPgset1AvoidsSideBlockByTurningTheWrist) {
  // Fig 4.10: a cylinder standing on the table, a tall block beside it, outside the circle of
  // diameter min(WX, WY) about the axis: the wrist is turned away from it rather than raised.
  const SceneModel scene = Scene(
      "parts:\n  - name: CAN\n    components: [{name: C, type: cylinder, radius: 0.2, length: "
      "0.6}]\n  - name: BLOCK\n    components: [{name: B, type: cuboid, size: [0.2, 0.2, 1.5]}]\n"
      "placements:\n  - {part: CAN, pose: {position: [0, 0, 0.3]}}\n"
      "  - {part: BLOCK, pose: {position: [0.6, 0, 0.75]}}\n");
  const RobotModel robot = Robot();
  const GraspWorld w = MakeGraspWorld(scene, robot, spatial::NominalScenePoses(scene), 0);
  const std::vector<PrunedGset> gs = GraspSets(w, RigidTransform(Eigen::Vector3d(0, 0, 0.3)));
  const PrunedGset* top = nullptr;
  for (const PrunedGset& g : gs) {
    if (g.gset.kind != GsetKind::kPgset1) continue;
    EXPECT_EQ(g.accessible, g.gset.side == "end TOP");
    if (g.accessible) top = &g;
  }
  ASSERT_TRUE(top);
  EXPECT_EQ(top->status(), GsetStatus::kPartlyBlocked);
  // Closing along x (theta 0) the wrist's long side (WX/2 = 0.6 in) reaches the block (0.5 in from
  // the axis); closing along y (theta 90 deg) its short side (WY/2 = 0.4 in) stops short of it.
  ASSERT_GT(robot.hand.wrist_size.x() / 2, 0.5);
  ASSERT_LT(robot.hand.wrist_size.y() / 2, 0.5);
  EXPECT_FALSE(top->legal.Contains(Eigen::Vector2d(0.0, 0.2)));
  EXPECT_TRUE(top->legal.Contains(Eigen::Vector2d(kPi / 2, 0.2)));
  // Not raised: the lowest tips are kept at that orientation.
  const double lowest = top->gset.range.Bounds().lo.y();
  EXPECT_TRUE(top->legal.Contains(Eigen::Vector2d(kPi / 2, lowest + 1e-9)));
  EXPECT_TRUE(std::any_of(top->blocked_by.begin(), top->blocked_by.end(), [](const Blocker& b) {
    return b.object == "BLOCK" && b.hand_piece == "wrist";
  }));
}

TEST(Gset, GraspRangesShrinkAlongAMotion) {
  // A block next to a wall: held still its LGSET is clear; moved towards the wall until the
  // fingers would touch it, the positions on that side are removed (IV.2).
  const SceneModel scene = Scene(
      "parts:\n  - name: BLOCK\n    components: [{name: B, type: cuboid, size: [0.3, 0.3, 0.6]}]\n"
      "  - name: WALL\n    components: [{name: W, type: cuboid, size: [0.2, 2.0, 0.3]}]\n"
      "placements:\n  - {part: BLOCK, pose: {position: [0, 0, 0.3]}}\n"
      "  - {part: WALL, pose: {position: [1.0, 0, 0.15]}}\n");
  const RobotModel robot = Robot();
  const GraspWorld w = MakeGraspWorld(scene, robot, spatial::NominalScenePoses(scene), 0);
  const RigidTransform X_WP(Eigen::Vector3d(0, 0, 0.3));
  auto fb = [](const std::vector<PrunedGset>& gs) {
    for (const PrunedGset& g : gs)
      if (g.accessible && g.gset.side.rfind("FRONT/BACK", 0) == 0) return g;
    return PrunedGset();
  };
  const PrunedGset still = fb(GraspSets(w, X_WP));
  const PrunedGset moving = fb(GraspSets(w, X_WP, Eigen::Vector3d(0.8, 0, 0)));
  EXPECT_EQ(still.status(), GsetStatus::kClear);
  EXPECT_LT(moving.LegalArea(), still.LegalArea());
  EXPECT_GT(moving.LegalArea(), 0.0);  // tips high enough pass over the wall
  EXPECT_EQ(moving.blocked_by.front().object, "WALL");
  const std::vector<PrunedGset> both =
      IntersectGraspRanges({GraspSets(w, X_WP), GraspSets(w, X_WP, Eigen::Vector3d(0.8, 0, 0))});
  EXPECT_NEAR(fb(both).LegalArea(), moving.LegalArea(), 1e-12);
}

}  // namespace
}  // namespace lama::pickplace
