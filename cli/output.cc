#include "cli/output.h"

#include <filesystem>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama::cli {

nlohmann::json ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json RotationToJson(const Eigen::Matrix3d& R) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({R(i, 0), R(i, 1), R(i, 2)});
  return rows;
}

nlohmann::json PoseToJson(const RigidTransform& X) {
  const Eigen::Vector3d a = X.angles();
  return {{"position", ToJson(X.translation())},
          {"rotation", RotationToJson(X.rotation())},
          {"angles_deg", {ToDegrees(a.x()), ToDegrees(a.y()), ToDegrees(a.z())}}};
}

nlohmann::json PartToJson(const Part& part, const SceneModel* scene) {
  nlohmann::json comps = nlohmann::json::array();
  for (const Component& c : part.components) {
    nlohmann::json j;
    j["name"] = c.name;
    if (!c.aliases.empty()) j["aliases"] = c.aliases;
    j["type"] = std::string(ToString(c.primitive.type));
    if (c.primitive.is_cylindrical()) {
      j["radius"] = c.primitive.radius;
      j["length"] = c.primitive.length;
      j["sides"] = c.primitive.sides;
    } else {
      j["size"] = ToJson(c.primitive.size);
    }
    j["parent"] =
        c.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(part.component(c.parent).name);
    j["position"] = ToJson(c.X_PC.translation());
    j["rotation"] = RotationToJson(c.X_PC.rotation());
    if (!c.material.empty()) j["material"] = c.material;
    comps.push_back(std::move(j));
  }
  nlohmann::json j = {{"name", part.name}, {"components", comps}};
  if (!part.aliases.empty()) j["aliases"] = part.aliases;
  if (!part.material.empty()) j["material"] = part.material;
  if (scene != nullptr) {
    const int index = scene->FindPart(part.name);
    const MassProperties m = scene->PartMass(index);
    j["mass_kg"] = m.mass_kg;
    j["center_of_mass"] = ToJson(m.com_P);
  }
  return j;
}

nlohmann::json SceneToJson(const SceneModel& scene) {
  nlohmann::json parts = nlohmann::json::array();
  for (const Part& p : scene.parts) parts.push_back(PartToJson(p, &scene));
  nlohmann::json placements = nlohmann::json::array();
  for (const Placement& pl : scene.placements) {
    nlohmann::json j = PoseToJson(pl.X_FP);
    j["part"] = scene.part(pl.part).name;
    j["frame"] = std::string(ToString(pl.frame));
    j["uncertainty"] = {{"position", pl.uncertainty.position_radius},
                        {"z", pl.uncertainty.z},
                        {"angle", pl.uncertainty.angle}};
    if (!pl.constraints.empty()) j["constraints"] = pl.constraints;
    placements.push_back(std::move(j));
  }
  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : scene.materials) {
    materials.push_back({{"name", m.name}, {"density_g_cm3", m.density_g_cm3}});
  }
  nlohmann::json j = {
      {"parts", parts},
      {"placements", placements},
      {"materials", materials},
      {"table", {{"size", ToJson(scene.table.size)}, {"material", scene.table.material}}}};
  if (scene.vise) {
    j["vise"] = {{"pivot", ToJson(scene.vise->pivot_T)},
                 {"angle", scene.vise->angle},
                 {"opening", scene.vise->opening},
                 {"jaw_size", ToJson(scene.vise->jaw_size)}};
  }
  return j;
}

nlohmann::json RobotToJson(const RobotModel& robot) {
  nlohmann::json axes = nlohmann::json::object();
  for (int i = 0; i < kAxisCount; ++i) {
    const Axis a = static_cast<Axis>(i);
    const AxisSpec& s = robot.axis(a);
    if (!s.present) continue;
    std::string name(ToString(a));
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    axes[name] = {{"travel", {s.min, s.max}}, {"home", s.home},
                  {"speed", s.max_speed},     {"accel", s.max_accel},
                  {"accuracy", s.accuracy},   {"resolution", s.resolution}};
  }
  // The hand as a part, so that `parts` lists its geometry like any other (Fig 4.7).
  Part hand;
  hand.name = "HAND";
  Component wrist;
  wrist.name = "WRIST";
  wrist.primitive = Primitive::Cuboid(robot.hand.wrist_size.x(), robot.hand.wrist_size.y(),
                                      robot.hand.wrist_size.z());
  wrist.X_parent_C = robot.hand.X_H_wrist();
  hand.components.push_back(wrist);
  for (int side : {1, -1}) {
    Component f;
    f.name = side > 0 ? "FINGER+" : "FINGER-";
    f.primitive = Primitive::Cuboid(robot.hand.finger_size.x(), robot.hand.finger_size.y(),
                                    robot.hand.finger_size.z());
    f.parent = 0;
    f.X_parent_C =
        robot.hand.X_H_wrist().inverse() * robot.hand.X_H_finger(side, robot.hand.max_opening);
    hand.components.push_back(f);
  }
  hand.UpdatePoses();
  return {{"name", robot.name},
          {"axes", axes},
          {"hand",
           {{"wrist", ToJson(robot.hand.wrist_size)},
            {"finger", ToJson(robot.hand.finger_size)},
            {"max_opening", robot.hand.max_opening},
            {"grip_force", robot.hand.grip_force_n}}},
          {"parts", nlohmann::json::array({PartToJson(hand, nullptr)})},
          {"sensor",
           {{"force_range", robot.sensor.force_range_n},
            {"torque_range", robot.sensor.torque_range_nm},
            {"force_sigma", robot.sensor.force_noise_sigma_n},
            {"force_bias", robot.sensor.force_bias_n},
            {"force_quantum", robot.sensor.force_quantum_n}}},
          {"parameters", robot.parameters}};
}

void CheckOutputDirectory(const std::string& flag, const std::string& dir) {
  std::error_code ec;
  if (dir.empty()) throw InputError(SourceLocation{flag, 0, 0}, "expected a directory, got ''");
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw InputError(SourceLocation{flag, 0, 0},
                     "'" + dir + "' exists and is not a directory: give a directory to write into");
  }
}

}  // namespace lama::cli
