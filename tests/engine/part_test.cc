#include "engine/geometry/part.h"

#include <gtest/gtest.h>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama {
namespace {

Component MakeComponent(std::string name, Primitive prim, int parent, RigidTransform X_parent_C) {
  Component c;
  c.name = std::move(name);
  c.primitive = prim;
  c.parent = parent;
  c.X_parent_C = X_parent_C;
  return c;
}

TEST(PartTest, WorldPosesInNestedTrees) {
  // A chain A -> B -> C -> D: each pose in the part frame is the product of the links.
  Part part;
  part.name = "CHAIN";
  const RigidTransform L1 = RigidTransform::FromAnglesOffset({0.1, 0.2, 0.3}, {1, 0, 0});
  const RigidTransform L2 = RigidTransform::FromAnglesOffset({0, kPi / 2, 0}, {0, 2, 0});
  const RigidTransform L3 = RigidTransform::FromAnglesOffset({-0.4, 0, 1.0}, {0, 0, 3});
  part.components.push_back(MakeComponent("A", Primitive::Cuboid(1, 1, 1), -1, RigidTransform()));
  part.components.push_back(MakeComponent("B", Primitive::Cuboid(1, 1, 1), 0, L1));
  part.components.push_back(MakeComponent("C", Primitive::Cylinder(0.2, 1), 1, L2));
  part.components.push_back(MakeComponent("D", Primitive::Cylinder(0.1, 1, true), 2, L3));
  part.components.push_back(MakeComponent("E", Primitive::Cuboid(1, 1, 1), 0, L3));
  part.UpdatePoses();
  EXPECT_TRUE(part.component(3).X_PC.IsApprox(L1 * L2 * L3, 1e-12));
  EXPECT_TRUE(part.component(4).X_PC.IsApprox(L3, 1e-12));
  // A point fixed in D lands where the explicit chain puts it; a placed part moves it rigidly.
  const RigidTransform X_WP = RigidTransform::FromAnglesOffset({0.5, -0.2, 2.0}, {3, 4, 5});
  const Eigen::Vector3d p_D(0.1, 0.2, 0.3);
  const Eigen::Vector3d expected = X_WP * (L1 * (L2 * (L3 * p_D)));
  EXPECT_LT(((X_WP * part.component(3).X_PC) * p_D - expected).norm(), 1e-12);
  // Feature frames compose too.
  const RigidTransform top = *part.FeatureFrame({2, FeatureKind::kTop});
  EXPECT_TRUE(top.IsApprox(L1 * L2 * RigidTransform(Eigen::Vector3d(0, 0, 0.5)), 1e-12));
}

TEST(PartTest, FindsComponentsByNameAndAlias) {
  Part part;
  part.components.push_back(
      MakeComponent("PIN-END-HOLE", Primitive::Cylinder(0.1, 1, true), -1, {}));
  part.components[0].aliases = {"SMALL-END-HOLE"};
  EXPECT_EQ(part.FindComponent("PIN-END-HOLE"), 0);
  EXPECT_EQ(part.FindComponent("SMALL-END-HOLE"), 0);
  EXPECT_EQ(part.FindComponent("NOPE"), -1);
}

TEST(MassTest, CuboidWithCentralHole) {
  // A 1 x 1 x 1 in cube of density 1 g/cm^3 with a coaxial hole of radius 0.25 along z.
  Part part;
  part.material = "m";
  part.components.push_back(MakeComponent("CUBE", Primitive::Cuboid(1, 1, 1), -1, {}));
  part.components.push_back(MakeComponent("HOLE", Primitive::Cylinder(0.25, 1, true), 0, {}));
  part.UpdatePoses();
  const MassProperties m = part.ComputeMass([](const std::string&) { return 1.0; });
  const double vol_in3 = 1.0 - kPi * 0.0625;
  EXPECT_NEAR(m.mass_kg, vol_in3 * kCubicCmPerCubicInch / 1000, 1e-12);
  EXPECT_LT(m.com_P.norm(), 1e-12);
  // Izz = (cube: M_c (1+1)/12) - (hole: M_h r^2 / 2)
  const double kg_per_in3 = kCubicCmPerCubicInch / 1000;
  const double Izz = kg_per_in3 * 1.0 * 2.0 / 12 - kg_per_in3 * kPi * 0.0625 * 0.0625 / 2;
  EXPECT_NEAR(m.inertia_com_P(2, 2), Izz, 1e-12);
}

TEST(MassTest, OffsetPiecesMoveTheCenterOfMass) {
  Part part;
  part.material = "m";
  part.components.push_back(MakeComponent("A", Primitive::Cuboid(1, 1, 1), -1, {}));
  part.components.push_back(
      MakeComponent("B", Primitive::Cuboid(1, 1, 1), 0, RigidTransform(Eigen::Vector3d(2, 0, 0))));
  part.UpdatePoses();
  const MassProperties m = part.ComputeMass([](const std::string&) { return 2.0; });
  EXPECT_NEAR(m.com_P.x(), 1.0, 1e-12);
  // Iyy about the com: two cubes of mass M at distance 1: 2 * (M/6 + M * 1^2).
  const double M = 2.0 * kCubicCmPerCubicInch / 1000;
  EXPECT_NEAR(m.inertia_com_P(1, 1), 2 * (M / 6 + M), 1e-12);
}

TEST(MassTest, OverlappingHolesRemoveMaterialOnce) {
  // Two 0.4 x 0.4 x 1 in box holes at x = -0.1 and 0.1 in a 1 in cube: together they remove
  // 0.6 x 0.4 x 1 in^3, not 2 x 0.16 (the overlap 0.2 x 0.4 x 1 is removed once).
  Part part;
  part.material = "m";
  part.components.push_back(MakeComponent("CUBE", Primitive::Cuboid(1, 1, 1), -1, {}));
  for (double x : {-0.1, 0.1}) {
    part.components.push_back(MakeComponent("HOLE", Primitive::Cuboid(0.4, 0.4, 1, true), 0,
                                            RigidTransform(Eigen::Vector3d(x, 0, 0))));
  }
  part.UpdatePoses();
  const MassProperties m = part.ComputeMass([](const std::string&) { return 1.0; });
  const double kg_per_in3 = kCubicCmPerCubicInch / 1000;
  EXPECT_NEAR(m.mass_kg, (1.0 - 0.24) * kg_per_in3, 1e-12);
  EXPECT_LT(m.com_P.norm(), 1e-12);
  // Izz: the cube's less the 0.6 x 0.4 box's (the midpoint rule leaves out each cell's own
  // inertia, d^2 / 12 of its mass: 1e-5 relative here).
  const double Izz = kg_per_in3 * (2.0 / 12 - 0.24 * (0.36 + 0.16) / 12);
  EXPECT_NEAR(m.inertia_com_P(2, 2), Izz, 1e-4 * Izz);
}

TEST(MassTest, ThroughHoleAcrossACylinderRemovesOnlyWhatIsThere) {
  // A hole of radius 0.3 across a cylinder of radius 0.5, as long as its diameter: its ends lie
  // partly outside the curved side, and only what is inside is removed. The exact volume of a
  // cylinder of radius r through one of radius R (axes crossing at right angles) is
  // 4 * integral over |u| <= r of sqrt(r^2 - u^2) sqrt(R^2 - u^2) du (by the midpoint rule here).
  Part part;
  part.material = "m";
  part.components.push_back(MakeComponent("BODY", Primitive::Cylinder(0.5, 1), -1, {}));
  part.components.push_back(
      MakeComponent("PIN-HOLE", Primitive::Cylinder(0.3, 1, true), 0,
                    RigidTransform::FromAnglesOffset({0, kPi / 2, 0}, {0, 0, 0})));
  part.UpdatePoses();
  const MassProperties m = part.ComputeMass([](const std::string&) { return 1.0; });
  const double r = 0.3, R = 0.5;
  double removed = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = -r + (i + 0.5) * 2 * r / n;
    removed += 4 * std::sqrt(r * r - u * u) * std::sqrt(R * R - u * u) * 2 * r / n;
  }
  const double kg_per_in3 = kCubicCmPerCubicInch / 1000;
  const double whole_hole = kPi * r * r * 1.0;
  EXPECT_LT(removed, whole_hole);  // the ends outside the side are not material
  // Within 1 % of those ends; subtracting the whole hole would be
  // off by all of them.
  EXPECT_NEAR(m.mass_kg, (kPi * R * R - removed) * kg_per_in3,
              1e-2 * (whole_hole - removed) * kg_per_in3);
}

TEST(MassTest, OverlappingCylinderHolesAreRemovedOnce) {
  // The piston's cavity in small: two parallel cylinder-holes of radius r, their axes d apart,
  // inside a cylinder of radius R. What they remove is their union's area, 2 pi r^2 less the lens
  // 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2), times their length - exactly, whatever the
  // grid, to the midpoint rule's error where the other hole's edge crosses the cells (0.09 % of
  // it; a square grid, whose cells also straddle the hole's own edge, is off by 0.22 %).
  const double R = 0.5, r = 0.25, d = 0.1, len = 0.6;
  Part part;
  part.material = "m";
  part.components.push_back(MakeComponent("BODY", Primitive::Cylinder(R, 1), -1, {}));
  for (const double y : {d / 2, -d / 2}) {
    part.components.push_back(MakeComponent(y > 0 ? "LEFT" : "RIGHT",
                                            Primitive::Cylinder(r, len, true), 0,
                                            RigidTransform(Eigen::Vector3d(0, y, 0))));
  }
  part.UpdatePoses();
  const MassProperties m = part.ComputeMass([](const std::string&) { return 1.0; });
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - d / 2 * std::sqrt(4 * r * r - d * d);
  const double removed = (2 * kPi * r * r - lens) * len;
  const double kg_per_in3 = kCubicCmPerCubicInch / 1000;
  EXPECT_NEAR(m.mass_kg, (kPi * R * R * 1.0 - removed) * kg_per_in3, 1.5e-3 * removed * kg_per_in3);
}

// The piston-rod of thesis II.3, once with LINK offsets and once with AGAINST / ALIGNED.
constexpr const char* kRodByLinks = R"(
materials: {al: {density: 2.7}}
parts:
  - name: ROD
    material: al
    components:
      - {name: BAR, type: cuboid, size: [0.2, 0.2, 0.62]}
      - {name: SHAFT-END-CYL, type: cylinder, radius: 0.156, length: 0.114,
         link: {to: BAR, offset: [0, 0, 0.466], angles: [0, pi/2, 0]}}
      - {name: SHAFT-END-HOLE, type: cylinder-hole, radius: 0.089, length: 0.114,
         link: {to: SHAFT-END-CYL}}
      - {name: PIN-END-CYL, type: cylinder, radius: 0.134, length: 0.16,
         link: {to: BAR, offset: [0, 0, -0.444], angles: [0, pi/2, 0]}}
      - {name: PIN-END-HOLE, type: cylinder-hole, radius: 0.081, length: 0.16,
         link: {to: PIN-END-CYL}}
)";

constexpr const char* kRodByConstraints = R"(
materials: {al: {density: 2.7}}
parts:
  - name: ROD
    material: al
    components:
      - {name: BAR, type: cuboid, size: [0.2, 0.2, 0.62]}
      - name: SHAFT-END-CYL
        type: cylinder
        radius: 0.156
        length: 0.114
        constraints:
          - (AGAINST (SHAFT-END-CYL SIDE) (BAR TOP))
          - (ALIGNED (SHAFT-END-CYL TOP) (BAR FRONT))
      - {name: SHAFT-END-HOLE, type: cylinder-hole, radius: 0.089, length: 0.114,
         link: {to: SHAFT-END-CYL}}
      - name: PIN-END-CYL
        type: cylinder
        radius: 0.134
        length: 0.16
        constraints:
          - (AGAINST (PIN-END-CYL SIDE) (BAR BOTTOM))
          - (ALIGNED (PIN-END-CYL TOP) (BAR FRONT))
      - {name: PIN-END-HOLE, type: cylinder-hole, radius: 0.081, length: 0.16,
         link: {to: PIN-END-CYL}}
)";

TEST(RodTest, ConstraintsGiveTheSameRodAsLinks) {
  const SceneModel by_links = LoadSceneText(kRodByLinks, "links.yaml");
  const SceneModel by_constraints = LoadSceneText(kRodByConstraints, "constraints.yaml");
  const Part& a = by_links.part(0);
  const Part& b = by_constraints.part(0);
  ASSERT_EQ(a.components.size(), 5u);
  ASSERT_EQ(b.components.size(), 5u);
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    EXPECT_EQ(a.components[i].name, b.components[i].name);
    EXPECT_EQ(a.components[i].parent, b.components[i].parent);
    EXPECT_TRUE(a.components[i].X_PC.IsApprox(b.components[i].X_PC, 1e-12))
        << a.components[i].name << ": " << a.components[i].X_PC.ToString() << " vs "
        << b.components[i].X_PC.ToString();
  }
  // The thesis's numbers: cylinders at z = +0.466 and -0.444 along the bar's axis, their axes
  // perpendicular to it.
  EXPECT_NEAR(b.component(1).X_PC.translation().z(), 0.466, 1e-12);
  EXPECT_NEAR(b.component(3).X_PC.translation().z(), -0.444, 1e-12);
  EXPECT_NEAR(b.component(1).X_PC.rotation().col(2).dot(Eigen::Vector3d::UnitZ()), 0, 1e-12);
}

TEST(RodTest, CylinderRestsOnTheBarFaceAtTheRadius) {
  // Moving the bar's TOP (a longer bar) moves the constrained cylinder with it.
  std::string longer = kRodByConstraints;
  longer.replace(longer.find("0.62"), 4, "0.80");
  const SceneModel s = LoadSceneText(longer, "longer.yaml");
  EXPECT_NEAR(s.part(0).component(1).X_PC.translation().z(), 0.40 + 0.156, 1e-12);
  EXPECT_NEAR(s.part(0).component(3).X_PC.translation().z(), -(0.40 + 0.134), 1e-12);
}

}  // namespace
}  // namespace lama
