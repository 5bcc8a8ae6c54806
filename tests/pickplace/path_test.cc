// Collision-free paths (IV.7): the rod's move of Fig 4.23, seeded random box worlds, a boxed-in
// target.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "engine/model/loader.h"
#include "planner/pickplace/pickplace.h"

namespace lama::pickplace {
namespace {

using spatial::BoxObject;
using spatial::ObjectKind;
using spatial::SpatialObject;
using spatial::SpatialWorld;

// Every segment's swept volume checked again, independently of the planner.
void ExpectCollisionFree(const SpatialWorld& world, const SpatialObject& carried,
                         const PathResult& p) {
  ASSERT_GE(p.via_W.size(), 2u);
  for (std::size_t i = 0; i + 1 < p.via_W.size(); ++i) {
    const SpatialObject at =
        carried.Moved(RigidTransform(Eigen::Vector3d(p.via_W[i] - p.via_W[0])));
    EXPECT_FALSE(SweepCollides(world, at, p.via_W[i + 1] - p.via_W[i], {}, nullptr))
        << "segment " << i;
  }
}

TEST(Path, Fig423RisesAboveThePiston) {
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/fig4_20.yaml");
  const spatial::ScenePoses poses = spatial::NominalScenePoses(s.scene);
  const int rod = s.scene.FindPart("ROD"), pin = s.scene.FindPart("PIN");
  const GraspWorld w = MakeGraspWorld(s.scene, s.robot, poses, rod);
  const RigidTransform X_WP = poses.X_WP[static_cast<std::size_t>(rod)];
  // The insertion start: the pin-end's hole on the pin's axis, 0.01 in beyond its tip.
  const Part& r = s.scene.part(rod);
  const Component& pin_end = r.component(r.FindComponent("PIN-END-CYL"));
  const RigidTransform& X_WPin = poses.X_WP[static_cast<std::size_t>(pin)];
  const Eigen::Vector3d center(X_WPin.translation().x() +
                                   s.scene.part(pin).component(0).primitive.length / 2 + 0.01 +
                                   pin_end.primitive.length / 2,
                               0, X_WPin.translation().z());
  const RigidTransform X_WP_to(Eigen::Vector3d(center - pin_end.X_PC.translation()));
  const std::optional<GraspChoice> c =
      ChooseGrasp(GraspRangesOver(w, {{X_WP, {0, 0, 0}}, {X_WP_to, {0, 0, 0}}}), w, X_WP);
  ASSERT_TRUE(c);
  const SpatialObject carried = Carried(w, *c, c->X_WH);
  const RigidTransform X_WH_to = X_WP_to * c->X_PH;
  // The simplest path, straight, meets the piston.
  std::vector<int> met;
  SweepCollides(w.world, carried, X_WH_to.translation() - c->X_WH.translation(), {}, nullptr, &met);
  EXPECT_TRUE(std::any_of(met.begin(), met.end(),
                          [&](int o) { return w.world.object(o).name == "PISTON"; }));
  PathOptions po;
  po.robot = &s.robot;
  const PathResult p = PlanPath(w.world, carried, c->X_WH, X_WH_to, po);
  ASSERT_EQ(p.status, PathStatus::kOk) << p.message;
  EXPECT_NE(std::find(p.strategies.begin(), p.strategies.end(), "rise-above"), p.strategies.end());
  EXPECT_NE(std::find(p.avoided.begin(), p.avoided.end(), "PISTON"), p.avoided.end());
  ExpectCollisionFree(w.world, carried, p);
  // The highest via point lifts the rod's bottom over the piston's top by the clearance.
  double top_z = -1e9;
  for (const Eigen::Vector3d& v : p.via_W) top_z = std::max(top_z, v.z());
  const double bottom_below_hand = carried.Bounds().lo.z() - c->X_WH.translation().z();
  const double piston_top = w.world.object(w.world.Find("PISTON")).Bounds().hi.z();
  EXPECT_GE(top_z + bottom_below_hand, piston_top + po.clearance - 1e-9);
  EXPECT_GE(p.clearance, 0.0);
}

// A random world: a table and `n` boxes on it within [-2, 2]^2.
SpatialWorld RandomWorld(std::mt19937* rng, int n) {
  std::vector<SpatialObject> objects;
  objects.push_back(BoxObject("TABLE", ObjectKind::kTable, {12, 12, 1},
                              RigidTransform(Eigen::Vector3d(0, 0, -0.5))));
  std::uniform_real_distribution<double> pos(-2, 2), size(0.2, 0.8), height(0.2, 1.5);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d s(size(*rng), size(*rng), height(*rng));
    objects.push_back(BoxObject("BOX" + std::to_string(i), ObjectKind::kFixture, s,
                                RigidTransform(Eigen::Vector3d(pos(*rng), pos(*rng), s.z() / 2))));
  }
  return SpatialWorld(objects);
}

TEST(Path, RandomBoxWorldsNeverCollide) {
  std::mt19937 rng(20240606);
  std::uniform_real_distribution<double> pos(-2.2, 2.2), z(0.15, 0.6);
  const SpatialObject load =
      BoxObject("LOAD", ObjectKind::kVolume, {0.2, 0.2, 0.3}, RigidTransform());
  int ok = 0, tried = 0;
  for (int world = 0; world < 12; ++world) {
    const SpatialWorld w = RandomWorld(&rng, 8);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::Vector3d a(pos(rng), pos(rng), z(rng)), b(pos(rng), pos(rng), z(rng));
      const SpatialObject at = load.Moved(RigidTransform(a));
      PathOptions po;
      po.max_queries = 1500;
      const PathResult p = PlanPath(w, at, RigidTransform(a), RigidTransform(b), po);
      if (p.status == PathStatus::kStartInCollision || p.status == PathStatus::kGoalInCollision)
        continue;
      ++tried;
      if (p.status != PathStatus::kOk) continue;
      ++ok;
      EXPECT_EQ(p.via_W.front(), a);
      EXPECT_EQ(p.via_W.back(), b);
      ExpectCollisionFree(w, at, p);
    }
  }
  EXPECT_GT(tried, 10);
  EXPECT_GT(ok, tried / 2);  // most free pairs are joined (the rest return a status, never a path)
}

TEST(Path, BoxedInTargetHasNoPath) {
  // A closed box of six walls around the goal: nothing reaches it, so no path, not a colliding one.
  std::vector<SpatialObject> objects;
  objects.push_back(BoxObject("TABLE", ObjectKind::kTable, {12, 12, 1},
                              RigidTransform(Eigen::Vector3d(0, 0, -0.5))));
  const Eigen::Vector3d c(1, 1, 0.6);
  const double inner = 0.5, wall = 0.1;
  for (int k = 0; k < 3; ++k) {
    for (int s : {-1, 1}) {
      Eigen::Vector3d size = Eigen::Vector3d::Constant(2 * inner + 2 * wall);
      size[k] = wall;
      Eigen::Vector3d at = c;
      at[k] += s * (inner + wall / 2);
      objects.push_back(BoxObject("WALL" + std::to_string(2 * k + (s > 0)), ObjectKind::kFixture,
                                  size, RigidTransform(at)));
    }
  }
  const SpatialWorld w(objects);
  const Eigen::Vector3d a(-1.5, -1.5, 0.4);
  const SpatialObject load =
      BoxObject("LOAD", ObjectKind::kVolume, {0.2, 0.2, 0.2}, RigidTransform(a));
  const PathResult p = PlanPath(w, load, RigidTransform(a), RigidTransform(c));
  EXPECT_EQ(p.status, PathStatus::kNoPath) << p.message;
  EXPECT_TRUE(p.via_W.empty());
  // The same box with its top removed: rising above it and coming down into it works.
  objects.erase(objects.begin() + 6);  // WALL5: the top
  const SpatialWorld open(objects);
  const PathResult q = PlanPath(open, load, RigidTransform(a), RigidTransform(c));
  ASSERT_EQ(q.status, PathStatus::kOk) << q.message;
  ExpectCollisionFree(open, load, q);
}

TEST(Path, LateralDetourUnderAnOverhang) {
  // A slab overhead between start and goal makes rising useless (it is higher than the z travel
  // allows the load to clear): the planner goes around it.
  std::vector<SpatialObject> objects;
  objects.push_back(BoxObject("TABLE", ObjectKind::kTable, {12, 12, 1},
                              RigidTransform(Eigen::Vector3d(0, 0, -0.5))));
  objects.push_back(BoxObject("WALL", ObjectKind::kFixture, {0.2, 1.0, 4.0},
                              RigidTransform(Eigen::Vector3d(0, 0, 2.0))));
  const SpatialWorld w(objects);
  const Eigen::Vector3d a(-1, 0, 0.5), b(1, 0, 0.5);
  const SpatialObject load =
      BoxObject("LOAD", ObjectKind::kVolume, {0.2, 0.2, 0.2}, RigidTransform(a));
  RobotModel robot;
  robot.axis(Axis::kZ).present = true;
  robot.axis(Axis::kZ).min = 0.0;
  robot.axis(Axis::kZ).max = 3.0;
  PathOptions po;
  po.robot = &robot;
  const PathResult p = PlanPath(w, load, RigidTransform(a), RigidTransform(b), po);
  ASSERT_EQ(p.status, PathStatus::kOk) << p.message;
  EXPECT_NE(std::find(p.strategies.begin(), p.strategies.end(), "lateral-detour"),
            p.strategies.end());
  ExpectCollisionFree(w, load, p);
}

}  // namespace
}  // namespace lama::pickplace
