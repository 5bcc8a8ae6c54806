// lama physics-check [--json] [--seed N] [--scenario FILE]: the calibration experiments of the
// simulated Little Robot (issue #3) on the piston parts, one line per check with its figures and
// PASS/FAIL, and the realtime factor of the full piston scene. Exit 0 only if every check passes.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/validators.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "robots/physics_checks.h"

namespace lama::cli {
namespace {

struct PhysicsCheckOptionsCli {
  bool json = false;
  std::uint64_t seed = 1;
  std::string scenario;
};

// The rod-on-pin scenario: as given, else scenarios/rod_on_pin.yaml under the working directory or
// the source tree the program was built from.
std::string FindScenario(const std::string& given) {
  if (!given.empty()) return given;
  const std::string rel = "scenarios/rod_on_pin.yaml";
  if (std::filesystem::exists(rel)) return rel;
  const std::string built = std::string(LAMA_DATA_DIR) + "/" + rel;
  if (std::filesystem::exists(built)) return built;
  throw InputError(SourceLocation{rel, 0, 0},
                   "cannot find the rod-on-pin scenario; give it with --scenario FILE");
}

int RunPhysicsCheck(const PhysicsCheckOptionsCli& opt) {
  const Scenario scenario = LoadScenario(FindScenario(opt.scenario));
  PhysicsCheckOptions options;
  options.seed = opt.seed;
  const std::vector<CheckResult> results = RunPhysicsChecks(scenario, options);
  const RealtimeMeasure rt = MeasureRealtime(scenario, options);
  bool all = true;
  for (const CheckResult& r : results) all = all && r.pass;

  if (opt.json) {
    nlohmann::json out;
    out["seed"] = opt.seed;
    out["time_step_s"] = options.world.time_step_s;
    for (const CheckResult& r : results) {
      nlohmann::json j;
      j["pass"] = r.pass;
      j["summary"] = r.summary;
      for (const CheckFigure& f : r.figures) j[f.name] = f.value;
      for (const auto& [k, v] : r.labels) j[k] = v;
      j["sim_s"] = r.sim_s;
      j["step_wall_s"] = r.step_wall_s;
      j["step_cpu_s"] = r.step_cpu_s;
      out[r.name] = std::move(j);
    }
    out["realtime_factor"] = rt.realtime_factor();
    out["realtime_factor_cpu"] = rt.realtime_factor_cpu();
    nlohmann::json phases = nlohmann::json::array();
    for (const RealtimePhase& p : rt.phases) {
      phases.push_back({{"name", p.name},
                        {"sim_s", p.sim_s},
                        {"wall_s", p.wall_s},
                        {"cpu_s", p.cpu_s},
                        {"steps", p.steps},
                        {"realtime_factor", p.wall_s > 0 ? p.sim_s / p.wall_s : 0.0}});
    }
    out["realtime"] = {{"phases", phases},  {"sim_s", rt.sim_s}, {"wall_s", rt.wall_s},
                       {"cpu_s", rt.cpu_s}, {"steps", rt.steps}, {"goal", 20.0}};
    out["checks_realtime_factor"] = RealtimeFactor(results);
    out["pass"] = all;
    std::cout << out.dump(2) << "\n";
  } else {
    for (const CheckResult& r : results) {
      std::cout << fmt::format("{:<14} {}  {}\n", r.name, r.pass ? "PASS" : "FAIL", r.summary);
    }
    std::cout << fmt::format(
        "realtime_factor {:.1f} (simulated s per wall s; {:.1f} per CPU s) stepping the full "
        "piston "
        "scene at dt = {:.6f} s, {} steps; goal 20\n",
        rt.realtime_factor(), rt.realtime_factor_cpu(), options.world.time_step_s, rt.steps);
    for (const RealtimePhase& p : rt.phases) {
      std::cout << fmt::format("  {:<10} {:7.3f} s simulated, {:6.1f} x realtime\n", p.name,
                               p.sim_s, p.wall_s > 0 ? p.sim_s / p.wall_s : 0.0);
    }
    std::cout << (all ? "all checks pass\n" : "some checks FAIL\n");
  }
  return all ? kExitOk : kExitFailed;
}

}  // namespace

void RegisterPhysicsCheck(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<PhysicsCheckOptionsCli>();
  CLI::App* cmd = app.add_subcommand(
      "physics-check",
      "Run the calibration experiments of the simulated Little Robot on the piston parts: "
      "tight_fit, rim_landing, table_touch, overforce, force_reading, noise, slip, determinism; "
      "print each with its figures and PASS/FAIL, and the realtime factor. Exit 0 only if all "
      "pass");
  cmd->add_flag("--json", opt->json,
                "print a JSON object: one member per check with its figures and `pass`, and "
                "`realtime_factor` (simulated s per wall s)");
  cmd->add_option("--seed", opt->seed, "seed of every random draw (default 1)")
      ->check(SeedNumber());
  cmd->add_option("--scenario", opt->scenario,
                  "the rod-on-pin scenario the set-ups are built from (default "
                  "scenarios/rod_on_pin.yaml)");
  cmd->callback([run, opt] { *run = [opt] { return RunPhysicsCheck(*opt); }; });
}

}  // namespace lama::cli
