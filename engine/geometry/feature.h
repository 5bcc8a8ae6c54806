#pragma once
// Named features of primitives (thesis III.2.1): the flat faces of cuboids and the ends of
// cylinders, the curved side of cylinders, and the center.
//
// Face names are those of the object's own frame (docs/notation.md): TOP +z, BOTTOM -z,
// FRONT +x, BACK -x, LEFT +y, RIGHT -y. This is the only assignment consistent with both of the
// thesis's examples: Fig 3.2 ((AGAINST (A LEFT) (B FRONT)) makes A's y axis B's -x axis) and II.3
// (the rod's cylinders ALIGNED with the bar's FRONT have their axes along the bar's x, as LINK's
// (ANGLES 0 pi/2 0) gives).
//
// Every feature has a frame F in the component frame C (X_CF):
// - a face: origin at the face's center, z along the outward normal, x and y in the face (for the
//   four side faces of a cuboid, y is the cuboid's z); `half_extents` or `radius` give its size;
// - SIDE: origin at the cylinder's center, z along its axis (the same as CENTER's frame);
// - CENTER: the component frame itself; its z is the principal axis (a cylinder's axis, the z axis
//   of a cuboid).
// Holes have the features of the volume they remove, with the same frames; the material around a
// hole faces the opposite way.

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "engine/geometry/primitive.h"
#include "engine/geometry/rigid_transform.h"

namespace lama {

enum class FeatureKind { kTop, kBottom, kFront, kBack, kLeft, kRight, kSide, kCenter };

std::string_view ToString(FeatureKind kind);  // "TOP", ...
std::optional<FeatureKind> FeatureKindFromString(std::string_view upper_name);

enum class FeatureShape { kRectangle, kDisc, kCylinderSide, kPoint };

struct Feature {
  FeatureKind kind = FeatureKind::kCenter;
  FeatureShape shape = FeatureShape::kPoint;
  RigidTransform X_CF;                                     // feature frame in the component frame
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  // kRectangle: half sizes along F's x, y
  double radius = 0.0;                                     // kDisc, kCylinderSide
  double length = 0.0;                                     // kCylinderSide: along F's z

  bool is_face() const { return shape == FeatureShape::kRectangle || shape == FeatureShape::kDisc; }
  // Outward normal in C (faces only; for SIDE and CENTER this is the axis).
  Eigen::Vector3d normal_C() const { return X_CF.rotation().col(2); }
  // The principal axis in C: the normal of a face, the axis of a SIDE, C's z for CENTER.
  Eigen::Vector3d axis_C() const { return X_CF.rotation().col(2); }
};

// The features a primitive type has: cuboids TOP BOTTOM FRONT BACK LEFT RIGHT CENTER; cylinders TOP
// BOTTOM SIDE CENTER.
std::vector<FeatureKind> FeatureKindsOf(PrimitiveType type);
// The feature of `primitive`, or nothing when the type has no such feature (a cuboid's SIDE).
std::optional<Feature> GetFeature(const Primitive& primitive, FeatureKind kind);

}  // namespace lama
