// lama plan SCENARIO [--operators FILE] [--json] [--explain]: the Assembly Planner (thesis ch.
// VI): the scenario's assembly description (Fig 1.7) completed into an assembly plan (Fig 1.8).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/data_files.h"
#include "cli/exit_codes.h"
#include "cli/validators.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "planner/assembly/planner.h"
#include "planner/assembly/stability.h"

namespace lama::cli {
namespace {

struct PlanCliOptions {
  std::string scenario;
  std::string operators;
  bool json = false;
  bool explain = false;
  bool physics = false;
  int max_nodes = 10000;
  bool compilable = false;
};

// The operator file: as given, else operators/assembly_operators.lisp beside the scenario, else
// the source tree's.
std::string FindOperators(const PlanCliOptions& opt) {
  if (!opt.operators.empty()) return opt.operators;
  return FindBesideScenario(opt.scenario, "operators/assembly_operators.lisp", LAMA_DATA_DIR,
                            "the assembly operator file; give it with --operators FILE");
}

int RunPlan(const PlanCliOptions& opt) {
  const Scenario scenario = spatial::LoadClearScenario(opt.scenario);
  const assembly::OperatorLibrary ops = assembly::LoadOperators(FindOperators(opt));
  assembly::PlanOptions po;
  po.max_nodes = opt.max_nodes;
  po.clamps_as_compiled = opt.compilable;
  if (opt.physics) po.settle = assembly::BulletSettle(scenario.scene);
  const assembly::PlanResult r = assembly::PlanAssembly(scenario, ops, po);
  if (opt.json) {
    std::cout << assembly::PlanJson(r).dump(2) << "\n";
  } else if (r.feasible) {
    std::cout << assembly::FormatPlan(r);
  }
  if (opt.explain && !opt.json) {
    std::cout << fmt::format("\n; what the planner computed from the scene ({}):\n", ops.file);
    for (const std::string& f : r.facts) std::cout << ";   " << f << "\n";
    std::cout << fmt::format("; the search ({} operator applications):\n", r.nodes);
    for (const std::string& t : r.tried) std::cout << ";   " << t << "\n";
    if (r.feasible) {
      std::cout << "; why each step:\n";
      for (std::size_t i = 0; i < r.steps.size(); ++i) {
        std::cout << fmt::format(";   {:>2}. {} {}: {}\n", i + 1, r.steps[i].op,
                                 r.steps[i].args.front().second, r.steps[i].why);
      }
    }
  }
  if (!r.feasible) {
    std::cerr << "lama plan: no plan exists: " << r.reason << "\n";
    return kExitInfeasible;
  }
  return kExitOk;
}

}  // namespace

void RegisterPlan(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<PlanCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Complete a scenario's assembly description (thesis Fig 1.7) into an assembly plan (Fig "
      "1.8) with the Assembly Planner (ch. VI): which part is held and which clamped, the vise "
      "angle, part orientations and the GRASP/UNGRASP/PLACE-IN-VISE/REMOVE-FROM-VISE steps, by "
      "bounded backtracking search. Exit 0 planned, 2 bad input, 3 no plan exists (the reason "
      "is printed).");
  cmd->add_option("scenario", opt->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--operators", opt->operators,
                  "assembly operator file (docs/assembly.md; default: "
                  "operators/assembly_operators.lisp beside the scenario)");
  cmd->add_flag("--json", opt->json,
                "print {\"plan\": [{\"op\", \"obj\" or \"obj1\"/\"obj2\", \"such_that\"}, ...]}");
  cmd->add_flag("--explain", opt->explain,
                "print what was computed from the scene, what the search tried and why each "
                "step is there");
  cmd->add_flag("--physics", opt->physics,
                "decide whether a part let go on a pin stays as placed by settling it in the "
                "Bullet world (Fig 6.2) instead of the static center-of-mass test");
  cmd->add_option("--max-nodes", opt->max_nodes, "bound on the search (operator applications)")
      ->check(WholeAtLeast(1));
  cmd->add_flag("--compilable", opt->compilable,
                "plan as lama compile and lama run do: the vise clamps only what the feedback "
                "planner's PLACE-IN-VISE can (a part's longest solid cylinder, lying horizontal), "
                "so the plan compiles; without it, the thesis's vise (upright parts at -90 deg, "
                "blocks)");
  cmd->callback([opt, run] { *run = [opt] { return RunPlan(*opt); }; });
}

}  // namespace lama::cli
