#pragma once
// Loading scenes, robots and scenarios from YAML (formats in docs/scenes.md, docs/robots.md,
// docs/scenarios.md), and writing scenes back.
//
// Every loader validates completely and throws lama::InputError at the first problem, with the
// file, line and column and what was expected: unknown keys, unknown primitive types, missing,
// zero, negative or NaN dimensions, links to components that do not exist, duplicate names,
// unknown features in constraints, holes larger than their hosts, unknown materials, ...

#include <string>
#include <variant>

#include "engine/model/robot_model.h"
#include "engine/model/scenario.h"
#include "engine/model/scene_model.h"
#include "engine/model/yaml_io.h"

namespace lama {

SceneModel LoadScene(const std::string& path);
SceneModel LoadSceneText(const std::string& text, const std::string& name,
                         const std::string& dir = ".");
RobotModel LoadRobot(const std::string& path);
RobotModel LoadRobotText(const std::string& text, const std::string& name);
Scenario LoadScenario(const std::string& path);

enum class FileKind { kScene, kRobot, kScenario };
std::string_view ToString(FileKind kind);  // "scene", "robot", "scenario"
// The kind of a LAMA file: its `lama:` key, or else guessed from its keys.
FileKind DetectKind(const yaml::Document& doc);

using AnyModel = std::variant<SceneModel, RobotModel, Scenario>;
AnyModel LoadAny(const std::string& path);

// Writes a scene as one self-contained YAML file (no includes, inches, radians): components are
// placed by LINK with their resolved transforms, parts by pose. Loading the result gives the same
// model.
std::string SaveSceneYaml(const SceneModel& scene);

// Checks the object references and constraint names of an S-expression from a description, plan
// or goal against the scene: [PART], [PART COMPONENT], ([PART] FEATURE), constraint heads.
void ValidateAssemblyForm(const sexpr::Node& form, const SceneModel& scene);

// Whether `upper_name` is a constraint or combinator of the thesis's repertoire (III.4-III.5), or
// one of the unit forms used inside constraints (INCH, RADIAN, ...).
bool IsConstraintName(const std::string& upper_name);

// Parses a description or plan: a list of steps (one S-expression each).
std::vector<AssemblyStep> ParseAssemblySteps(const std::vector<sexpr::Node>& forms,
                                             const SceneModel& scene);

}  // namespace lama
