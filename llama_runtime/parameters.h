#pragma once
// LLAMA's parameter table (thesis V.3.2): the quoted names a program uses for thresholds and
// distances - "detect-contact", "emergency-stop", "maintain-contact", the feedback planner's
// "x" and "y" - and their values.
//
// The table starts from the robot file's `parameters:` (docs/robots.md) and is overridden or
// extended by `lama exec --param NAME=VALUE`. Names are compared case-insensitively (Fig 5.3
// writes "MAINTAIN-CONTACT", V.3.2 "detect-contact"). Values are in the unit of what they are
// compared with: newtons for forces, N m for torques, inches for distances, radians for angles.
//
// Two names are read by the runtime itself: "force-tolerance" (N) and "torque-tolerance" (N m),
// the half-widths within which a force test `=` holds (V.1.1: Inoue's (?FZ) is true "when the
// actual force ... is within some global value of the force destination").

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"

namespace lama::llama {

inline constexpr std::string_view kForceToleranceName = "force-tolerance";
inline constexpr std::string_view kTorqueToleranceName = "torque-tolerance";

class ParameterTable {
 public:
  ParameterTable() = default;
  static ParameterTable FromRobot(const RobotModel& robot);

  // Sets (or adds) a parameter; `name` is lower-cased.
  void Set(std::string_view name, double value, std::string origin);
  // Parses "NAME=VALUE" (VALUE a number, optionally followed by in, mm, deg or rad) and sets it.
  // Throws InputError naming `where` (e.g. "--param") when malformed.
  void SetFromAssignment(std::string_view assignment, const SourceLocation& where);

  std::optional<double> Find(std::string_view name) const;
  // Where a value came from: "robots/little_robot.yaml" or "--param".
  std::string OriginOf(std::string_view name) const;
  std::vector<std::string> Names() const;
  // Comma-separated list of the names, for messages.
  std::string NamesList() const;

 private:
  struct Entry {
    double value = 0.0;
    std::string origin;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace lama::llama
