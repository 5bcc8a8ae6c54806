#include "renders/snapshot.h"

namespace lama::render {

namespace {
std::size_t Idx(Axis a) { return static_cast<std::size_t>(a); }
}  // namespace

RigidTransform HandPose(const AxisValues& axes) {
  return RigidTransform(
      RotationZ(axes[Idx(Axis::kRZ)]),
      Eigen::Vector3d(axes[Idx(Axis::kX)], axes[Idx(Axis::kY)], axes[Idx(Axis::kZ)]));
}

RenderSnapshot InitialSnapshot(const SceneModel& scene, const RobotModel* robot) {
  RenderSnapshot s;
  if (robot != nullptr) {
    for (int i = 0; i < kAxisCount; ++i) {
      const AxisSpec& spec = robot->axis(static_cast<Axis>(i));
      if (spec.present) s.axes[static_cast<std::size_t>(i)] = spec.home;
    }
  }
  if (scene.hand.given || robot == nullptr) {
    s.axes[Idx(Axis::kX)] = scene.hand.position_T.x();
    s.axes[Idx(Axis::kY)] = scene.hand.position_T.y();
    s.axes[Idx(Axis::kZ)] = scene.hand.position_T.z();
    s.axes[Idx(Axis::kRZ)] = scene.hand.angle;
    s.axes[Idx(Axis::kG)] = scene.hand.opening;
  }
  if (scene.vise) {
    s.axes[Idx(Axis::kVRY)] = scene.vise->angle;
    s.axes[Idx(Axis::kVG)] = scene.vise->opening;
  }
  const RigidTransform X_TH = HandPose(s.axes);
  s.parts.resize(scene.parts.size());
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const Placement* pl = scene.PlacementOf(static_cast<int>(i));
    if (pl == nullptr) {
      s.parts[i].present = false;
      continue;
    }
    switch (pl->frame) {
      case PlacementFrame::kTable:
        s.parts[i].X_TP = pl->X_FP;
        break;
      case PlacementFrame::kVise:
        s.parts[i].X_TP = scene.vise ? scene.vise->X_TV(scene.vise->angle) * pl->X_FP : pl->X_FP;
        break;
      case PlacementFrame::kHand:
        s.parts[i].X_TP = X_TH * pl->X_FP;
        break;
    }
  }
  return s;
}

}  // namespace lama::render
