#pragma once
// Potential contacts of single-axis motions (thesis V.2.2, "contact histories"): for the hand and
// what it holds (or their interaction volume, V.2.1) moving along one axis, which of their solids
// may touch which solids of the world, and over what range of the motion's parameter.
//
// The stages follow V.2.2. (1) A cuboid enclosing the whole motion (the path box of IV.7.1.1) is
// intersected with the world; if it meets nothing the motion is clear. (2) Each solid's exact swept
// volume is intersected, giving the contact volumes as boxes in the path frame (z from the origin
// of the motion towards its destination) - or, for rotations, annulus sections about the axis.
// (3) For translations the travel over which each solid may touch each convex piece of a contact
// volume is computed exactly (to `tolerance`): the set of displacements at which a convex solid
// meets a convex piece is an interval, found by bisection from a displacement known to touch. For
// rotations the angular ranges of the annulus sections (the thesis's) are refined by testing the
// volumes swept over sub-ranges, to a tolerance; they stay conservative.

#include <optional>
#include <vector>

#include "engine/spatial/cylindrical.h"
#include "engine/spatial/intersection.h"

namespace lama::spatial {

struct PotentialContact {
  int moving_solid = -1;  // index into the moving object's solids
  SolidRef world;
  std::string moving_label;
  std::string world_label;
  // Translation: the displacements (in, 0 to |d|) at which they may touch. Rotation: the turning
  // angles (rad, 0 to |angle|, measured in the motion's direction).
  IntervalSet travel;
  Box3 box_P;                              // translation: the contact volume in the path frame P
  std::vector<AnnulusSection> sections_A;  // rotation: the contact volume about the axis
  bool ambiguous = false;  // its travel overlaps that of a contact with another object (V.2.2 (4))
};

struct ContactHistory {
  RigidTransform X_WP;  // the path frame (translations) or the rotation frame A (rotations)
  bool clear = false;   // stage 1 met nothing: no contact is possible
  std::vector<PotentialContact> contacts;  // ordered by their earliest possible travel
  IntersectionStats stats;                 // intersection operations spent
  // The earliest travel at which any contact may happen.
  std::optional<double> FirstContact() const;
};

// The moving object translated by d (in W) from where it is.
ContactHistory TranslationContacts(const SpatialWorld& world, const SpatialObject& moving,
                                   const Eigen::Vector3d& d_W, const IntersectOptions& options = {},
                                   double tolerance = 1e-6);

// The moving object turned by `angle` (rad; positive counter-clockwise) about A's z (X_WA). The
// annulus-section ranges are refined by testing the volumes swept over sub-ranges (the hull of
// the vertices' arcs) and splitting those that touch down to `angle_tolerance`: every angle at
// which a contact is possible stays in the range.
ContactHistory RotationContacts(const SpatialWorld& world, const SpatialObject& moving,
                                const RigidTransform& X_WA, double angle,
                                const IntersectOptions& options = {},
                                double angle_tolerance = 1e-3);

}  // namespace lama::spatial
