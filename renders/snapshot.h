#pragma once
// What the renderer draws at one moment: the state of the workcell as plain values, filled by
// whoever runs the scene (the simulated Little Robot each time a frame is due, or InitialSnapshot
// for a scene at rest). Nothing here depends on Bullet.
//
// Frames and units as everywhere (docs/notation.md): poses and points in T, inches, radians,
// newtons, seconds.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/rigid_transform.h"
#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "robots/robot.h"

namespace lama::render {

// One scene part's true pose.
struct PartState {
  RigidTransform X_TP;  // the part frame P in T
  bool present = true;  // false: not drawn (a part missing from the cell)
};

// A contact point to mark on the picture.
struct ContactMarker {
  enum class Kind {
    kPredicted,  // a contact the plan predicts (drawn as a ring)
    kObserved,   // a contact the physics reports (drawn as a filled dot)
  };
  Eigen::Vector3d p_T = Eigen::Vector3d::Zero();
  Kind kind = Kind::kObserved;
};

struct RenderSnapshot {
  double time_s = 0.0;  // simulated time
  // By scene part index (SceneModel::parts); parts beyond the vector's end are not drawn.
  std::vector<PartState> parts;
  // True axis values (robots/robot.h): x, y, z, rz place the hand frame H in T (H's origin is
  // midway between the finger tips); g is the finger gap; vry, vg the vise rotation and jaw gap.
  AxisValues axes{};
  std::optional<ForceReading> forces;  // wrist forces for the force bars; none: no bars
  std::string statement;               // the LLAMA statement running (drawn on one or two lines)
  std::vector<ContactMarker> contacts;
  std::optional<Eigen::Vector3d> focus_T;  // what the close-up camera looks at (the insertion)
};

// The hand frame H in T for the axis values: X_TH = translation(x, y, z) * Rz(rz).
RigidTransform HandPose(const AxisValues& axes);

// The scene at rest at time 0: every placed part at its nominal pose (a part placed in the vise
// or the hand follows the vise's initial angle or the hand's start), the axes at the scene's
// hand start and vise settings (the robot's home values where the scene gives none; without a
// robot, the scene's values or zero), no forces, no statement, no markers, no focus.
RenderSnapshot InitialSnapshot(const SceneModel& scene, const RobotModel* robot);

}  // namespace lama::render
