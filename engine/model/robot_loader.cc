// Robot files (docs/robots.md).

#include <cctype>

#include "engine/common/text.h"

#include "engine/model/loader.h"

namespace lama {
namespace {

using yaml::Document;

void ParseAxis(const Document& doc, const YAML::Node& key, const YAML::Node& node, RobotModel* r) {
  const std::string name = yaml::GetString(doc, key, "axis name");
  std::optional<Axis> axis = AxisFromString(name);
  if (!axis || ToLower(name) == "r") {
    doc.Fail(key,
             "unknown axis '" + name + "' (expected x, y, z, rx, ry, rz, g, vrx, vry, vrz or vg)");
  }
  AxisSpec& spec = r->axis(*axis);
  if (spec.present) doc.Fail(key, "axis " + name + " is defined twice");
  yaml::CheckKeys(doc, node, "axis " + name,
                  {"travel", "home", "speed", "accel", "accuracy", "resolution", "note"});
  spec.present = true;
  spec.loc = doc.Where(key);
  const bool rotary = IsRotary(*axis);
  auto value = [&](const YAML::Node& n, const std::string& what) {
    return rotary ? yaml::GetAngle(doc, n, what) : yaml::GetLength(doc, n, what);
  };
  auto positive = [&](const char* k) {
    const YAML::Node n = yaml::Required(doc, node, k, "axis " + name);
    const double v = value(n, std::string(k) + " of axis " + name);
    if (!(v > 0)) doc.Fail(n, std::string(k) + " of axis " + name + " must be positive");
    return v;
  };
  const YAML::Node travel = yaml::Required(doc, node, "travel", "axis " + name);
  std::tie(spec.min, spec.max) = rotary ? yaml::GetAngleRange(doc, travel, "travel")
                                        : yaml::GetLengthRange(doc, travel, "travel");
  if (!(spec.max > spec.min)) doc.Fail(travel, "travel of axis " + name + ": max must exceed min");
  spec.home = spec.min;
  if (YAML::Node h = node["home"]) {
    spec.home = value(h, "home of axis " + name);
    if (spec.home < spec.min || spec.home > spec.max) {
      doc.Fail(h, "home of axis " + name + " is outside its travel");
    }
  }
  spec.max_speed = positive("speed");
  spec.max_accel = positive("accel");
  spec.accuracy = 0;
  if (YAML::Node a = node["accuracy"]) {
    spec.accuracy = value(a, "accuracy of axis " + name);
    if (spec.accuracy < 0) doc.Fail(a, "accuracy must not be negative");
  }
  spec.resolution = 0;
  if (YAML::Node res = node["resolution"]) {
    spec.resolution = value(res, "resolution of axis " + name);
    if (spec.resolution < 0) doc.Fail(res, "resolution must not be negative");
  }
}

double PositiveNumber(const Document& doc, const YAML::Node& node, const std::string& what) {
  const double v = yaml::GetNumber(doc, node, what);
  if (!(v > 0)) doc.Fail(node, what + " must be positive");
  return v;
}

RobotModel LoadRobotDocument(const Document& doc) {
  RobotModel r;
  r.file = doc.path;
  yaml::CheckKeys(doc, doc.root, "robot",
                  {"lama", "units", "name", "note", "axes", "hand", "vise", "sensor", "parameters",
                   "time_limit", "still_speed"});
  r.name = yaml::GetString(doc, yaml::Required(doc, doc.root, "name", "robot"), "name");
  const YAML::Node axes = yaml::Required(doc, doc.root, "axes", "robot");
  if (!axes.IsMap()) doc.Fail(axes, "axes: expected a mapping from axis names to specs");
  for (const auto& kv : axes) ParseAxis(doc, kv.first, kv.second, &r);
  for (Axis required : {Axis::kX, Axis::kY, Axis::kZ, Axis::kRZ, Axis::kG}) {
    if (!r.HasAxis(required)) {
      doc.Fail(axes, "axes: missing axis " + ToLower(std::string(ToString(required))) +
                         " (a robot needs x, y, z, rz and g)");
    }
  }

  const YAML::Node hand = yaml::Required(doc, doc.root, "hand", "robot");
  yaml::CheckKeys(doc, hand, "hand",
                  {"wrist", "finger", "max_opening", "grip_force", "material", "note"});
  r.hand.wrist_size =
      yaml::GetPositiveSize(doc, yaml::Required(doc, hand, "wrist", "hand"), "wrist size");
  r.hand.finger_size =
      yaml::GetPositiveSize(doc, yaml::Required(doc, hand, "finger", "hand"), "finger size");
  r.hand.max_opening =
      yaml::GetPositiveLength(doc, yaml::Required(doc, hand, "max_opening", "hand"), "max_opening");
  r.hand.grip_force_n =
      PositiveNumber(doc, yaml::Required(doc, hand, "grip_force", "hand"), "grip_force (N)");
  if (YAML::Node m = hand["material"]) r.hand.material = yaml::GetMaterial(doc, m, "material");
  if (r.hand.max_opening > r.axis(Axis::kG).max + 1e-12) {
    doc.Fail(hand["max_opening"], "max_opening exceeds the travel of axis g");
  }

  if (YAML::Node v = doc.root["vise"]) {
    yaml::CheckKeys(doc, v, "vise", {"grip_force", "note"});
    r.vise.grip_force_n =
        PositiveNumber(doc, yaml::Required(doc, v, "grip_force", "vise"), "vise grip_force (N)");
  }

  const YAML::Node sensor = yaml::Required(doc, doc.root, "sensor", "robot");
  yaml::CheckKeys(doc, sensor, "sensor", {"force_range", "torque_range", "noise", "note"});
  r.sensor.force_range_n =
      PositiveNumber(doc, yaml::Required(doc, sensor, "force_range", "sensor"), "force_range (N)");
  r.sensor.torque_range_nm = PositiveNumber(
      doc, yaml::Required(doc, sensor, "torque_range", "sensor"), "torque_range (N m)");
  if (YAML::Node n = sensor["noise"]) {
    yaml::CheckKeys(
        doc, n, "sensor noise",
        {"force_sigma", "force_bias", "force_quantum", "torque_sigma", "torque_quantum"});
    auto get = [&](const char* k, double* out) {
      if (YAML::Node x = n[k]) *out = yaml::GetNonNegative(doc, x, k);
    };
    get("force_sigma", &r.sensor.force_noise_sigma_n);
    get("force_bias", &r.sensor.force_bias_n);
    get("force_quantum", &r.sensor.force_quantum_n);
    get("torque_sigma", &r.sensor.torque_noise_sigma_nm);
    get("torque_quantum", &r.sensor.torque_quantum_nm);
  }

  if (YAML::Node params = doc.root["parameters"]) {
    if (!params.IsMap()) doc.Fail(params, "parameters: expected a mapping from names to numbers");
    for (const auto& kv : params) {
      const std::string name = ToLower(yaml::GetString(doc, kv.first, "parameter name"));
      if (r.parameters.count(name) != 0)
        doc.Fail(kv.first, "parameter " + name + " is defined twice");
      r.parameters[name] = yaml::GetNumber(doc, kv.second, "parameter " + name);
    }
  }
  if (YAML::Node t = doc.root["time_limit"]) {
    r.time_limit_s = PositiveNumber(doc, t, "time_limit (s)");
  }
  if (YAML::Node s = doc.root["still_speed"]) {
    r.still_speed = yaml::GetNonNegative(doc, s, "still_speed (in/s)");
  }
  return r;
}

}  // namespace

RobotModel LoadRobot(const std::string& path) { return LoadRobotDocument(yaml::LoadFile(path)); }

RobotModel LoadRobotText(const std::string& text, const std::string& name) {
  return LoadRobotDocument(yaml::LoadText(text, name));
}

namespace robot_detail {
RobotModel LoadRobotFromDocument(const yaml::Document& doc) { return LoadRobotDocument(doc); }
}  // namespace robot_detail

}  // namespace lama
