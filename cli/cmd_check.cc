// lama check FILE [--json]: validates a scene, robot or scenario and prints its part trees.

#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"

namespace lama::cli {
namespace {

struct CheckOptions {
  std::string file;
  bool json = false;
};

// Adding 0.0 turns -0 into 0, so that printed poses do not show "-0".
std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
}

std::string AnglesDeg(const RigidTransform& X) {
  const Eigen::Vector3d a = X.angles();
  return fmt::format("({:.4g}, {:.4g}, {:.4g}) deg", ToDegrees(a.x()) + 0.0, ToDegrees(a.y()) + 0.0,
                     ToDegrees(a.z()) + 0.0);
}

void PrintPart(const Part& part, const SceneModel* scene) {
  std::string header = "part " + part.name;
  if (!part.aliases.empty()) {
    header += " (also";
    for (const std::string& a : part.aliases) header += " " + a;
    header += ")";
  }
  if (!part.material.empty()) header += ", " + part.material;
  if (scene != nullptr) {
    const MassProperties m = scene->PartMass(scene->FindPart(part.name));
    header += fmt::format(", mass {:.3f} g", m.mass_kg * 1000);
  }
  std::cout << header << "\n";
  for (const Component& c : part.components) {
    std::string dims;
    if (c.primitive.is_cylindrical()) {
      dims = fmt::format("radius {:.4g} length {:.4g}", c.primitive.radius, c.primitive.length);
    } else {
      dims = fmt::format("size {:.4g} x {:.4g} x {:.4g}", c.primitive.size.x(),
                         c.primitive.size.y(), c.primitive.size.z());
    }
    std::cout << fmt::format("  {:<16} {:<13} {:<28} at {} angles {}", c.name,
                             ToString(c.primitive.type), dims, Vec(c.X_PC.translation()),
                             AnglesDeg(c.X_PC))
              << "\n";
  }
}

void PrintScene(const SceneModel& scene) {
  std::cout << fmt::format("table {:.4g} x {:.4g} x {:.4g} in{}\n", scene.table.size.x(),
                           scene.table.size.y(), scene.table.size.z(),
                           scene.table.material.empty() ? "" : ", " + scene.table.material);
  if (scene.vise) {
    std::cout << fmt::format("vise at {} (angle {:.4g} deg, opening {:.4g} in)\n",
                             Vec(scene.vise->pivot_T), ToDegrees(scene.vise->angle),
                             scene.vise->opening);
  }
  for (const Part& p : scene.parts) PrintPart(p, &scene);
  for (const Placement& pl : scene.placements) {
    std::cout << fmt::format("placement {} in {} at {} angles {}", scene.part(pl.part).name,
                             ToString(pl.frame), Vec(pl.X_FP.translation()), AnglesDeg(pl.X_FP));
    if (pl.uncertainty.position_radius > 0 || pl.uncertainty.angle > 0 || pl.uncertainty.z > 0) {
      std::cout << fmt::format(", uncertainty {:.4g} in, z {:.4g} in, {:.4g} deg",
                               pl.uncertainty.position_radius, pl.uncertainty.z,
                               ToDegrees(pl.uncertainty.angle));
    }
    std::cout << "\n";
  }
}

void PrintRobot(const RobotModel& robot) {
  std::cout << "robot " << robot.name << "\n";
  for (int i = 0; i < kAxisCount; ++i) {
    const Axis a = static_cast<Axis>(i);
    const AxisSpec& s = robot.axis(a);
    if (!s.present) continue;
    const bool rot = IsRotary(a);
    const double k = rot ? 180.0 / kPi : 1.0;
    std::cout << fmt::format(
        "  axis {:<4} travel [{:.4g}, {:.4g}] {}  speed {:.4g}  accuracy {:.4g}  "
        "resolution {:.4g}\n",
        ToString(a), s.min * k, s.max * k, rot ? "deg" : "in", s.max_speed * k, s.accuracy * k,
        s.resolution * k);
  }
  std::cout << "  wrist " << Vec(robot.hand.wrist_size) << ", fingers "
            << Vec(robot.hand.finger_size)
            << fmt::format(", max opening {:.4g} in, grip {:.4g} N\n", robot.hand.max_opening,
                           robot.hand.grip_force_n);
  for (const auto& [name, value] : robot.parameters) {
    std::cout << fmt::format("  parameter \"{}\" = {:.6g}\n", name, value);
  }
}

int RunCheck(const CheckOptions& opt) {
  AnyModel model = LoadAny(opt.file);
  // The parts together: clear of each other and of the cell at their start.
  if (auto* scene = std::get_if<SceneModel>(&model)) spatial::CheckPlacementsClear(*scene);
  if (auto* scenario = std::get_if<Scenario>(&model))
    spatial::CheckPlacementsClear(scenario->scene);
  nlohmann::json out;
  out["file"] = opt.file;
  if (auto* scene = std::get_if<SceneModel>(&model)) {
    if (opt.json) {
      out.update(SceneToJson(*scene));
      out["kind"] = "scene";
    } else {
      std::cout << "scene " << opt.file << ": OK\n";
      PrintScene(*scene);
    }
  } else if (auto* robot = std::get_if<RobotModel>(&model)) {
    if (opt.json) {
      out.update(RobotToJson(*robot));
      out["kind"] = "robot";
    } else {
      std::cout << "robot file " << opt.file << ": OK\n";
      PrintRobot(*robot);
    }
  } else {
    const Scenario& s = std::get<Scenario>(model);
    if (opt.json) {
      out.update(SceneToJson(s.scene));
      out["kind"] = "scenario";
      out["name"] = s.name;
      out["scene"] = s.scene_file;
      out["robot"] = RobotToJson(s.robot);
      auto steps = [](const std::vector<AssemblyStep>& list) {
        nlohmann::json arr = nlohmann::json::array();
        for (const AssemblyStep& st : list) {
          nlohmann::json j = {{"op", st.op}};
          for (const auto& [k, v] : st.args) {
            std::string key = k;
            for (char& c : key)
              c = static_cast<char>(c == '-' ? '_' : std::tolower(static_cast<unsigned char>(c)));
            j[key] = v.ToString();
          }
          arr.push_back(std::move(j));
        }
        return arr;
      };
      out["description"] = steps(s.description);
      if (s.plan) out["plan"] = steps(*s.plan);
      nlohmann::json goal = nlohmann::json::array();
      for (const auto& g : s.goal) goal.push_back(g.ToString());
      out["goal"] = goal;
    } else {
      std::cout << "scenario " << opt.file << (s.name.empty() ? "" : " (" + s.name + ")")
                << ": OK\n";
      std::cout << "scene " << s.scene_file << "\n";
      PrintScene(s.scene);
      std::cout << "robot " << s.robot_file << "\n";
      PrintRobot(s.robot);
      std::cout << "description (" << s.description.size() << " operations):\n";
      for (const AssemblyStep& st : s.description) std::cout << "  " << st.form.ToString() << "\n";
      if (s.plan) {
        std::cout << "plan (" << s.plan->size() << " operations):\n";
        for (const AssemblyStep& st : *s.plan) std::cout << "  " << st.form.ToString() << "\n";
      }
      std::cout << "goal:\n";
      for (const auto& g : s.goal) std::cout << "  " << g.ToString() << "\n";
    }
  }
  if (opt.json) std::cout << out.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void RegisterCheck(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Validate a scene, robot or scenario file and print its part trees");
  cmd->add_option("FILE", opt->file, "scene, robot or scenario YAML file")->required();
  cmd->add_flag("--json", opt->json,
                "print a JSON object with a `parts` array (components with type, dimensions in "
                "inches and pose in the part frame)");
  cmd->callback([run, opt] { *run = [opt] { return RunCheck(*opt); }; });
}

}  // namespace lama::cli
