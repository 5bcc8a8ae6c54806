#pragma once
// A scenario: a scene, a robot, an assembly description (thesis Fig 1.7) and optionally a
// complete assembly plan (Fig 1.8), plus the goal the final state must satisfy.
//
// Descriptions and plans are the thesis's S-expressions, read by the LLAMA reader:
//   (INSERT OBJ1: [PISTON-PIN] OBJ2: [PISTON PIN-HOLE] SUCH-THAT: (PARTLY (FITS-IN OBJ1 OBJ2)))
// Object references are bracket lists [PART] or [PART COMPONENT]; keyword arguments end in ':'
// (SUCH-THAT may be written without it, as Fig 1.8 sometimes does).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama {

// One operation of a description or plan.
struct AssemblyStep {
  std::string op;                           // GRASP, UNGRASP, PLACE-IN-VISE, REMOVE-FROM-VISE,
                                            // INSERT, PUSH-INTO, PUSH-THROUGH, PLACE
  std::map<std::string, sexpr::Node> args;  // "OBJ", "OBJ1", "OBJ2", "SUCH-THAT"
  sexpr::Node form;                         // the step as written
  SourceLocation loc;

  const sexpr::Node* Arg(const std::string& key) const;
};

// The operators a description or plan may use, with the arguments each takes.
bool IsKnownOperator(const std::string& upper_name);

struct Scenario {
  std::string file;
  std::string name;
  std::string scene_file;  // as resolved (relative paths are relative to the scenario)
  std::string robot_file;
  SceneModel scene;
  RobotModel robot;
  std::vector<AssemblyStep> description;
  std::optional<std::vector<AssemblyStep>> plan;
  std::vector<sexpr::Node> goal;  // constraints on the final state, e.g. (FITS-IN [PIN] [ROD ...])
};

}  // namespace lama
