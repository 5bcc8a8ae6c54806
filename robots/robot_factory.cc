#include "robots/robot_factory.h"

#include "robots/kinematic_robot.h"
#include "robots/simulated_little_robot.h"

namespace lama {

std::string_view ToString(RobotKind kind) {
  switch (kind) {
    case RobotKind::kSimulated:
      return "simulated";
    case RobotKind::kKinematic:
      return "kinematic";
  }
  return "?";
}

std::optional<RobotKind> RobotKindFromString(std::string_view name) {
  if (name == "simulated") return RobotKind::kSimulated;
  if (name == "kinematic") return RobotKind::kKinematic;
  return std::nullopt;
}

std::vector<std::string> RobotKindNames() { return {"simulated", "kinematic"}; }

std::unique_ptr<Robot> MakeRobot(const Scenario& scenario, const RobotOptions& options) {
  switch (options.kind) {
    case RobotKind::kSimulated: {
      SimulationOptions sim;
      sim.seed = options.seed;
      sim.noise = options.noise;
      return MakeSimulatedLittleRobot(scenario, sim);
    }
    case RobotKind::kKinematic: {
      KinematicOptions k;
      k.seed = options.seed;
      return MakeKinematicRobot(scenario, k);
    }
  }
  return nullptr;
}

}  // namespace lama
