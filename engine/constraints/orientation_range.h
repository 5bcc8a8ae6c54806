#pragma once
// Ranges of orientations of a constrained object (thesis III.2.3-III.2.5): the rows of its AT
// array that the constraints fill in, and the angles left free.
//
// An orientation range is one of
// - any orientation (no constraint on it);
// - a turn about an axis: R_WO = Rot(axis_W, theta) * R_WO0 with theta in an angle set - what a
//   face AGAINST a face leaves ("the objects may rotate around the normal to the constraint
//   plane"), and, with theta a single angle, a fixed orientation;
// - a turn about an axis and a spin about the object's own axis: R_WO = Rot(axis_W, theta) *
//   R_WO0 * Rot(spin_O, psi) - a cylinder's SIDE AGAINST a face ("the cylinder is also free to
//   rotate around its central axis").
// ALMOST on an axis adds `tilt`: the axis may be off by up to that angle. Turns are about axes
// through the object's reference point (the center of the constrained component), so a turn does
// not move it.

#include <string>

#include "engine/geometry/rigid_transform.h"
#include "engine/spatial/angle_set.h"
#include "engine/spatial/box.h"

namespace lama::constraints {

struct OrientationRange {
  enum class Kind { kAny, kAxis, kAxisSpin };
  Kind kind = Kind::kAny;
  Eigen::Matrix3d R_WO0 = Eigen::Matrix3d::Identity();  // the nominal orientation
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  spatial::AngleSet theta = spatial::AngleSet::Full();
  Eigen::Vector3d spin_O = Eigen::Vector3d::UnitZ();
  spatial::AngleSet psi = spatial::AngleSet::Full();
  double tilt = 0.0;  // rad

  // R_WO for the given angles.
  Eigen::Matrix3d Rotation(double theta_angle, double psi_angle = 0.0) const;
  // A rotation of the range (the first angles of the sets).
  Eigen::Matrix3d Representative() const;
  // One orientation: a single theta and no spin freedom.
  bool IsFixed() const;
  // The same range without its ALMOST tilt.
  OrientationRange WithoutTilt() const;
  std::string ToString(const Eigen::Matrix3d& R_BW, const std::string& base) const;
};

// The directions an axis u of the object (in O) takes over a range.
struct DirectionSet {
  enum class Kind { kFixed, kCircle, kAny };
  Kind kind = Kind::kAny;
  Eigen::Vector3d dir_W = Eigen::Vector3d::UnitZ();   // kFixed; kCircle: the direction at theta 0
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();  // kCircle: turned about this
  spatial::AngleSet theta = spatial::AngleSet::Full();
  double tilt = 0.0;
};
DirectionSet DirectionsOf(const OrientationRange& omega, const Eigen::Vector3d& u_O);

// Range of the angle between the directions of the set and unit v (rad, within [0, pi]).
spatial::Interval AngleTo(const DirectionSet& set, const Eigen::Vector3d& v_W);

// Bounding box, in a frame F (R_FW), of R_WO d_O over the range: where a point of the object at
// d_O from the reference point can be.
spatial::Box3 DisplacementBox(const OrientationRange& omega, const Eigen::Vector3d& d_O,
                              const Eigen::Matrix3d& R_FW);

// Bounding box of the points of an arc: w turned about unit a by the angles of `theta`.
spatial::Box3 ArcBox(const Eigen::Vector3d& a, const Eigen::Vector3d& w,
                     const spatial::AngleSet& theta);

}  // namespace lama::constraints
