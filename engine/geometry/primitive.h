#pragma once
// Primitive solids (thesis II.2.1, Fig 1.4): the cuboid and the cylinder, and their negative
// counterparts, the cuboid-hole and the cylinder-hole (II.2.2: holes are negative volumes).
//
// Every primitive's frame C is at its center: a cuboid spans [-x/2, x/2] x [-y/2, y/2] x
// [-z/2, z/2]; a cylinder has its axis along z and spans z in [-length/2, length/2].
//
// Cylinders are kept exact (radius, length) for constraints and mass, and approximated by a right
// prism on a regular n-gon (`sides`, 8 by default as in the thesis) for spatial modeling. The
// n-gon is circumscribed about the circle, for solids and holes alike: its faces are tangent to the
// true cylinder, so a solid's prism contains the solid (no collision is missed) and a pin in a hole
// of the same orientation stays clear of the hole's faces; a hole's corners add
// radius * (1/cos(pi/n) - 1) of room. The faces are normal to the angles 2*pi*k/n, so for n
// divisible by 4 the prism has faces normal to x and y and its bounding box is exactly +-radius.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lama {

enum class PrimitiveType { kCuboid, kCylinder, kCuboidHole, kCylinderHole };

// "cuboid", "cylinder", "cuboid-hole", "cylinder-hole".
std::string_view ToString(PrimitiveType type);
std::optional<PrimitiveType> PrimitiveTypeFromString(std::string_view name);
inline bool IsHole(PrimitiveType t) {
  return t == PrimitiveType::kCuboidHole || t == PrimitiveType::kCylinderHole;
}
inline bool IsCylindrical(PrimitiveType t) {
  return t == PrimitiveType::kCylinder || t == PrimitiveType::kCylinderHole;
}

// A half-space n . x <= d in the primitive's frame (n unit, pointing out of the solid).
struct Plane {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

struct Primitive {
  PrimitiveType type = PrimitiveType::kCuboid;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // cuboid types: full extents along x, y, z (in)
  double radius = 0.0;                             // cylinder types (in)
  double length = 0.0;                             // cylinder types, along z (in)
  int sides = 8;  // cylinder types: n-gon used for spatial modeling
  // kCylinder: a 45-degree chamfer on both ends, this long along the axis and the radius (in); 0
  // for sharp ends. The end faces shrink to radius - chamfer. The spatial model and the
  // constraints keep the enclosing cylinder (conservative for collisions); the mass and the physics
  // see the chamfer.
  double chamfer = 0.0;
  // kCylinderHole: a 45-degree chamfer, this long along the axis and this deep, on every mouth
  // where the hole opens into another hole of its host (InnerMouths in part.h: the piston's pin
  // bore into its cavity); 0 for sharp mouths. The hole's own ends stay sharp. The physics and
  // the mass see it; the spatial model and the planners keep the plain hole.
  double mouth_chamfer = 0.0;
  // The mouths chamfered, by their place along the hole's axis (z of its frame, in); empty: all.
  std::vector<double> mouth_chamfer_at;

  static Primitive Cuboid(double x, double y, double z, bool hole = false);
  static Primitive Cylinder(double radius, double length, bool hole = false, int sides = 8);

  bool is_hole() const { return IsHole(type); }
  bool is_cylindrical() const { return IsCylindrical(type); }

  // Half extents of the exact solid's bounding box in C.
  Eigen::Vector3d HalfExtents() const;
  // Exact volume (pi r^2 l for cylinders, less the chamfers), in cubic inches; positive for holes
  // too.
  double Volume() const;
  // Vertices of the polyhedral model (8 for cuboids, 2n for cylinders) in C.
  std::vector<Eigen::Vector3d> Vertices() const;
  // Outward face planes of the polyhedral model in C (6 for cuboids, n + 2 for cylinders).
  std::vector<Plane> FacePlanes() const;
  // Circumradius of the polygon used for the polyhedral model: radius / cos(pi/n).
  double PolygonCircumradius() const;
  // Whether a point of C lies inside the exact solid (boundary included, within `tolerance`).
  bool ContainsPoint(const Eigen::Vector3d& p_C, double tolerance = 0.0) const;

  // Empty when the dimensions are valid; otherwise a message such as "radius must be positive".
  std::string Validate() const;
};

}  // namespace lama
