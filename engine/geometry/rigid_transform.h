#pragma once
// Rigid transforms with frames in their names (docs/notation.md).
//
// `X_AB` is the pose of frame B measured and expressed in frame A: a point p_B (coordinates in B)
// has coordinates p_A = X_AB * p_B in A. Compose only where the letters match:
// X_WG = X_WB * X_BG. The thesis's AT array (II.2.1) is exactly X_AB with its rotation rows being
// B's axes in A; we store the rotation as columns (Eigen's convention), so R.col(0) is B's x axis
// expressed in A.
//
// Invariant: rotation() is orthonormal with determinant +1 (checked on construction from a matrix).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace lama {

class RigidTransform {
 public:
  RigidTransform() : R_(Eigen::Matrix3d::Identity()), p_(Eigen::Vector3d::Zero()) {}
  // Throws InternalError when R is not a rotation (orthonormal within 1e-9, det +1).
  RigidTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p);
  explicit RigidTransform(const Eigen::Vector3d& p) : R_(Eigen::Matrix3d::Identity()), p_(p) {}

  static RigidTransform Identity() { return RigidTransform(); }
  // The thesis's LINK / REFF: ANGLES (ax ay az) in radians (see RotationFromAngles) and OFFSET.
  static RigidTransform FromAnglesOffset(const Eigen::Vector3d& angles,
                                         const Eigen::Vector3d& offset);
  // Re-orthonormalizes R (for matrices assembled from floating point axes).
  static RigidTransform FromNearlyOrthonormal(const Eigen::Matrix3d& R, const Eigen::Vector3d& p);

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return p_; }
  // Thesis LINK angles of the rotation (see AnglesFromRotation).
  Eigen::Vector3d angles() const;

  RigidTransform inverse() const;
  RigidTransform operator*(const RigidTransform& X_BC) const {
    return RigidTransform(R_ * X_BC.R_, R_ * X_BC.p_ + p_, kTrusted);
  }
  // Transforms a point: p_A = X_AB * p_B.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_B) const { return R_ * p_B + p_; }
  // Rotates a free vector (a direction or a normal): v_A = R_AB v_B.
  Eigen::Vector3d RotateVector(const Eigen::Vector3d& v_B) const { return R_ * v_B; }

  bool IsApprox(const RigidTransform& other, double tolerance = 1e-9) const;
  Eigen::Isometry3d ToIsometry() const;
  std::string ToString() const;

 private:
  struct TrustedTag {};
  static constexpr TrustedTag kTrusted{};
  RigidTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p, TrustedTag) : R_(R), p_(p) {}

  Eigen::Matrix3d R_;
  Eigen::Vector3d p_;
};

// Thesis angle convention (LINK (ANGLES a b c), REFF angle lists, scene `angles:`): three rotations
// about the fixed axes of the base frame, first a about x, then b about y, then c about z:
//   R = Rz(c) * Ry(b) * Rx(a).
// This is the order in which III.3.1 builds rotation volumes (about x, then y, then z), it gives
// the REFF example of Appendix 1 ((0 0 90) degrees is a rotation about z), and with it II.3's
// (LINK SHAFT-END-CYL BAR (OFFSET 0 0 0.466) (ANGLES 0 pi/2 0)) puts the cylinder's axis along the
// bar's x axis, its FRONT normal, which is what the rod's AGAINST/ALIGNED description gives.
Eigen::Matrix3d RotationFromAngles(double ax, double ay, double az);
inline Eigen::Matrix3d RotationFromAngles(const Eigen::Vector3d& a) {
  return RotationFromAngles(a.x(), a.y(), a.z());
}
// Inverse of RotationFromAngles with ay in [-pi/2, pi/2] and ax, az in (-pi, pi]. At the
// singularity (|ay| = pi/2) ax is set to 0 and the whole rotation about z goes to az.
Eigen::Vector3d AnglesFromRotation(const Eigen::Matrix3d& R);

Eigen::Matrix3d RotationX(double angle);
Eigen::Matrix3d RotationY(double angle);
Eigen::Matrix3d RotationZ(double angle);
Eigen::Matrix3d RotationAbout(const Eigen::Vector3d& unit_axis, double angle);

// The smallest rotation taking unit vector `from` to unit vector `to` (about from x to). For
// opposite vectors, a half turn about an axis perpendicular to `from`, chosen deterministically.
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// A unit vector perpendicular to `v`, chosen deterministically.
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& v);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace lama
