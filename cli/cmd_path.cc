// lama path SCENARIO --part P --to X,Y,Z[,RZ] [--json]: grasp a part where it is and plan a
// collision-free path for the hand holding it to a destination (thesis IV.1.3, IV.7).

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/pickplace_io.h"
#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"

namespace lama::cli {
namespace {

struct PathCliOptions {
  std::string file;
  std::string part;
  std::string to;
  double clearance = 0.05;
  bool json = false;
};

// "x,y,z" or "x,y,z,rz_deg": the part frame's destination in T (turned by rz about T's z).
RigidTransform ParseTo(const std::string& text, const RigidTransform& X_WP_start) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(x)) {
      throw InputError({"--to", 1, static_cast<int>(pos) + 1},
                       "expected X,Y,Z[,RZ]: the part's position in T (in) and an optional turn "
                       "about T's z (deg), got '" +
                           text + "'");
    }
    v.push_back(x);
    pos = comma + 1;
  }
  if (v.size() != 3 && v.size() != 4) {
    throw InputError({"--to", 1, 1}, "expected 3 or 4 numbers X,Y,Z[,RZ], got '" + text + "'");
  }
  const double rz = v.size() == 4 ? Degrees(v[3]) : 0.0;
  return RigidTransform(RotationZ(rz) * X_WP_start.rotation(), Eigen::Vector3d(v[0], v[1], v[2]));
}

nlohmann::json VecJson(const Eigen::Vector3d& p) { return ToJson(p); }

// How many grasps are legal at each end, and what blocks them at the destination (the robot's
// travel, the table, another part...): the reason a destination has no grasp is usually one of
// these, and the user should not have to guess it.
std::string WhyNoGrasp(const std::string& part, const std::vector<pickplace::PrunedGset>& start,
                       const std::vector<pickplace::PrunedGset>& to) {
  const auto legal = [](const std::vector<pickplace::PrunedGset>& sets) {
    int n = 0;
    for (const pickplace::PrunedGset& g : sets) {
      if (g.accessible && g.LegalArea() > 0) ++n;
    }
    return n;
  };
  std::string why = fmt::format("{} of {} grasps are legal where it is, {} at the destination",
                                legal(start), start.size(), legal(to));
  std::map<std::string, int> blockers;  // "ROBOT (X travel)", "TABLE": in how many gsets
  for (const pickplace::PrunedGset& g : to) {
    if (!g.accessible || g.LegalArea() > 0) continue;
    std::set<std::string> mine;
    for (const pickplace::Blocker& b : g.blocked_by) {
      mine.insert(b.hand_piece == "reach" ? "the robot's " + b.solid
                  : b.object == part      ? "the part's other components"
                                          : b.object);
    }
    for (const std::string& m : mine) ++blockers[m];
  }
  if (!blockers.empty()) {
    std::string list;
    for (const auto& [what, n] : blockers) {
      list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", what, n);
    }
    why += "; there, grasps are blocked by " + list;
  }
  return why;
}

int RunPath(const PathCliOptions& opt) {
  int part = -1;
  const Scenario scenario = LoadPickPlaceScenario(opt.file, opt.part, &part);
  if (!(opt.clearance >= 0)) throw InputError({"--clearance", 0, 0}, "must be a length >= 0");
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scenario.scene);
  const pickplace::GraspWorld w =
      pickplace::MakeGraspWorld(scenario.scene, scenario.robot, poses, part);
  const RigidTransform X_WP = poses.X_WP[static_cast<std::size_t>(part)];
  const RigidTransform X_WP_to = ParseTo(opt.to, X_WP);
  const std::string& name = scenario.scene.part(part).name;
  // IV.1.3 (1)-(4): the grasp ranges at the start and at the destination, intersected; the best.
  const std::vector<pickplace::PrunedGset> both =
      pickplace::GraspRangesOver(w, {{X_WP, {0, 0, 0}}, {X_WP_to, {0, 0, 0}}});
  const std::optional<pickplace::GraspChoice> choice = pickplace::ChooseGrasp(both, w, X_WP);
  if (!choice) {
    std::cerr << fmt::format(
        "lama path: no grasp of {} is legal both where it is and at the destination ({:g}, {:g}, "
        "{:g}): {}\n",
        name, X_WP_to.translation().x(), X_WP_to.translation().y(), X_WP_to.translation().z(),
        WhyNoGrasp(name, pickplace::GraspSets(w, X_WP), pickplace::GraspSets(w, X_WP_to)));
    return kExitInfeasible;
  }
  pickplace::PathOptions po;
  po.clearance = opt.clearance;
  po.robot = &scenario.robot;
  const RigidTransform X_WH_to = X_WP_to * choice->X_PH;
  const pickplace::PathResult path = pickplace::PlanPath(
      w.world, pickplace::Carried(w, *choice, choice->X_WH), choice->X_WH, X_WH_to, po);
  if (opt.json) {
    nlohmann::json out;
    out["file"] = opt.file;
    out["part"] = name;
    out["grasp"] = GraspChoiceJson(*choice);
    out["status"] = std::string(pickplace::ToString(path.status));
    out["message"] = path.message;
    nlohmann::json via = nlohmann::json::array();
    for (const Eigen::Vector3d& p : path.via_W) via.push_back(VecJson(p));
    out["via_points_T"] = via;
    nlohmann::json segs = nlohmann::json::array();
    for (const pickplace::PathSegment& s : path.segments) {
      segs.push_back({{"from", VecJson(s.from_W)},
                      {"to", VecJson(s.to_W)},
                      {"clearance", s.clearance},
                      {"nearest", s.nearest}});
    }
    out["segments"] = segs;
    out["strategies"] = path.strategies;
    out["avoided"] = path.avoided;
    out["clearance"] = path.clearance;
    out["clearance_cap"] = po.clearance_cap;
    out["intersection_stats"] = StatsJson(path.stats);
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << fmt::format("path of {} ({}): {}\n", name, opt.file,
                             pickplace::ToString(path.status));
    std::cout << "grasp: " << choice->why << "\n";
    if (!path.message.empty()) std::cout << path.message << "\n";
    for (std::size_t i = 0; i < path.via_W.size(); ++i) {
      const Eigen::Vector3d& p = path.via_W[i];
      std::cout << fmt::format("  {} hand at ({:.4g}, {:.4g}, {:.4g})", i, p.x() + 0.0, p.y() + 0.0,
                               p.z() + 0.0);
      if (i > 0) {
        const pickplace::PathSegment& s = path.segments[i - 1];
        std::cout << fmt::format("  segment clearance {}{:.4g} in{}",
                                 s.clearance >= po.clearance_cap ? ">= " : "", s.clearance,
                                 s.nearest.empty() ? "" : " (nearest: " + s.nearest + ")");
      }
      std::cout << "\n";
    }
    if (path.status == pickplace::PathStatus::kOk) {
      std::string strategies, avoided;
      for (const std::string& s : path.strategies)
        strategies += (strategies.empty() ? "" : ", ") + s;
      for (const std::string& s : path.avoided) avoided += (avoided.empty() ? "" : ", ") + s;
      std::cout << "strategies: " << strategies << (avoided.empty() ? "" : "; avoided: " + avoided)
                << "\n";
      std::cout << fmt::format("swept volume's clearance to the nearest obstacle: {:.4g} in\n",
                               path.clearance);
    }
    std::cout << "intersection operations: " << path.stats.ToString() << "\n";
  }
  return path.status == pickplace::PathStatus::kOk ? kExitOk : kExitInfeasible;
}

}  // namespace

void RegisterPath(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<PathCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "path", "Grasp a part and plan a collision-free path to a destination (thesis IV.1.3, IV.7)");
  cmd->footer(
      "The grasp is chosen (IV.6) among the ranges legal both at the part's initial position and "
      "at\n"
      "the destination; the path of the hand holding the part rises above obstacles (IV.7.2) and\n"
      "detours sideways when rising cannot clear. Prints the via points (the hand's origin in T)\n"
      "and each segment's clearance to the nearest obstacle. Exit codes: 0 a path, 3 no grasp or\n"
      "no path, 2 bad input. See docs/pickplace.md.");
  cmd->add_option("SCENARIO", opt->file, "scenario YAML file")->required();
  cmd->add_option("--part", opt->part, "the part to move (name or alias)")->required();
  cmd->add_option("--to", opt->to,
                  "X,Y,Z[,RZ]: the part frame's destination in T (in), turned by RZ deg about z")
      ->required();
  cmd->add_option("--clearance", opt->clearance,
                  "in: the margin kept over obstacles when rising or detouring (default 0.05)");
  cmd->add_flag("--json", opt->json, "print the path as a JSON object");
  cmd->callback([run, opt] { *run = [opt] { return RunPath(*opt); }; });
}

}  // namespace lama::cli
