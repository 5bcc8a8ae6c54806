#include "engine/spatial/intersection.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "tests/spatial/true_geometry.h"

namespace lama::spatial {
namespace {

using testing::InTrueSolid;
using testing::SolidComponents;

Component Comp(std::string name, Primitive p, const RigidTransform& X_PC = {}, int parent = -1) {
  Component c;
  c.name = std::move(name);
  c.primitive = p;
  c.X_parent_C = X_PC;
  c.X_PC = X_PC;
  c.parent = parent;
  return c;
}

// A random part: a cuboid or a cylinder, sometimes with a second solid and sometimes a hole.
Part RandomPart(std::mt19937& rng, const std::string& name) {
  std::uniform_real_distribution<double> size(0.2, 0.8);
  std::uniform_int_distribution<int> coin(0, 1);
  Part part;
  part.name = name;
  if (coin(rng)) {
    part.components.push_back(Comp("A", Primitive::Cuboid(size(rng), size(rng), size(rng))));
  } else {
    part.components.push_back(Comp("A", Primitive::Cylinder(size(rng) / 2, size(rng))));
  }
  if (coin(rng)) {
    part.components.push_back(Comp("B", Primitive::Cylinder(0.15, 0.6),
                                   RigidTransform(RotationY(kPi / 2), Eigen::Vector3d(0.3, 0, 0)),
                                   0));
  }
  if (coin(rng)) {
    // A through-hole along the first solid's z.
    part.components.push_back(Comp("H", Primitive::Cylinder(0.08, 2.0, true), RigidTransform(), 0));
  }
  return part;
}

RigidTransform RandomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> a(-kPi, kPi);
  std::uniform_real_distribution<double> p(-spread, spread);
  return RigidTransform(RotationFromAngles(a(rng), a(rng), a(rng)),
                        Eigen::Vector3d(p(rng), p(rng), p(rng)));
}

TEST(IntersectionTest, BoxesContainEverySampledPointOfTheTrueIntersection) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Part pa = RandomPart(rng, "P");
    const Part pb = RandomPart(rng, "Q");
    const RigidTransform X_a = RandomPose(rng, 0.2);
    const RigidTransform X_b = RandomPose(rng, 0.2);
    const SpatialWorld world({PartObject(pb, X_b, 1)});
    const SpatialObject query = PartObject(pa, X_a, 0);
    const RigidTransform X_WG = RandomPose(rng, 1.0);  // boxes in a random frame G
    const IntersectionReport report = Intersect(world, query, X_WG);
    const std::vector<int> sa = SolidComponents(pa), sb = SolidComponents(pb);
    for (int s = 0; s < 3000; ++s) {
      const Eigen::Vector3d p = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.8;
      for (std::size_t i = 0; i < sa.size(); ++i) {
        if (!InTrueSolid(pa, X_a, sa[i], p)) continue;
        for (std::size_t j = 0; j < sb.size(); ++j) {
          if (!InTrueSolid(pb, X_b, sb[j], p)) continue;
          ++checked;
          bool found = false;
          for (const IntersectionVolume& v : report.volumes) {
            if (v.query_solid == static_cast<int>(i) && v.world.solid == static_cast<int>(j) &&
                v.box_G.Contains(X_WG.inverse() * p, 1e-9)) {
              found = true;
            }
          }
          EXPECT_TRUE(found) << "trial " << trial << " point " << p.transpose();
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);  // the test did sample intersections
}

TEST(IntersectionTest, ApartObjectsDoNotIntersect) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const Part pa = RandomPart(rng, "P");
    const Part pb = RandomPart(rng, "Q");
    const SpatialObject a = PartObject(pa, RandomPose(rng, 0.1), 0);
    SpatialObject b = PartObject(pb, RandomPose(rng, 0.1), 1);
    // Move b away along a random direction until the two bounding spheres are apart.
    const Eigen::Vector3d dir = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const double ra = a.Bounds().HalfSize().norm(), rb = b.Bounds().HalfSize().norm();
    const Eigen::Vector3d gap = a.Bounds().Center() - b.Bounds().Center() + dir * (ra + rb + 1e-3);
    b = b.Moved(RigidTransform(gap));
    EXPECT_TRUE(Intersect(SpatialWorld({b}), a).empty()) << trial;
  }
  // Aligned cuboids a hair apart, and exactly touching (an AGAINST): nothing.
  const SpatialObject c1 = BoxObject("C1", ObjectKind::kFixture, {1, 1, 1}, {});
  const SpatialObject c2 = BoxObject("C2", ObjectKind::kFixture, {1, 1, 1},
                                     RigidTransform(Eigen::Vector3d(1 + 1e-6, 0.3, 0)));
  const SpatialObject c3 = BoxObject("C3", ObjectKind::kFixture, {1, 1, 1},
                                     RigidTransform(Eigen::Vector3d(1, 0.3, 0.2)));
  EXPECT_TRUE(Intersect(SpatialWorld({c2}), c1).empty());
  EXPECT_TRUE(Intersect(SpatialWorld({c3}), c1).empty());
  // Overlapping by 0.01: one volume, exact (up to the default inflate of -1e-9 in).
  const SpatialObject c4 = BoxObject("C4", ObjectKind::kFixture, {1, 1, 1},
                                     RigidTransform(Eigen::Vector3d(0.99, 0.3, 0)));
  const IntersectionReport r = Intersect(SpatialWorld({c4}), c1);
  ASSERT_EQ(r.volumes.size(), 1u);
  EXPECT_NEAR(r.volumes[0].volume, 0.01 * 0.7 * 1.0, 1e-8);
  EXPECT_NEAR(r.volumes[0].box_G.lo.x(), 0.49, 1e-8);
  EXPECT_NEAR(r.volumes[0].box_G.hi.y(), 0.5, 1e-8);
}

class PinInHoleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
    const Part& rod = scene_.part(scene_.FindPart("ROD"));
    X_W_rod_ = RigidTransform(RotationFromAngles(0.3, 0.2, 0.1), Eigen::Vector3d(1, 2, 3));
    X_W_hole_ = X_W_rod_ * rod.component(rod.FindComponent("PIN-END-HOLE")).X_PC;
    world_ = SpatialWorld({PartObject(rod, X_W_rod_, 0)});
  }
  // The pin (axis = its z) at X_hole_pin in the rod's small-end hole frame.
  IntersectionReport PinAt(const RigidTransform& X_hole_pin) {
    const Part& pin = scene_.part(scene_.FindPart("PIN"));
    return Intersect(world_, PartObject(pin, X_W_hole_ * X_hole_pin, 1));
  }
  SceneModel scene_;
  RigidTransform X_W_rod_, X_W_hole_;
  SpatialWorld world_;
};

TEST_F(PinInHoleTest, ACoaxialPinTurnedAboutItsAxisIsInsideTheHole) {
  // Radius 0.0805 in a hole of 0.081: 0.0005 in of clearance. The octagonal prisms of pin and hole
  // turned by 22.5 degrees would overlap at the corners; the exact test says the pin is inside.
  for (double turn : {0.0, kPi / 8, 0.3, 1.0}) {
    EXPECT_TRUE(PinAt(RigidTransform(RotationZ(turn), Eigen::Vector3d::Zero())).empty()) << turn;
  }
  EXPECT_TRUE(PinAt(RigidTransform(Eigen::Vector3d(0.0004, 0, 0.1))).empty());
  // Tilted by 0.5 mrad it still fits over the hole's 0.16 in (0.08 * 5e-4 = 4e-5 in of sway).
  EXPECT_TRUE(PinAt(RigidTransform(RotationX(5e-4), Eigen::Vector3d::Zero())).empty());
}

TEST_F(PinInHoleTest, APinAgainstTheWallIntersectsTheSmallEnd) {
  const IntersectionReport off = PinAt(RigidTransform(Eigen::Vector3d(0.01, 0, 0)));
  ASSERT_FALSE(off.empty());
  EXPECT_EQ(off.volumes[0].world_label, "PISTON-ROD PIN-END-CYL");
  // Tilted by 0.05 rad the pin's ends hit the hole's wall.
  EXPECT_FALSE(PinAt(RigidTransform(RotationX(0.05), Eigen::Vector3d::Zero())).empty());
  // Without the hole (holes ignored) the pin meets the small end's solid.
  IntersectOptions no_holes;
  no_holes.holes = false;
  const Part& pin = scene_.part(scene_.FindPart("PIN"));
  EXPECT_FALSE(Intersect(world_, PartObject(pin, X_W_hole_, 1), {}, no_holes).empty());
}

TEST(IntersectionTest, ACylinderAgainstASlantedFaceTouchesWithoutIntersecting) {
  // A roller resting on a face turned 30 degrees: its octagonal prism would poke into the face,
  // the true cylinder only touches it.
  const RigidTransform X_wall(RotationX(Degrees(30)), Eigen::Vector3d::Zero());
  const SpatialObject wall = BoxObject("WALL", ObjectKind::kFixture, {2, 1, 1}, X_wall);
  const Eigen::Vector3d n = X_wall.rotation().col(2);  // the wall's top face normal
  const RigidTransform X_roller(RotationY(kPi / 2), n * (0.5 + 0.2));
  SpatialObject roller;
  roller.solids.push_back(MakeSolid("ROLLER", -1, Primitive::Cylinder(0.2, 1.0), X_roller));
  EXPECT_FALSE(ConvexPolyhedron::FromPrimitive(Primitive::Cylinder(0.2, 1.0), X_roller)
                   .Intersect(wall.solids[0].poly_W)
                   .IsEmpty());
  EXPECT_TRUE(Intersect(SpatialWorld({wall}), roller).empty());
  // 0.001 in lower it does meet the wall.
  EXPECT_FALSE(Intersect(SpatialWorld({wall}), roller.Moved(RigidTransform(-0.001 * n))).empty());
  // The same the other way round (the cylinder in the world).
  EXPECT_TRUE(Intersect(SpatialWorld({roller}), wall).empty());
}

TEST(IntersectionCountTest, TheTreeFindsExactlyTheOverlappingBoxes) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> p(-5, 5);
  std::vector<SpatialObject> objects;
  for (int i = 0; i < 200; ++i) {
    objects.push_back(BoxObject("B" + std::to_string(i), ObjectKind::kFixture, {0.3, 0.3, 0.3},
                                RigidTransform(Eigen::Vector3d(p(rng), p(rng), 0))));
  }
  const SpatialWorld world(objects);
  for (int q = 0; q < 50; ++q) {
    const SpatialObject probe = BoxObject("PROBE", ObjectKind::kVolume, {1, 1, 1},
                                          RigidTransform(Eigen::Vector3d(p(rng), p(rng), 0)));
    const IntersectionReport r = Intersect(world, probe);
    int brute = 0;
    for (const SpatialObject& o : objects) brute += o.Bounds().OverlapsInterior(probe.Bounds());
    EXPECT_EQ(r.stats.volumes_found, brute);
    EXPECT_EQ(static_cast<int>(r.volumes.size()), brute);
    EXPECT_LE(r.stats.pair_tests, brute + 8);  // the tree prunes nearly everything else
    EXPECT_EQ(r.stats.queries, 1);
    EXPECT_LT(r.stats.bvh_nodes_visited, 200);
  }
}

TEST(IntersectionSceneTest, TheHandAboveThePistonMeetsItOnlyWhenLowered) {
  const SceneModel scene = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/piston_start.yaml");
  const RobotModel robot = LoadRobot(std::string(LAMA_SOURCE_DIR) + "/robots/little_robot.yaml");
  const SpatialWorld world = BuildSceneWorld(scene, NominalScenePoses(scene));
  const RigidTransform X_W_piston =
      NominalScenePoses(scene).X_WP[static_cast<std::size_t>(scene.FindPart("PISTON"))];
  const Eigen::Vector3d top = X_W_piston.translation() + Eigen::Vector3d(0, 0, 0.275);
  // Fingers open wider than the piston, tips 0.1 in above its top: nothing.
  const RigidTransform X_WH(top + Eigen::Vector3d(0, 0, 0.1));
  EXPECT_TRUE(Intersect(world, HandObject(robot.hand, X_WH, 0.8)).empty());
  // Lowered 0.2 in with the fingers closed to 0.5 in (outside the cavity, 0.469 in wide along
  // the hand's x): both fingers meet the piston's body; the boxes, in the hand frame, span the
  // fingers' inner faces.
  const RigidTransform X_WH_low(top + Eigen::Vector3d(0, 0, -0.2));
  const IntersectionReport r = Intersect(world, HandObject(robot.hand, X_WH_low, 0.5), X_WH_low);
  ASSERT_EQ(r.volumes.size(), 2u);
  for (const IntersectionVolume& v : r.volumes) {
    EXPECT_EQ(v.world_label, "PISTON BODY");
    EXPECT_NEAR(v.box_G.lo.z(), 0.0, 1e-9);  // the finger tips
    EXPECT_NEAR(v.box_G.hi.z(), 0.2, 1e-9);  // the piston's top
    EXPECT_NEAR(std::min(std::abs(v.box_G.lo.x()), std::abs(v.box_G.hi.x())), 0.25, 1e-9);
    // About the piston's axis (a polar grasp set's frame): the fingers meet it within its radius,
    // on opposite sides (theta about 0 and pi), between its top and 0.2 below.
    const RigidTransform X_WA(X_W_piston.translation());
    const std::vector<spatial::AnnulusSection> polar = CylindricalRanges(v, X_WA);
    ASSERT_FALSE(polar.empty());
    double highest = -1;
    for (const AnnulusSection& s : polar) {
      EXPECT_GE(s.r.lo, 0.25 - 1e-9);
      EXPECT_LE(s.r.hi, 0.2945 / std::cos(kPi / 8) + 1e-9);
      EXPECT_GE(s.z.lo, 0.275 - 0.2 - 1e-9);  // the finger tips
      EXPECT_LT(s.theta.width, kPi / 2);
      highest = std::max(highest, s.z.hi);
    }
    EXPECT_NEAR(highest, 0.275,
                1e-9);  // the piston's top (its open end: the pieces skirt the cavity)
  }
}

}  // namespace
}  // namespace lama::spatial
