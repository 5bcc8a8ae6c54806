#pragma once
// Internal to engine/physics (includes Bullet): the one length scale at the physics boundary.
//
// Bullet works best with objects of 0.05 to 10 units and has absolute tolerances sized for such
// objects; inches (the piston parts are 0.1-0.6 in) sit at its low edge. Inside the world, the
// length unit is the millimetre (25.4 per inch): the parts are 4-15 units, the 0.0005 in
// clearance 0.0127 units. Mass stays in kilograms and time in seconds, so a Bullet force is
// kg mm / s^2 = 1e-3 N, an impulse 1e-3 N s, a torque 1e-6 N m, an inertia kg mm^2.

#include <btBulletDynamicsCommon.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/rigid_transform.h"

namespace lama::physics {

inline constexpr double kUnitsPerInch = 25.4;         // Bullet length units (mm) per inch
inline constexpr double kNewtonsPerUnitForce = 1e-3;  // kg mm / s^2
inline constexpr double kNmPerUnitTorque = 1e-6;      // kg mm^2 / s^2

inline btVector3 ToBtPoint(const Eigen::Vector3d& p_in) {
  return btVector3(p_in.x() * kUnitsPerInch, p_in.y() * kUnitsPerInch, p_in.z() * kUnitsPerInch);
}
inline btVector3 ToBtDirection(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d FromBtPoint(const btVector3& p) {
  return Eigen::Vector3d(p.x(), p.y(), p.z()) / kUnitsPerInch;
}
inline Eigen::Vector3d FromBtDirection(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

inline btMatrix3x3 ToBt(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}
inline Eigen::Matrix3d FromBt(const btMatrix3x3& m) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = m[i][j];
  }
  return R;
}

inline btTransform ToBt(const RigidTransform& X) {
  return btTransform(ToBt(X.rotation()), ToBtPoint(X.translation()));
}
// Through the normalized quaternion, so the rotation is orthonormal to rounding.
inline RigidTransform FromBt(const btTransform& X) {
  const btQuaternion q = X.getRotation().normalized();
  const Eigen::Quaterniond e(q.w(), q.x(), q.y(), q.z());
  return RigidTransform(e.toRotationMatrix(), FromBtPoint(X.getOrigin()));
}

}  // namespace lama::physics
