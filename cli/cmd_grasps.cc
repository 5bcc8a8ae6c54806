// lama grasps SCENARIO --part P [--json]: every grasp set of every component of a part at its
// initial position, pruned against the rest of the part and the scene (thesis IV.3-IV.6).

#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/pickplace_io.h"

namespace lama::cli {
namespace {

struct GraspsOptions {
  std::string file;
  std::string part;
  bool json = false;
  bool thesis_wrist_rule = false;
};

int RunGrasps(const GraspsOptions& opt) {
  int part = -1;
  const Scenario scenario = LoadPickPlaceScenario(opt.file, opt.part, &part);
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scenario.scene);
  const pickplace::GraspWorld w =
      pickplace::MakeGraspWorld(scenario.scene, scenario.robot, poses, part);
  const RigidTransform& X_WP = poses.X_WP[static_cast<std::size_t>(part)];
  pickplace::PruneOptions po;
  po.thesis_wrist_rule = opt.thesis_wrist_rule;
  const std::vector<pickplace::PrunedGset> gsets = pickplace::GraspSets(w, X_WP, {0, 0, 0}, po);
  const std::optional<pickplace::GraspChoice> choice = pickplace::ChooseGrasp(gsets, w, X_WP);
  spatial::IntersectionStats stats;
  for (const pickplace::PrunedGset& g : gsets) stats += g.stats;
  const std::string& name = scenario.scene.part(part).name;
  if (opt.json) {
    nlohmann::json out;
    out["file"] = opt.file;
    out["part"] = name;
    out["wrist_rule"] = opt.thesis_wrist_rule ? "thesis" : "exact";
    nlohmann::json arr = nlohmann::json::array();
    for (const pickplace::PrunedGset& g : gsets) arr.push_back(GsetJson(g));
    out["gsets"] = arr;
    out["choice"] = choice ? GraspChoiceJson(*choice) : nlohmann::json();
    out["intersection_stats"] = StatsJson(stats);
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << fmt::format("grasp sets of {} at its initial position ({})\n", name, opt.file);
    std::string component;
    for (const pickplace::PrunedGset& g : gsets) {
      if (g.gset.component_name != component) {
        component = g.gset.component_name;
        std::cout << component << ":\n";
      }
      std::cout << fmt::format("  {:<9} {:<34} {}", pickplace::ToString(g.gset.kind), g.gset.side,
                               pickplace::ToString(g.status()));
      if (!g.accessible) {
        std::cout << " (" << g.reason << ")\n";
        continue;
      }
      std::cout << fmt::format(" (opening {:.4g} in, legal area {:.4g} of {:.4g})\n",
                               pickplace::Opening(g.gset), g.LegalArea(), g.gset.range.Volume());
      for (const spatial::Box2& b : g.legal.boxes())
        std::cout << "      legal " << Box2Text(b, g.gset) << "\n";
      for (const pickplace::Blocker& b : g.blocked_by) {
        std::cout << fmt::format("      blocked by {} ({}) at the {}: {}\n", b.object, b.solid,
                                 b.hand_piece, Box2Text(b.removed, g.gset));
      }
    }
    if (choice) {
      std::cout << "chosen: " << choice->why << "\n";
      const Eigen::Vector3d p = choice->X_WH.translation();
      std::cout << fmt::format("  hand at ({:.4g}, {:.4g}, {:.4g}) in T, opening {:.4g} in\n",
                               p.x() + 0.0, p.y() + 0.0, p.z() + 0.0, choice->opening);
    } else {
      std::cout << "no legal grasp\n";
    }
    std::cout << "intersection operations: " << stats.ToString() << "\n";
    std::cout << "(LGSET coordinates: x across the face, y the finger tips' height from the "
                 "component's center; PGSET: theta and z or r. Inches, degrees.)\n";
  }
  return choice ? kExitOk : kExitInfeasible;
}

}  // namespace

void RegisterGrasps(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<GraspsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "grasps", "List and prune the grasp sets of every component of a part (thesis IV.3-IV.6)");
  cmd->footer(
      "For each component: its LGSETs (cuboids: 12, one per side of each face pair), PGSET[1]s\n"
      "(a cylinder from either end), and the Little Robot's LGSET[2]/LGSET[3] for a cylinder on\n"
      "its side (else PGSET[2]/PGSET[3]); whether the robot can use it (IV.5), the legal ranges "
      "of\n"
      "finger-tip positions left after pruning (IV.4) and what blocked the rest. The grasp chosen\n"
      "by IV.6's ranking is printed last. Exit codes: 0 a legal grasp exists, 3 none, 2 bad "
      "input.\n"
      "See docs/pickplace.md.");
  cmd->add_option("SCENARIO", opt->file, "scenario YAML file (names the scene and the robot)")
      ->required();
  cmd->add_option("--part", opt->part, "the part to grasp (name or alias)")->required();
  cmd->add_flag("--json", opt->json, "print the grasp sets as a JSON object");
  cmd->add_flag("--thesis-wrist-rule", opt->thesis_wrist_rule,
                "prune the wrist as IV.4.1 literally does: every tip below an obstacle's top");
  cmd->callback([run, opt] { *run = [opt] { return RunGrasps(*opt); }; });
}

}  // namespace lama::cli
