#include "robots/robot_factory.h"

#include "robots/kinematic_robot.h"

namespace lama {

std::string_view ToString(RobotKind kind) {
  switch (kind) {
    case RobotKind::kKinematic:
      return "kinematic";
  }
  return "?";
}

std::optional<RobotKind> RobotKindFromString(std::string_view name) {
  if (name == "kinematic") return RobotKind::kKinematic;
  return std::nullopt;
}

std::vector<std::string> RobotKindNames() { return {"kinematic"}; }

std::unique_ptr<Robot> MakeRobot(const Scenario& scenario, const RobotOptions& options) {
  switch (options.kind) {
    case RobotKind::kKinematic: {
      KinematicOptions k;
      k.seed = options.seed;
      return MakeKinematicRobot(scenario, k);
    }
  }
  return nullptr;
}

}  // namespace lama
