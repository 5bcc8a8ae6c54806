// Settling a holed part on a clamped pin in the Bullet world (thesis Fig 6.2).

#include "planner/assembly/stability.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/physics/physics_world.h"
#include "engine/spatial/world.h"

namespace lama::assembly {

std::string SettleResult::ToString() const {
  return fmt::format(
      "turned {:.3g} deg about the pin and slid {:.3g} in along it in {:.3g} s "
      "simulated ({} steps)",
      ToDegrees(turn_rad), slide_in, seconds, steps);
}

SettleResult SettleOnPin(const SceneModel& scene, const SettleQuery& q) {
  using physics::BodyId;
  using physics::BodyKind;
  const Part& peg = scene.part(q.peg_part);
  const Part& holed = scene.part(q.hole_part);
  const Component& pin = peg.component(q.peg_comp);
  const Component& hole = holed.component(q.hole_comp);
  // The pin's axis along V's x at the vise angle: Ry(vry) x = (cos vry, 0, -sin vry).
  const Eigen::Vector3d axis(std::cos(q.vise_angle), 0.0, -std::sin(q.vise_angle));
  const Eigen::Vector3d center(0, 0, 2.0);  // in the air: only the pin and the part
  const Eigen::Matrix3d R_WC =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  const Eigen::Matrix3d R_WPpeg = R_WC * pin.X_PC.rotation().transpose();
  const RigidTransform X_WPpeg(R_WPpeg, center - R_WPpeg * pin.X_PC.translation());
  // The holed part as held: its start orientation turned about z so that its hole's axis lies
  // along the pin's (possible only when both make the same angle with the horizontal).
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  const Eigen::Matrix3d R_start = poses.X_WP.at(static_cast<std::size_t>(q.hole_part)).rotation();
  const Eigen::Vector3d h = R_start * hole.X_PC.rotation().col(2);
  const double yaw = std::atan2(axis.y(), axis.x()) - std::atan2(h.y(), h.x());
  Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_start;
  if (std::abs((R * hole.X_PC.rotation().col(2)).cross(axis).norm()) > 1e-6) {
    throw InternalError("SettleOnPin: the hole's axis cannot be turned onto the pin's");
  }
  R = Eigen::AngleAxisd(q.roll, axis).toRotationMatrix() * R;
  const RigidTransform X_WP(R, center - R * hole.X_PC.translation());

  physics::PhysicsWorld world(scene, physics::WorldSettings{}, q.friction_scale);
  const BodyId pin_body = world.AddPart(q.peg_part, X_WPpeg);
  world.SetKind(pin_body, BodyKind::kKinematic);
  const BodyId part = world.AddPart(q.hole_part, X_WP);
  world.SetSleepAllowed(part, false);
  const long n = std::lround(q.seconds / world.settings().time_step_s);
  for (long i = 0; i < n; ++i) world.Step();
  const RigidTransform X_end = world.Pose(part);
  // The turn about the pin's axis: of a direction across it, fixed in the part.
  Eigen::Vector3d across = axis.unitOrthogonal();
  const Eigen::Vector3d across_P = R.transpose() * across;
  const Eigen::Vector3d after = X_end.rotation() * across_P;
  SettleResult r;
  r.turn_rad = std::atan2(across.cross(after).dot(axis), across.dot(after));
  r.turn_rad = std::abs(r.turn_rad);
  r.slide_in = std::abs((X_end.translation() - X_WP.translation()).dot(axis));
  r.seconds = world.time_s();
  r.steps = world.step_count();
  return r;
}

SettleFn BulletSettle(const SceneModel& scene, double seconds) {
  return [&scene, seconds](int peg_part, int peg_comp, int hole_part, int hole_comp,
                           double vise_angle, double roll) {
    SettleQuery q;
    q.peg_part = peg_part;
    q.peg_comp = peg_comp;
    q.hole_part = hole_part;
    q.hole_comp = hole_comp;
    q.vise_angle = vise_angle;
    q.roll = roll;
    q.seconds = seconds;
    return SettleOnPin(scene, q).turn_rad;
  };
}

}  // namespace lama::assembly
