#include "engine/geometry/rigid_transform.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {

RigidTransform::RigidTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) : R_(R), p_(p) {
  const double orth = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  LAMA_CHECK_MSG(std::isfinite(orth) && orth < 1e-9 && R.determinant() > 0,
                 "matrix is not a rotation");
  LAMA_CHECK_MSG(p.allFinite(), "translation is not finite");
}

RigidTransform RigidTransform::FromAnglesOffset(const Eigen::Vector3d& angles,
                                                const Eigen::Vector3d& offset) {
  return RigidTransform(RotationFromAngles(angles), offset);
}

RigidTransform RigidTransform::FromNearlyOrthonormal(const Eigen::Matrix3d& R,
                                                     const Eigen::Vector3d& p) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1;
    Q = U * svd.matrixV().transpose();
  }
  return RigidTransform(Q, p);
}

Eigen::Vector3d RigidTransform::angles() const { return AnglesFromRotation(R_); }

RigidTransform RigidTransform::inverse() const {
  Eigen::Matrix3d Rt = R_.transpose();
  return RigidTransform(Rt, -(Rt * p_), kTrusted);
}

bool RigidTransform::IsApprox(const RigidTransform& other, double tolerance) const {
  return (R_ - other.R_).cwiseAbs().maxCoeff() <= tolerance &&
         (p_ - other.p_).cwiseAbs().maxCoeff() <= tolerance;
}

Eigen::Isometry3d RigidTransform::ToIsometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = R_;
  iso.translation() = p_;
  return iso;
}

std::string RigidTransform::ToString() const {
  std::ostringstream out;
  Eigen::Vector3d a = angles();
  out << "offset (" << p_.x() << " " << p_.y() << " " << p_.z() << ") angles (" << a.x() << " "
      << a.y() << " " << a.z() << ")";
  return out.str();
}

Eigen::Matrix3d RotationX(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d RotationY(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d RotationZ(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d RotationAbout(const Eigen::Vector3d& unit_axis, double angle) {
  return Eigen::AngleAxisd(angle, unit_axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3d RotationFromAngles(double ax, double ay, double az) {
  return RotationZ(az) * RotationY(ay) * RotationX(ax);
}

Eigen::Vector3d AnglesFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(c) Ry(b) Rx(a):  R(2,0) = -sin b, R(2,1) = cos b sin a, R(2,2) = cos b cos a,
  //                         R(1,0) = sin c cos b, R(0,0) = cos c cos b.
  const double sb = std::clamp(-R(2, 0), -1.0, 1.0);
  const double b = std::asin(sb);
  double a = 0;
  double c = 0;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(R(2, 1), R(2, 2));
    c = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only a - c (b = +pi/2) or a + c (b = -pi/2) is determined; put it in c.
    a = 0;
    c = std::atan2(-R(0, 1), R(1, 1));
  }
  return {WrapAngle(a), b, WrapAngle(c)};
}

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& v) {
  Eigen::Vector3d u = v.normalized();
  // Cross with the coordinate axis least aligned with v.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (std::abs(u.y()) < std::abs(u.x()) && std::abs(u.y()) <= std::abs(u.z())) {
    axis = Eigen::Vector3d::UnitY();
  } else if (std::abs(u.z()) < std::abs(u.x()) && std::abs(u.z()) < std::abs(u.y())) {
    axis = Eigen::Vector3d::UnitZ();
  }
  return u.cross(axis).normalized();
}

Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Eigen::Vector3d f = from.normalized();
  Eigen::Vector3d t = to.normalized();
  const double cos_angle = std::clamp(f.dot(t), -1.0, 1.0);
  Eigen::Vector3d axis = f.cross(t);
  const double sin_angle = axis.norm();
  if (sin_angle < 1e-12) {
    if (cos_angle > 0) return Eigen::Matrix3d::Identity();
    return RotationAbout(AnyPerpendicular(f), kPi);
  }
  return RotationAbout(axis / sin_angle, std::atan2(sin_angle, cos_angle));
}

double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, 2 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2 * kPi;
  return wrapped;
}

}  // namespace lama
