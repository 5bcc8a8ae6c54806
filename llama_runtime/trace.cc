#include "llama_runtime/trace.h"

#include <cmath>

namespace lama::llama {

using nlohmann::json;

json ToJson(const ForceCondition& c) {
  switch (c.kind) {
    case ForceCondition::Kind::kTest: {
      const char* op = c.op == ForceCondition::Op::kLess      ? "<"
                       : c.op == ForceCondition::Op::kGreater ? ">"
                                                              : "=";
      return json{{"channel", ToString(c.channel)}, {"op", op}, {"threshold", c.threshold + 0.0}};
    }
    case ForceCondition::Kind::kAnd:
    case ForceCondition::Kind::kOr: {
      json list = json::array();
      for (const ForceCondition& child : c.children) list.push_back(ToJson(child));
      return json{{c.kind == ForceCondition::Kind::kAnd ? "and" : "or", list}};
    }
    case ForceCondition::Kind::kNot:
      return json{{"not", c.children.empty() ? json() : ToJson(c.children[0])}};
  }
  return json();
}

json AxesToJson(const AxisValues& axes, const RobotModel& robot) {
  json out = json::object();
  for (int i = 0; i < kAxisCount; ++i) {
    const Axis a = static_cast<Axis>(i);
    if (!robot.HasAxis(a)) continue;
    out[std::string(ToString(a))] = axes[static_cast<std::size_t>(i)] + 0.0;
  }
  return out;
}

json ToJson(const MotionRecord& r, const RobotModel& robot) {
  json goals = json::array();
  for (const AxisGoal& g : r.request.goals) {
    goals.push_back({{"axis", std::string(ToString(g.axis))}, {"target", g.target + 0.0}});
  }
  json servos = json::array();
  for (const ForceServo& s : r.request.servos) {
    servos.push_back({{"axis", std::string(ToString(s.axis))}, {"force", s.force + 0.0}});
  }
  json out = {
      {"motion", r.index},
      {"source", {{"file", r.source.file}, {"line", r.source.line}, {"col", r.source.col}}},
      {"statement", r.statement},
      {"local_ref",
       {{"origin",
         {r.local_ref_origin.x() + 0.0, r.local_ref_origin.y() + 0.0,
          r.local_ref_origin.z() + 0.0}},
        {"axes", r.local_ref_axes}}},
      {"request",
       {{"goals", goals},
        {"servos", servos},
        {"stop_when", r.request.stop_when ? ToJson(*r.request.stop_when) : json()}}},
      {"start", AxesToJson(r.result.start, robot)},
      {"end", AxesToJson(r.result.end, robot)},
      {"termination", ToString(r.result.termination)},
      {"forces",
       {{"x", r.result.forces.x + 0.0},
        {"y", r.result.forces.y + 0.0},
        {"z", r.result.forces.z + 0.0},
        {"r", r.result.forces.r + 0.0}}},
      {"time_s", {r.result.start_time_s, r.result.end_time_s}},
  };
  if (r.has_ground_truth) {
    json contacts = json::array();
    for (const ObservedContact& c : r.contacts) {
      contacts.push_back({{"a", c.a},
                          {"b", c.b},
                          {"max_force_n", c.max_force_n},
                          {"first_time_s", c.first_time_s},
                          {"axes_at_first", AxesToJson(c.axes_at_first, robot)},
                          {"readings_at_first", AxesToJson(c.readings_at_first, robot)}});
    }
    // Each part's true pose at the end: position (in) and rotation as a quaternion (w x y z).
    json poses = json::array();
    for (const RigidTransform& X : r.part_poses) {
      const Eigen::Vector3d p = X.translation();
      const Eigen::Quaterniond q(X.rotation());
      auto r5 = [](double v) { return std::round(v * 1e5) / 1e5 + 0.0; };
      poses.push_back(
          {r5(p.x()), r5(p.y()), r5(p.z()), r5(q.w()), r5(q.x()), r5(q.y()), r5(q.z())});
    }
    out["ground_truth"] = {{"contacts", contacts}, {"part_poses", poses}};
  }
  return out;
}

void JsonLinesTrace::OnMotion(const MotionRecord& record) {
  text_ += ToJson(record, robot_).dump();
  text_ += '\n';
  ++records_;
}

}  // namespace lama::llama
