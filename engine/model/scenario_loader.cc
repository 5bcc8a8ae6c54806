// Scenario files, file-kind detection, assembly-form validation and scene saving.

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "engine/model/loader.h"

namespace lama {

namespace scene_detail {
SceneModel LoadSceneDocument(const yaml::Document& doc);
}
namespace robot_detail {
RobotModel LoadRobotFromDocument(const yaml::Document& doc);
}

namespace {

using yaml::Document;

const std::set<std::string>& ConstraintNames() {
  static const std::set<std::string> names = {"ALIGNED",       "ALIGNED+",
                                              "ALIGNED-",      "ALIGNED&CENTERED",
                                              "FACING",        "FACING+",
                                              "FACING-",       "OVERLAPS",
                                              "AGAINST",       "CONTACT",
                                              "FITS-IN",       "WEAK-LEFT-OF",
                                              "WEAK-RIGHT-OF", "WEAK-ABOVE",
                                              "WEAK-BELOW",    "WEAK-IN-FRONT-OF",
                                              "WEAK-BEHIND",   "LEFT-OF",
                                              "RIGHT-OF",      "ABOVE",
                                              "BELOW",         "IN-FRONT-OF",
                                              "BEHIND",        "BETWEEN",
                                              "FREE-TO-MOVE",  "FREE-TO-ROTATE",
                                              "AND",           "OR",
                                              "NOT",           "PARTLY",
                                              "ALMOST",        "INCH",
                                              "INCHES",        "MM",
                                              "DEGREE",        "DEGREES",
                                              "RADIAN",        "RADIANS",
                                              "CLEARANCE"};
  return names;
}

struct OperatorSpec {
  std::vector<std::string> required;
  std::vector<std::string> optional;
};

const std::map<std::string, OperatorSpec>& Operators() {
  static const std::map<std::string, OperatorSpec> ops = {
      {"GRASP", {{"OBJ"}, {"SUCH-THAT"}}},
      {"UNGRASP", {{"OBJ"}, {}}},
      {"PLACE-IN-VISE", {{"OBJ"}, {"SUCH-THAT"}}},
      {"REMOVE-FROM-VISE", {{"OBJ"}, {}}},
      {"INSERT", {{"OBJ1", "OBJ2"}, {"SUCH-THAT"}}},
      {"PUSH-INTO", {{}, {"OBJ", "OBJ1", "OBJ2", "SUCH-THAT"}}},
      {"PUSH-THROUGH", {{}, {"OBJ", "OBJ1", "OBJ2", "SUCH-THAT"}}},
      {"PLACE", {{"OBJ"}, {"SUCH-THAT"}}},
  };
  return ops;
}

std::string NormalizeOperator(std::string op) {
  // The thesis spells the vise both ways (PLACE-IN-VICE in Fig 1.8, PLACE-IN-VISE in VI.2).
  for (const char* from : {"PLACE-IN-VICE", "REMOVE-FROM-VICE"}) {
    if (op == from) op.replace(op.find("VICE"), 4, "VISE");
  }
  return op;
}

// [PART] or [PART COMPONENT]: returns the component index (root for [PART]).
std::pair<int, int> ResolveNamedObject(const sexpr::Node& ref, const SceneModel& scene) {
  if (ref.size() == 0 || ref.size() > 2 || !ref[0].IsSymbol()) {
    throw InputError(ref.loc, "expected an object reference [PART] or [PART COMPONENT]");
  }
  const int part = scene.FindPart(ref[0].text);
  if (part < 0) {
    // [ROD-BAR]: a component named on its own, when its name is unique in the scene.
    std::vector<std::pair<int, int>> found;
    for (std::size_t p = 0; p < scene.parts.size(); ++p) {
      const int c = scene.parts[p].FindComponent(ref[0].text);
      if (c >= 0) found.emplace_back(static_cast<int>(p), c);
    }
    if (found.size() == 1 && ref.size() == 1) return found[0];
    if (found.size() > 1) {
      throw InputError(ref[0].loc, "ambiguous object " + ref[0].text +
                                       ": several parts have a component of that name; write "
                                       "[PART COMPONENT]");
    }
    throw InputError(ref[0].loc,
                     "unknown part " + ref[0].text + " (the scene has " + scene.PartNames() + ")");
  }
  if (ref.size() == 1) return {part, 0};
  if (!ref[1].IsSymbol()) throw InputError(ref[1].loc, "expected a component name");
  const int comp = scene.part(part).FindComponent(ref[1].text);
  if (comp < 0) {
    std::string known;
    for (const Component& c : scene.part(part).components)
      known += (known.empty() ? "" : ", ") + c.name;
    throw InputError(ref[1].loc, "unknown component " + ref[1].text + " of " +
                                     scene.part(part).name + " (it has " + known + ")");
  }
  return {part, comp};
}

// ... and the part must be in the world the scenario works on: placed on the table, in the vise
// or in the hand (a part the scene lists without a placement is not there).
std::pair<int, int> ResolveObjectRef(const sexpr::Node& ref, const SceneModel& scene) {
  const std::pair<int, int> found = ResolveNamedObject(ref, scene);
  if (scene.PlacementOf(found.first) == nullptr) {
    throw InputError(ref.loc, scene.part(found.first).name +
                                  " is not placed in the scene: give it a placement (on the "
                                  "table, in the vise or in the hand) under placements:");
  }
  return found;
}

// A symbol standing as an argument inside SUCH-THAT: one of the operation's arguments (OBJ1 in
// INSERT's (FITS-IN OBJ1 OBJ2)), a direction or axis, a unit, a comparison ((CLEARANCE < 0.01)),
// or a part or component named without brackets. Anything else (a misspelt OBJ1, a part the scene
// lacks) is refused here: the planner reads only the constraints it knows, and would otherwise
// ignore it silently.
void ValidateSymbol(const sexpr::Node& n, const SceneModel& scene,
                    const std::vector<std::string>& arguments) {
  static const std::set<std::string> words = {
      "UP",      "DOWN",   "X",       "Y",         "Z", "INCH", "INCHES", "MM", "DEGREE",
      "DEGREES", "RADIAN", "RADIANS", "CLEARANCE", "<", ">",    "<=",     ">=", "="};
  const std::string& t = n.text;
  if (words.count(t) != 0) return;
  if (std::find(arguments.begin(), arguments.end(), t) != arguments.end()) return;
  std::string have;
  for (const std::string& a : arguments) have += (have.empty() ? "" : ", ") + a;
  if (t == "OBJ" || t == "OBJ1" || t == "OBJ2") {
    throw InputError(n.loc, "this operation has no argument " + t + " (it has " + have + ")");
  }
  if (scene.FindPart(t) >= 0) return;
  for (const Part& p : scene.parts) {
    if (p.FindComponent(t) >= 0) return;
  }
  throw InputError(n.loc, "unknown symbol " + t + " in SUCH-THAT: expected an argument of the " +
                              "operation (" + have +
                              "), UP, DOWN, an axis, a unit, or an object such as [PART]");
}

void ValidateForm(const sexpr::Node& form, const SceneModel& scene, bool constraint_context,
                  const std::vector<std::string>* arguments = nullptr) {
  if (form.IsSymbol() && constraint_context && arguments != nullptr) {
    ValidateSymbol(form, scene, *arguments);
    return;
  }
  if (!form.IsList()) return;
  if (form.bracket) {
    ResolveObjectRef(form, scene);
    return;
  }
  if (form.size() == 0) throw InputError(form.loc, "empty list");
  // ([PART ...] FEATURE): a feature of an object.
  if (form[0].IsList() && form[0].bracket) {
    auto [part, comp] = ResolveObjectRef(form[0], scene);
    if (form.size() != 2 || !form[1].IsSymbol()) {
      throw InputError(form.loc, "expected a feature reference ([PART] FEATURE)");
    }
    const Component& c = scene.part(part).component(comp);
    std::optional<FeatureKind> kind = FeatureKindFromString(form[1].text);
    if (!kind || !GetFeature(c.primitive, *kind)) {
      std::string have;
      for (FeatureKind k : FeatureKindsOf(c.primitive.type)) {
        have += (have.empty() ? "" : ", ") + std::string(ToString(k));
      }
      throw InputError(form[1].loc, "unknown feature " + form[1].text + " of " +
                                        scene.part(part).name + " " + c.name + " (a " +
                                        std::string(ToString(c.primitive.type)) + " has " + have +
                                        ")");
    }
    return;
  }
  if (form[0].IsSymbol()) {
    const std::string& head = form[0].text;
    if (constraint_context && ConstraintNames().count(head) == 0) {
      throw InputError(form[0].loc,
                       "unknown constraint " + head +
                           " (see docs/scenarios.md for the repertoire of thesis III.4)");
    }
    for (std::size_t i = 1; i < form.size(); ++i) ValidateForm(form[i], scene, true, arguments);
    return;
  }
  for (const sexpr::Node& item : form.items)
    ValidateForm(item, scene, constraint_context, arguments);
}

// A goal is checked on the true final poses (engine/constraints/goal.h), which evaluates FITS-IN,
// PARTLY, AND, OR and NOT between objects of the scene: anything else is refused here, at load,
// rather than when a run ends.
void ValidateGoalForm(const sexpr::Node& form, const SceneModel& scene) {
  const auto expect_fit = [&](const sexpr::Node& fit) {
    if (!fit.IsList() || fit.bracket || fit.Head() != "FITS-IN" || fit.size() != 3) {
      throw InputError(fit.loc, "expected (FITS-IN [PEG] [HOLE])");
    }
    for (std::size_t i = 1; i < 3; ++i) {
      if (!fit[i].IsList() || !fit[i].bracket) {
        throw InputError(fit[i].loc,
                         "FITS-IN: expected an object reference [PART] or [PART "
                         "COMPONENT] (a goal has no operation arguments to name)");
      }
      ResolveObjectRef(fit[i], scene);
    }
  };
  const std::string_view head = form.IsList() && !form.bracket ? form.Head() : "";
  if (head == "AND" || head == "OR" || (head == "NOT" && form.size() == 2)) {
    for (std::size_t i = 1; i < form.size(); ++i) ValidateGoalForm(form[i], scene);
    return;
  }
  if (head == "FITS-IN") {
    expect_fit(form);
    return;
  }
  if (head == "PARTLY" && form.size() >= 2 && form.size() <= 4) {
    expect_fit(form[1]);
    for (std::size_t i = 2; i < form.size(); ++i) {
      if (!form[i].IsNumber() || !std::isfinite(form[i].number) || form[i].number < 0) {
        throw InputError(form[i].loc, "PARTLY: expected a depth in inches, zero or more");
      }
    }
    if (form.size() == 4 && form[3].number < form[2].number) {
      throw InputError(form[3].loc, "PARTLY: the greatest depth is less than the least");
    }
    return;
  }
  throw InputError(form.loc,
                   "a goal is checked on the final poses: expected FITS-IN, PARTLY, "
                   "AND, OR or NOT, got " +
                       form.ToString());
}

// The scene's hand and vise start where the robot's axes can be: the hand's position is the
// axes x, y, z, its angle rz and its opening g; the vise's angle is vry and its opening vg.
void CheckStartWithinTravel(const SceneModel& scene, const RobotModel& robot) {
  const auto check = [&](Axis axis, double value, const SourceLocation& where, const char* what,
                         bool angle) {
    if (!robot.HasAxis(axis) || where.line == 0) return;
    const AxisSpec& a = robot.axis(axis);
    if (value >= a.min - 1e-9 && value <= a.max + 1e-9) return;
    const double unit = angle ? 180.0 / 3.14159265358979323846 : 1.0;
    const char* u = angle ? " deg" : " in";
    throw InputError(where, fmt::format("{} {:.6g}{} is outside the robot's travel of axis {}: "
                                        "[{:.6g}, {:.6g}]{} ({})",
                                        what, value * unit, u, ToString(axis), a.min * unit,
                                        a.max * unit, u, a.loc.ToString()));
  };
  if (scene.hand.given) {
    const HandStart& h = scene.hand;
    check(Axis::kX, h.position_T.x(), h.position_loc, "the hand's x", false);
    check(Axis::kY, h.position_T.y(), h.position_loc, "the hand's y", false);
    check(Axis::kZ, h.position_T.z(), h.position_loc, "the hand's z", false);
    check(Axis::kRZ, h.angle, h.angle_loc, "the hand's angle", true);
    check(Axis::kG, h.opening, h.opening_loc, "the hand's opening", false);
  }
  if (scene.vise) {
    check(Axis::kVRY, scene.vise->angle, scene.vise->angle_loc,
          "the vise's angle (radians unless written deg)", true);
    check(Axis::kVG, scene.vise->opening, scene.vise->opening_loc, "the vise's opening", false);
  }
}

}  // namespace

bool IsConstraintName(const std::string& upper_name) {
  return ConstraintNames().count(upper_name) != 0;
}

const sexpr::Node* AssemblyStep::Arg(const std::string& key) const {
  auto it = args.find(key);
  return it == args.end() ? nullptr : &it->second;
}

bool IsKnownOperator(const std::string& upper_name) {
  return Operators().count(NormalizeOperator(upper_name)) != 0;
}

void ValidateAssemblyForm(const sexpr::Node& form, const SceneModel& scene) {
  ValidateForm(form, scene, true);
}

std::vector<AssemblyStep> ParseAssemblySteps(const std::vector<sexpr::Node>& forms,
                                             const SceneModel& scene) {
  std::vector<AssemblyStep> steps;
  for (const sexpr::Node& form : forms) {
    if (!form.IsList() || form.bracket || form.size() == 0 || !form[0].IsSymbol()) {
      throw InputError(form.loc,
                       "expected an assembly operation such as (INSERT OBJ1: [A] OBJ2: [B])");
    }
    AssemblyStep step;
    step.op = NormalizeOperator(form[0].text);
    step.form = form;
    step.loc = form.loc;
    auto op = Operators().find(step.op);
    if (op == Operators().end()) {
      std::string known;
      for (const auto& kv : Operators()) known += (known.empty() ? "" : ", ") + kv.first;
      throw InputError(form[0].loc,
                       "unknown assembly operation " + form[0].text + " (known: " + known + ")");
    }
    std::size_t i = 1;
    while (i < form.size()) {
      const sexpr::Node& key_node = form[i];
      if (!key_node.IsSymbol()) {
        throw InputError(key_node.loc,
                         "expected a keyword such as OBJ1: before " + key_node.ToString());
      }
      std::string key = key_node.text;
      ++i;
      if (!key.empty() && key.back() == ':') {
        key.pop_back();
      } else if (i < form.size() && form[i].IsSymbol(":")) {
        ++i;
      }
      const auto& spec = op->second;
      auto in = [&](const std::vector<std::string>& v) {
        return std::find(v.begin(), v.end(), key) != v.end();
      };
      if (!in(spec.required) && !in(spec.optional)) {
        throw InputError(key_node.loc, step.op + " has no argument " + key);
      }
      if (step.args.count(key) != 0)
        throw InputError(key_node.loc, "argument " + key + " given twice");
      if (i >= form.size()) throw InputError(key_node.loc, "argument " + key + " has no value");
      const sexpr::Node& value = form[i++];
      if (key == "SUCH-THAT") {
        std::vector<std::string> arguments;
        for (const auto* list : {&spec.required, &spec.optional}) {
          for (const std::string& a : *list) {
            if (a != "SUCH-THAT") arguments.push_back(a);
          }
        }
        ValidateForm(value, scene, true, &arguments);
      } else if (value.IsList() && !value.bracket && value.Head() == "AND") {
        for (std::size_t k = 1; k < value.size(); ++k) {
          if (!value[k].IsList() || !value[k].bracket) {
            throw InputError(value[k].loc,
                             "expected an object reference [PART] or [PART COMPONENT]");
          }
          ResolveObjectRef(value[k], scene);
        }
      } else if (value.IsList() && value.bracket) {
        ResolveObjectRef(value, scene);
      } else {
        throw InputError(
            value.loc,
            "argument " + key + ": expected an object reference [PART] or [PART COMPONENT]");
      }
      step.args.emplace(key, value);
    }
    for (const std::string& req : op->second.required) {
      if (step.args.count(req) == 0) {
        throw InputError(form.loc, step.op + " needs argument " + req + ":");
      }
    }
    if ((step.op == "PUSH-INTO" || step.op == "PUSH-THROUGH") && step.args.count("OBJ") == 0 &&
        step.args.count("OBJ1") == 0) {
      throw InputError(form.loc, step.op + " needs OBJ: or OBJ1:");
    }
    steps.push_back(std::move(step));
  }
  return steps;
}

std::string_view ToString(FileKind kind) {
  switch (kind) {
    case FileKind::kScene:
      return "scene";
    case FileKind::kRobot:
      return "robot";
    case FileKind::kScenario:
      return "scenario";
  }
  return "?";
}

FileKind DetectKind(const yaml::Document& doc) {
  if (YAML::Node k = doc.root["lama"]) {
    const std::string kind = yaml::GetString(doc, k, "lama");
    if (kind == "scene") return FileKind::kScene;
    if (kind == "robot") return FileKind::kRobot;
    if (kind == "scenario") return FileKind::kScenario;
    doc.Fail(k, "lama: expected scene, robot or scenario, got '" + kind + "'");
  }
  if (doc.root["axes"]) return FileKind::kRobot;
  if (doc.root["scene"] || doc.root["description"] || doc.root["plan"]) return FileKind::kScenario;
  if (doc.root["parts"] || doc.root["workcell"] || doc.root["include"] || doc.root["placements"]) {
    return FileKind::kScene;
  }
  doc.Fail(doc.root,
           "cannot tell what kind of LAMA file this is: add 'lama: scene', "
           "'lama: robot' or 'lama: scenario'");
}

namespace {

Scenario LoadScenarioDocument(const Document& doc) {
  Scenario s;
  s.file = doc.path;
  yaml::CheckKeys(
      doc, doc.root, "scenario",
      {"lama", "units", "name", "note", "scene", "robot", "description", "plan", "goal"});
  if (YAML::Node n = doc.root["name"]) s.name = yaml::GetString(doc, n, "name");
  const YAML::Node scene_node = yaml::Required(doc, doc.root, "scene", "scenario");
  s.scene_file = doc.Resolve(yaml::GetString(doc, scene_node, "scene")).lexically_normal().string();
  {
    std::error_code ec;
    if (!std::filesystem::exists(s.scene_file, ec)) {
      doc.Fail(scene_node, "scene file does not exist: " + s.scene_file);
    }
  }
  s.scene = scene_detail::LoadSceneDocument(yaml::LoadFile(s.scene_file));
  s.scene.file = s.scene_file;
  const YAML::Node robot_node = yaml::Required(doc, doc.root, "robot", "scenario");
  s.robot_file = doc.Resolve(yaml::GetString(doc, robot_node, "robot")).lexically_normal().string();
  {
    std::error_code ec;
    if (!std::filesystem::exists(s.robot_file, ec)) {
      doc.Fail(robot_node, "robot file does not exist: " + s.robot_file);
    }
  }
  s.robot = robot_detail::LoadRobotFromDocument(yaml::LoadFile(s.robot_file));
  CheckStartWithinTravel(s.scene, s.robot);
  const YAML::Node desc = yaml::Required(doc, doc.root, "description", "scenario");
  s.description = ParseAssemblySteps(yaml::ReadSexprs(doc, desc), s.scene);
  if (s.description.empty()) doc.Fail(desc, "description: expected at least one operation");
  if (YAML::Node plan = doc.root["plan"]) {
    s.plan = ParseAssemblySteps(yaml::ReadSexprs(doc, plan), s.scene);
  }
  if (YAML::Node goal = doc.root["goal"]) {
    std::vector<YAML::Node> items;
    if (goal.IsSequence()) {
      for (const auto& g : goal) items.push_back(g);
    } else {
      items.push_back(goal);
    }
    for (const YAML::Node& g : items) {
      for (sexpr::Node& form : yaml::ReadSexprs(doc, g)) {
        if (!form.IsList() || form.bracket || form.Head().empty()) {
          throw InputError(form.loc,
                           "goal: expected a constraint such as (FITS-IN [PIN] [ROD HOLE])");
        }
        ValidateAssemblyForm(form, s.scene);
        ValidateGoalForm(form, s.scene);
        s.goal.push_back(std::move(form));
      }
    }
  }
  for (const Placement& pl : s.scene.placements) {
    if (pl.frame == PlacementFrame::kHand && !s.scene.hand.given) {
      throw InputError(pl.loc,
                       "part placed in the HAND frame, but the scene's workcell gives no "
                       "hand position");
    }
  }
  return s;
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  Document doc = yaml::LoadFile(path);
  if (DetectKind(doc) != FileKind::kScenario) {
    doc.Fail(doc.root, "expected a scenario file (with scene:, robot: and description:), got a " +
                           std::string(ToString(DetectKind(doc))) + " file");
  }
  return LoadScenarioDocument(doc);
}

AnyModel LoadAny(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".llama" || ext == ".lisp" || ext == ".sexp") {
    throw InputError(SourceLocation{path, 0, 0},
                     "expected a scene, robot or scenario (YAML); a LLAMA program is checked by "
                     "lama exec PROGRAM --scenario FILE, a strategy file by lama compile "
                     "--strategies DIR");
  }
  Document doc = yaml::LoadFile(path);
  switch (DetectKind(doc)) {
    case FileKind::kRobot:
      return robot_detail::LoadRobotFromDocument(doc);
    case FileKind::kScenario:
      return LoadScenarioDocument(doc);
    case FileKind::kScene:
      break;
  }
  SceneModel scene = scene_detail::LoadSceneDocument(doc);
  scene.file = path;
  return scene;
}

namespace {

std::string Num(double v) {
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

void EmitVector(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq << Num(v.x()) << Num(v.y()) << Num(v.z()) << YAML::EndSeq;
}

void EmitPose(YAML::Emitter& out, const RigidTransform& X) {
  out << YAML::BeginMap;
  out << YAML::Key << "position" << YAML::Value;
  EmitVector(out, X.translation());
  out << YAML::Key << "angles" << YAML::Value;
  EmitVector(out, X.angles());
  out << YAML::EndMap;
}

}  // namespace

std::string SaveSceneYaml(const SceneModel& scene) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "lama" << YAML::Value << "scene";
  out << YAML::Key << "units" << YAML::Value << "in";
  out << YAML::Key << "materials" << YAML::Value << YAML::BeginMap;
  for (const Material& m : scene.materials) {
    out << YAML::Key << m.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "density" << YAML::Value << Num(m.density_g_cm3) << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "friction" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "default" << YAML::Value << Num(scene.default_friction);
  out << YAML::Key << "pairs" << YAML::Value << YAML::BeginSeq;
  for (const FrictionPair& f : scene.friction) {
    out << YAML::Flow << YAML::BeginSeq << f.a << f.b << Num(f.mu) << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;
  out << YAML::Key << "parts" << YAML::Value << YAML::BeginSeq;
  for (const Part& p : scene.parts) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << p.name;
    if (!p.aliases.empty()) out << YAML::Key << "aliases" << YAML::Value << YAML::Flow << p.aliases;
    if (!p.material.empty()) out << YAML::Key << "material" << YAML::Value << p.material;
    out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
    for (const Component& c : p.components) {
      out << YAML::BeginMap;
      out << YAML::Key << "name" << YAML::Value << c.name;
      if (!c.aliases.empty())
        out << YAML::Key << "aliases" << YAML::Value << YAML::Flow << c.aliases;
      out << YAML::Key << "type" << YAML::Value << std::string(ToString(c.primitive.type));
      if (c.primitive.is_cylindrical()) {
        out << YAML::Key << "radius" << YAML::Value << Num(c.primitive.radius);
        out << YAML::Key << "length" << YAML::Value << Num(c.primitive.length);
        out << YAML::Key << "sides" << YAML::Value << c.primitive.sides;
        if (c.primitive.chamfer > 0)
          out << YAML::Key << "chamfer" << YAML::Value << Num(c.primitive.chamfer);
        if (c.primitive.mouth_chamfer > 0 && c.primitive.mouth_chamfer_at.empty())
          out << YAML::Key << "mouth_chamfer" << YAML::Value << Num(c.primitive.mouth_chamfer);
        if (c.primitive.mouth_chamfer > 0 && !c.primitive.mouth_chamfer_at.empty()) {
          out << YAML::Key << "mouth_chamfer" << YAML::Value << YAML::Flow << YAML::BeginMap;
          out << YAML::Key << "size" << YAML::Value << Num(c.primitive.mouth_chamfer);
          out << YAML::Key << "at" << YAML::Value << YAML::BeginSeq;
          for (double z : c.primitive.mouth_chamfer_at) out << Num(z);
          out << YAML::EndSeq << YAML::EndMap;
        }
      } else {
        out << YAML::Key << "size" << YAML::Value;
        EmitVector(out, c.primitive.size);
      }
      if (!c.material.empty()) out << YAML::Key << "material" << YAML::Value << c.material;
      if (c.parent >= 0) {
        out << YAML::Key << "link" << YAML::Value << YAML::BeginMap;
        out << YAML::Key << "to" << YAML::Value << p.component(c.parent).name;
        out << YAML::Key << "offset" << YAML::Value;
        EmitVector(out, c.X_parent_C.translation());
        out << YAML::Key << "angles" << YAML::Value;
        EmitVector(out, c.X_parent_C.angles());
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "workcell" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "table" << YAML::Value << YAML::BeginMap << YAML::Key << "size"
      << YAML::Value;
  EmitVector(out, scene.table.size);
  if (!scene.table.material.empty())
    out << YAML::Key << "material" << YAML::Value << scene.table.material;
  out << YAML::EndMap;
  if (scene.vise) {
    const Vise& v = *scene.vise;
    out << YAML::Key << "vise" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "pivot" << YAML::Value;
    EmitVector(out, v.pivot_T);
    out << YAML::Key << "angle" << YAML::Value << Num(v.angle);
    out << YAML::Key << "opening" << YAML::Value << Num(v.opening);
    out << YAML::Key << "jaw" << YAML::Value << YAML::BeginMap << YAML::Key << "size"
        << YAML::Value;
    EmitVector(out, v.jaw_size);
    out << YAML::EndMap;
    out << YAML::Key << "pedestal" << YAML::Value << YAML::BeginMap << YAML::Key << "size"
        << YAML::Value;
    EmitVector(out, v.pedestal_size);
    out << YAML::Key << "center" << YAML::Value;
    EmitVector(out, v.pedestal_center_T);
    out << YAML::EndMap;
    if (!v.material.empty()) out << YAML::Key << "material" << YAML::Value << v.material;
    out << YAML::EndMap;
  }
  if (!scene.fixtures.empty()) {
    out << YAML::Key << "fixtures" << YAML::Value << YAML::BeginSeq;
    for (const Fixture& f : scene.fixtures) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << f.name;
      out << YAML::Key << "size" << YAML::Value;
      EmitVector(out, f.size);
      out << YAML::Key << "pose" << YAML::Value;
      EmitPose(out, f.X_TF);
      if (!f.material.empty()) out << YAML::Key << "material" << YAML::Value << f.material;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (scene.hand.given) {
    out << YAML::Key << "hand" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "position" << YAML::Value;
    EmitVector(out, scene.hand.position_T);
    out << YAML::Key << "angle" << YAML::Value << Num(scene.hand.angle);
    out << YAML::Key << "opening" << YAML::Value << Num(scene.hand.opening);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "placements" << YAML::Value << YAML::BeginSeq;
  for (const Placement& pl : scene.placements) {
    out << YAML::BeginMap;
    out << YAML::Key << "part" << YAML::Value << scene.part(pl.part).name;
    out << YAML::Key << "frame" << YAML::Value << std::string(ToString(pl.frame));
    out << YAML::Key << "pose" << YAML::Value;
    EmitPose(out, pl.X_FP);
    out << YAML::Key << "uncertainty" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "position" << YAML::Value << Num(pl.uncertainty.position_radius);
    out << YAML::Key << "z" << YAML::Value << Num(pl.uncertainty.z);
    out << YAML::Key << "angle" << YAML::Value << Num(pl.uncertainty.angle);
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace lama
