#pragma once
// The one place where a scenario becomes a Robot (robots/robot.h) for `lama exec` (and, later,
// `lama run` and the Monte-Carlo studies).
//
// Today the only implementation is the kinematic robot (robots/kinematic_robot.h). The Bullet
// simulator of issue #3 plugs in here: add `kSimulated` to RobotKind (name "simulated"), make it
// the default, and in MakeRobot return MakeSimulatedLittleRobot(scenario, options) from
// robots/simulated_little_robot.h with the seed copied into its SimulationOptions.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/model/scenario.h"
#include "robots/robot.h"

namespace lama {

enum class RobotKind {
  kKinematic,  // robots/kinematic_robot.h: boxes in configuration space, exact forces
};
std::string_view ToString(RobotKind kind);  // "kinematic"
std::optional<RobotKind> RobotKindFromString(std::string_view name);
std::vector<std::string> RobotKindNames();

struct RobotOptions {
  RobotKind kind = RobotKind::kKinematic;
  std::uint64_t seed = 1;  // every random draw of the robot (positioning error, noise)
};

std::unique_ptr<Robot> MakeRobot(const Scenario& scenario, const RobotOptions& options);

}  // namespace lama
