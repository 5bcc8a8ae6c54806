#pragma once
// Interaction volumes (thesis III.3.1, V.2.1): the space an object may occupy when its pose is only
// known to lie in a range - from placement uncertainty, from constraints that leave degrees of
// freedom, or from positioning errors of the manipulator.
//
// III.3.1's recipe: the rotation volume first (the object turned over its range about x, the
// result about y, that about z), then that volume moved over the translation ranges. Here each
// rotation stage replaces every point by the polygon circumscribing its arc (its ends and the
// tangent intersections, arcs of at most pi/8), and the translation is applied exactly through the
// support function of the translation region, so the result - a convex polyhedron with the
// object's own face normals, the frame's axes and 26 lattice directions - always contains every
// pose of the range. With no rotation and a box of translations it is the exact Minkowski sum.
//
// Cascading (V.2.1, Figs 5.6-5.7): the interaction volume of the outermost link over its range is
// attached to its parent as part of it, and the parent's volume over its own range is computed,
// and so on to the root.

#include <vector>

#include "engine/model/scene_model.h"
#include "engine/spatial/world.h"

namespace lama::spatial {

// A range of poses about a nominal one, in the axes of a frame B: the pivot moves by any
// translation in `translation` plus any vector of length <= xy_radius in B's xy plane, and the
// object turns about the pivot by Rz(c) Ry(b) Rx(a) with a, b, c in the ranges (radians).
// A pose of the range: X_B(delta) = Trans(pivot + t) * Rz(c) Ry(b) Rx(a) * Trans(-pivot) * X_B.
struct PoseUncertainty {
  Box3 translation = Box3::Point(Eigen::Vector3d::Zero());  // in B (in)
  double xy_radius = 0.0;                                   // in
  Interval rot_x = Interval::Point(0.0);
  Interval rot_y = Interval::Point(0.0);
  Interval rot_z = Interval::Point(0.0);

  // A scene placement's declared uncertainty (V.2.1): within `position` in T's xy plane, +-z along
  // T's z, +-angle about T's z.
  static PoseUncertainty FromPlacement(const PlacementUncertainty& u);
  bool IsZero() const;
  // The pose of the range for the given parameters (for tests and sampling): the transform that
  // moves the nominal object, X_BB'.
  static RigidTransform Perturbation(const Eigen::Vector3d& pivot_B, const Eigen::Vector3d& t_B,
                                     double a, double b, double c);
};

// Points in B enclosing the rotation volume of `points_B` about `pivot_B` over the ranges.
std::vector<Eigen::Vector3d> RotationVolumePoints(const std::vector<Eigen::Vector3d>& points_B,
                                                  const Eigen::Vector3d& pivot_B,
                                                  const PoseUncertainty& u);

// The interaction volume of a convex polyhedron given in B, about `pivot_B`.
ConvexPolyhedron InteractionVolume(const ConvexPolyhedron& poly_B, const Eigen::Vector3d& pivot_B,
                                   const PoseUncertainty& u);

// Every solid of an object (in W) replaced by its interaction volume; the range is in the axes of
// B (X_WB) about `pivot_W`. A cylinder whose axis the range does not turn stays a cylinder, fatter
// and longer by the translations, so INTERSECTION keeps its exact coaxial-hole test. Holes are
// dropped ("ignoring holes", III.3.1).
SpatialObject InteractionVolumeObject(const SpatialObject& object_W, const RigidTransform& X_WB,
                                      const Eigen::Vector3d& pivot_W, const PoseUncertainty& u);

// One link of a chain of attached frames (Fig 5.6): solids rigidly attached to link L, in L's
// frame; L's nominal pose in its parent P; and L's uncertainty in P's axes about L's origin.
struct UncertainLink {
  SpatialObject solids_L;
  RigidTransform X_PL;
  PoseUncertainty uncertainty;
};

// The interaction volume of the whole chain in the frame of chain[0]'s parent (the root):
// chain.back() is the outermost link (Fig 5.7's step 1), each volume being attached to the link
// before it (step 2).
SpatialObject CascadedInteractionVolume(const std::vector<UncertainLink>& chain);

}  // namespace lama::spatial
