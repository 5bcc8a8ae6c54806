#pragma once
// Cameras: an overview of the workcell that stays fixed for a whole video, and a close-up that
// follows the insertion (the snapshot's focus point).
//
// A camera looks at a target point in T from a direction given by azimuth (about T's z, measured
// from T's +x towards +y) and elevation (above T's xy plane), with T's z up on the picture.
// Lengths in inches, angles in radians.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace lama::render {

enum class CameraKind { kOverview, kCloseup };
std::string_view ToString(CameraKind kind);  // "overview", "closeup"
std::optional<CameraKind> CameraKindFromString(std::string_view name);

struct CameraOptions {
  CameraKind kind = CameraKind::kOverview;
  double azimuth = 0.0;    // rad: the eye lies in this direction from the target
  double elevation = 0.0;  // rad, in (-pi/2, pi/2)
  double fov_y = 0.0;      // rad: vertical field of view
  // Close-up: width (in) of the region framed at the target. Overview: unused (the framing
  // comes from the scene's extent).
  double field = 0.0;
  std::optional<Eigen::Vector3d> target_T;  // overrides the scene's center or the focus point

  // From the front-left, above: the whole cell (table parts, vise, hand).
  static CameraOptions Overview();
  // From the front (T's -y side), a little above and to the right, 1.4 in wide: the insertion
  // axis of the piston task (T's x) runs across the picture.
  static CameraOptions Closeup();
};

// Empty when valid, else what is wrong ("elevation must be within (-90, 90) deg").
std::string Validate(const CameraOptions& camera);

// Where cameras point when nothing overrides them: from the scene (renders/render_scene.h).
struct Framing {
  Eigen::Vector3d center_T = Eigen::Vector3d::Zero();  // overview target
  double radius = 1.0;                                 // overview: a sphere that must fit (in)
  Eigen::Vector3d default_focus_T = Eigen::Vector3d::Zero();  // close-up without a focus
};

// A resolved perspective camera.
struct View {
  Eigen::Vector3d eye_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_T = Eigen::Vector3d::Zero();
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // T -> eye coordinates (OpenGL)
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // eye -> clip coordinates
  double near = 0.1;
  double far = 100.0;

  // Unit vector from the eye towards the target.
  Eigen::Vector3d Forward() const { return (target_T - eye_T).normalized(); }
  // Pixel coordinates (x right, y down, pixel centers at +0.5) of a point in T, or nothing when it
  // is behind the eye.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_T, int width, int height) const;
};

// `aspect` = width / height. `focus_T` is the snapshot's focus point (close-up only).
View ResolveView(const CameraOptions& camera, const Framing& framing,
                 const std::optional<Eigen::Vector3d>& focus_T, double aspect);

// A look-at view with T's z up (T's y when looking straight down) and a perspective projection.
View LookAt(const Eigen::Vector3d& eye_T, const Eigen::Vector3d& target_T, double fov_y,
            double aspect, double near, double far);

}  // namespace lama::render
