#pragma once
// Cylindrical coordinates (r, theta, z) in a frame A whose z axis is an axis of rotation (thesis
// Fig 4.8): the frame of a polar grasp set (IV.4.2-IV.4.4), of a rotary motion's contact ranges
// (V.2.2) and of volumes swept by rotation (IV.7.1.2, Fig 4.18). theta is measured from A's x axis
// counter-clockwise about A's z; r is the distance from the axis.
//
// An annulus section is the set r in [r0, r1], theta on an arc, z in [z0, z1].

#include <string>
#include <vector>

#include "engine/spatial/angle_set.h"
#include "engine/spatial/convex_polyhedron.h"

namespace lama::spatial {

struct CylindricalPoint {
  double r = 0.0;
  double theta = 0.0;  // in [0, 2*pi)
  double z = 0.0;
};
CylindricalPoint ToCylindrical(const Eigen::Vector3d& p_A);
Eigen::Vector3d FromCylindrical(const CylindricalPoint& c);

struct AnnulusSection {
  Interval r;
  AngleInterval theta;
  Interval z;

  bool IsEmpty() const { return r.IsEmpty() || z.IsEmpty(); }
  bool Contains(const Eigen::Vector3d& p_A, double tolerance = 0.0) const;
  double Volume() const;
  // Bounding box in A.
  Box3 BoundingBox() const;
  // The section swept by a rotation about A's z by `angle` (either sign): the arc grows.
  AnnulusSection Swept(double angle) const;
  std::string ToString() const;
};

// Annulus sections in A that cover a convex polyhedron given in W (X_WA: A in W). The r range
// is exact (the smallest radius is the distance from the axis to the polyhedron's projection,
// which the thesis's vertex minimum overestimates), and so are theta and z. When the axis passes
// through the polyhedron, it is cut by the plane containing the axis at theta = 0 and pi into two
// halves, each with its own exact z range (the cut the thesis avoided by reusing the whole
// object's z range, IV.7.1.2 and Fig 4.19).
std::vector<AnnulusSection> SectionsOf(const ConvexPolyhedron& poly_W, const RigidTransform& X_WA);

// Convex polyhedra in W whose union contains the section: it is cut into arcs of at most
// `max_arc` rad, each the prism on the polygon bounded by the chord of its inner arc, its two
// radial sides and the tangents to its outer arc at the ends (outside the outer circle by at most
// r1 * (1 / cos(max_arc / 2) - 1)).
std::vector<ConvexPolyhedron> EnclosingPolyhedra(const AnnulusSection& section,
                                                 const RigidTransform& X_WA,
                                                 double max_arc = 0.39269908169872414);

}  // namespace lama::spatial
