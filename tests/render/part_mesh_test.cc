// The part meshes are the exact boundary of (solids - holes) on the polyhedral primitives: closed
// surfaces whose enclosed volume is the CSG volume.

#include "renders/part_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::render {
namespace {

constexpr int kSides = 48;
const SurfaceColors kColors{};

// Area of the regular n-gon circumscribed about a circle of radius r.
double PolygonArea(double r, int n = kSides) { return n * r * r * std::tan(kPi / n); }

Component Comp(std::string name, Primitive prim, int parent, RigidTransform X_PC) {
  Component c;
  c.name = std::move(name);
  c.primitive = prim;
  c.parent = parent;
  c.X_parent_C = X_PC;
  return c;
}

Part MakePart(std::vector<Component> components) {
  Part p;
  p.name = "P";
  p.components = std::move(components);
  p.UpdatePoses();
  return p;
}

double TriangleArea(const Mesh& m, std::size_t t) {
  Eigen::Vector3d v[3];
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) v[k][i] = m.positions[9 * t + 3 * k + i];
  }
  return (v[1] - v[0]).cross(v[2] - v[0]).norm() / 2;
}

double TotalArea(const Mesh& m) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) a += TriangleArea(m, t);
  return a;
}

void ExpectClosed(const Mesh& m) {
  EXPECT_LT(AreaVectorSum(m).norm(), 1e-6) << "the surface has a gap";
}

TEST(PartMeshTest, BoxWithThroughBoxHole) {
  const Part p = MakePart({Comp("B", Primitive::Cuboid(1, 1, 1), -1, {}),
                           Comp("H", Primitive::Cuboid(0.4, 0.3, 1, true), 0, {})});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  EXPECT_NEAR(SignedVolume(m), 1 - 0.4 * 0.3, 1e-6);
  // Outer faces minus two openings, plus four hole walls.
  EXPECT_NEAR(TotalArea(m), 6 - 2 * 0.12 + 2 * (0.4 + 0.3), 1e-6);
}

TEST(PartMeshTest, CylinderWithCoaxialHoleIsATube) {
  // The rod's small end (thesis II.3): radius 0.134, hole 0.081, both 0.16 long.
  const Part p = MakePart({Comp("C", Primitive::Cylinder(0.134, 0.16), -1, {}),
                           Comp("H", Primitive::Cylinder(0.081, 0.16, true), 0, {})});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  EXPECT_NEAR(SignedVolume(m), 0.16 * (PolygonArea(0.134) - PolygonArea(0.081)), 1e-7);
}

TEST(PartMeshTest, BlindHoleKeepsItsBottom) {
  // A pocket 0.3 deep from the top of a 1 in cube.
  const Part p = MakePart({Comp("B", Primitive::Cuboid(1, 1, 1), -1, {}),
                           Comp("H", Primitive::Cylinder(0.2, 0.3, true), 0,
                                RigidTransform(Eigen::Vector3d(0, 0, 0.35)))});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  EXPECT_NEAR(SignedVolume(m), 1 - 0.3 * PolygonArea(0.2), 1e-7);
  // The hole's bottom is a wall facing up; its top is an opening.
  const double side = 2 * 0.2 * std::tan(kPi / kSides) * kSides * 0.3;
  EXPECT_NEAR(TotalArea(m), 6 + side, 1e-6);
}

TEST(PartMeshTest, CrossingHolesAreOneCavity) {
  // Two square holes through a cube, along z and along x: their common cube is removed once.
  const Part p = MakePart({Comp("B", Primitive::Cuboid(1, 1, 1), -1, {}),
                           Comp("HZ", Primitive::Cuboid(0.4, 0.4, 1, true), 0, {}),
                           Comp("HX", Primitive::Cuboid(1, 0.4, 0.4, true), 0, {})});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  const double vz = 0.16, vx = 0.16, common = 0.4 * 0.4 * 0.4;
  EXPECT_NEAR(SignedVolume(m), 1 - (vz + vx - common), 1e-7);
}

TEST(PartMeshTest, TouchingSolidsHaveNoInnerWalls) {
  // Two cubes stacked face to face: one 1 x 1 x 2 box.
  const Part p = MakePart(
      {Comp("A", Primitive::Cuboid(1, 1, 1), -1, {}),
       Comp("B", Primitive::Cuboid(1, 1, 1), 0, RigidTransform(Eigen::Vector3d(0, 0, 1)))});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  EXPECT_NEAR(SignedVolume(m), 2, 1e-6);
  EXPECT_NEAR(TotalArea(m), 10, 1e-6);
}

TEST(PartMeshTest, OverlappingSolidsWithFlushFacesKeepOneCopy) {
  // Two boxes overlapping by half, tops and bottoms flush: a 1.5 x 1 x 1 box.
  const Part p = MakePart(
      {Comp("A", Primitive::Cuboid(1, 1, 1), -1, {}),
       Comp("B", Primitive::Cuboid(1, 1, 1), 0, RigidTransform(Eigen::Vector3d(0.5, 0, 0)))});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  ExpectClosed(m);
  EXPECT_NEAR(SignedVolume(m), 1.5, 1e-6);
  EXPECT_NEAR(TotalArea(m), 2 * 1.5 + 2 * 1.5 + 2 * 1, 1e-6);
}

TEST(PartMeshTest, ShippedPartsAreClosedWithTheirCsgVolumes) {
  const SceneModel scene = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
  // The rod: a bar and two tubes that touch it along a line.
  const Mesh rod = BuildPartMesh(scene.part(scene.FindPart("PISTON-ROD")), kSides, kColors);
  ExpectClosed(rod);
  EXPECT_NEAR(SignedVolume(rod),
              0.2 * 0.2 * 0.62 + 0.114 * (PolygonArea(0.156) - PolygonArea(0.089)) +
                  0.16 * (PolygonArea(0.134) - PolygonArea(0.081)),
              1e-7);
  // The piston: a body minus a pin hole crossing a cavity of three overlapping pieces.
  const Part& piston = scene.part(scene.FindPart("PISTON"));
  const Mesh pm = BuildPartMesh(piston, kSides, kColors);
  ExpectClosed(pm);
  const double body = 0.55 * PolygonArea(0.2945);
  const double cavity_pieces = 0.34 * 0.14 * 0.45 + 2 * 0.45 * PolygonArea(0.17);
  const double pin_hole = 0.589 * PolygonArea(0.081);
  const double v = SignedVolume(pm);
  // The holes overlap, so the volume removed is less than their sum and more than the cavity's
  // largest piece plus the parts of the pin hole in the bosses.
  EXPECT_GT(v, body - cavity_pieces - pin_hole);
  EXPECT_LT(v, body - 0.45 * PolygonArea(0.17) - 2 * 0.1245 * PolygonArea(0.081));
}

TEST(PartMeshTest, CylinderSidesAreShadedSmoothly) {
  const Part p = MakePart({Comp("C", Primitive::Cylinder(0.5, 1), -1, {})});
  const Mesh m = BuildPartMesh(p, kSides, kColors);
  int side_vertices = 0;
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const Eigen::Vector3d q(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]);
    const Eigen::Vector3d n(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
    if (std::abs(n.z()) > 0.5) continue;  // a cap
    ++side_vertices;
    // The normal is radial at the vertex, not the face's.
    EXPECT_NEAR(n.normalized().dot(Eigen::Vector3d(q.x(), q.y(), 0).normalized()), 1.0, 1e-6);
  }
  EXPECT_EQ(side_vertices, kSides * 6);
}

TEST(PartMeshTest, HoleWallsGetTheHoleColor) {
  const Part p = MakePart({Comp("B", Primitive::Cuboid(1, 1, 1), -1, {}),
                           Comp("H", Primitive::Cuboid(0.4, 0.3, 1, true), 0, {})});
  SurfaceColors colors;
  colors.outer = {1, 0, 0};
  colors.hole = {0, 0, 1};
  const Mesh m = BuildPartMesh(p, kSides, colors);
  double hole_area = 0, outer_area = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const double a = TriangleArea(m, t);
    (m.colors[9 * t + 2] > 0.5f ? hole_area : outer_area) += a;
  }
  EXPECT_NEAR(hole_area, 2 * (0.4 + 0.3), 1e-6);
  EXPECT_NEAR(outer_area, 6 - 2 * 0.12, 1e-6);
}

}  // namespace
}  // namespace lama::render
