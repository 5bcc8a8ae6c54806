#pragma once
// The one place where a scenario becomes a Robot (robots/robot.h) for `lama exec` (and, later,
// `lama run` and the Monte-Carlo studies).
//
// Two implementations: the Little Robot simulated in Bullet (robots/simulated_little_robot.h, the
// default) and the kinematic stand-in (robots/kinematic_robot.h) for fast tests.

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
  kSimulated,  // robots/simulated_little_robot.h: Bullet physics, noisy wrist, seeded errors
  kKinematic,  // robots/kinematic_robot.h: boxes in configuration space, exact forces
};
std::string_view ToString(RobotKind kind);  // "simulated", "kinematic"
std::optional<RobotKind> RobotKindFromString(std::string_view name);
std::vector<std::string> RobotKindNames();

struct RobotOptions {
  RobotKind kind = RobotKind::kSimulated;
  std::uint64_t seed = 1;  // every random draw of the robot (positioning error, noise)
  bool noise = true;       // false: no positioning error, placement uncertainty or sensor noise
};

std::unique_ptr<Robot> MakeRobot(const Scenario& scenario, const RobotOptions& options);

}  // namespace lama
