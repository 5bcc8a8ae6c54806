#include "renders/camera.h"

#include <Eigen/Geometry>
#include <cmath>

#include "engine/common/units.h"

namespace lama::render {

std::string_view ToString(CameraKind kind) {
  return kind == CameraKind::kOverview ? "overview" : "closeup";
}

std::optional<CameraKind> CameraKindFromString(std::string_view name) {
  if (name == "overview") return CameraKind::kOverview;
  if (name == "closeup" || name == "close-up") return CameraKind::kCloseup;
  return std::nullopt;
}

CameraOptions CameraOptions::Overview() {
  CameraOptions c;
  c.kind = CameraKind::kOverview;
  c.azimuth = Degrees(-60);
  c.elevation = Degrees(32);
  c.fov_y = Degrees(30);
  return c;
}

CameraOptions CameraOptions::Closeup() {
  CameraOptions c;
  c.kind = CameraKind::kCloseup;
  c.azimuth = Degrees(-75);
  c.elevation = Degrees(15);
  c.fov_y = Degrees(30);
  c.field = 1.4;
  return c;
}

std::string Validate(const CameraOptions& camera) {
  if (!std::isfinite(camera.azimuth)) return "azimuth must be finite";
  if (!(std::abs(camera.elevation) < Degrees(90))) {
    return "elevation must be within (-90, 90) deg";
  }
  if (!(camera.fov_y >= Degrees(1) && camera.fov_y <= Degrees(120))) {
    return "field of view must be within [1, 120] deg";
  }
  if (camera.kind == CameraKind::kCloseup && !(camera.field > 0 && std::isfinite(camera.field))) {
    return "close-up field must be a positive length";
  }
  if (camera.target_T && !camera.target_T->allFinite()) return "target must be finite";
  return {};
}

std::optional<Eigen::Vector2d> View::Project(const Eigen::Vector3d& p_T, int width,
                                             int height) const {
  const Eigen::Vector4d clip = projection * view * p_T.homogeneous();
  if (clip.w() <= 1e-12) return std::nullopt;
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  return Eigen::Vector2d((x_ndc + 1) / 2 * width, (1 - y_ndc) / 2 * height);
}

View LookAt(const Eigen::Vector3d& eye_T, const Eigen::Vector3d& target_T, double fov_y,
            double aspect, double near, double far) {
  View v;
  v.eye_T = eye_T;
  v.target_T = target_T;
  v.near = near;
  v.far = far;
  const Eigen::Vector3d f = (target_T - eye_T).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(f.dot(up)) > 0.999) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  v.view.setIdentity();
  v.view.block<1, 3>(0, 0) = s.transpose();
  v.view.block<1, 3>(1, 0) = u.transpose();
  v.view.block<1, 3>(2, 0) = -f.transpose();
  v.view(0, 3) = -s.dot(eye_T);
  v.view(1, 3) = -u.dot(eye_T);
  v.view(2, 3) = f.dot(eye_T);
  const double t = 1.0 / std::tan(fov_y / 2);
  v.projection.setZero();
  v.projection(0, 0) = t / aspect;
  v.projection(1, 1) = t;
  v.projection(2, 2) = -(far + near) / (far - near);
  v.projection(2, 3) = -2 * far * near / (far - near);
  v.projection(3, 2) = -1;
  return v;
}

View ResolveView(const CameraOptions& camera, const Framing& framing,
                 const std::optional<Eigen::Vector3d>& focus_T, double aspect) {
  const Eigen::Vector3d dir(std::cos(camera.elevation) * std::cos(camera.azimuth),
                            std::cos(camera.elevation) * std::sin(camera.azimuth),
                            std::sin(camera.elevation));
  const double fov_x = 2 * std::atan(aspect * std::tan(camera.fov_y / 2));
  Eigen::Vector3d target;
  double distance = 0;
  if (camera.kind == CameraKind::kOverview) {
    target = camera.target_T.value_or(framing.center_T);
    // The sphere fits the narrower of the two fields of view.
    distance = framing.radius / std::sin(std::min(camera.fov_y, fov_x) / 2);
  } else {
    target = camera.target_T ? *camera.target_T : focus_T.value_or(framing.default_focus_T);
    distance = camera.field / 2 / std::tan(fov_x / 2);
  }
  // Near and far planes bracket the cell: nothing of interest is nearer than a tenth of the
  // distance, and the table (at most a few feet) lies within far.
  return LookAt(target + distance * dir, target, camera.fov_y, aspect, distance * 0.05,
                distance * 4 + 40);
}

}  // namespace lama::render
