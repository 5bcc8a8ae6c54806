// lama exec PROGRAM.llama --scenario SCENARIO.yaml [--seed N] [--trace FILE] [--param NAME=VALUE
// ...] [--json]: checks a LLAMA program and runs it against the scenario's robot (issue #4).
//
// Exit codes: 0 the program finished; 1 it raised (ERROR ...); 2 it could not be read or checked,
// or it faulted while running (both located at FILE:LINE:COL); the scenario's goal does not
// change the exit code (--json reports it as goal_met).

#include <fmt/format.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/validators.h"
#include "engine/common/error.h"
#include "engine/constraints/goal.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "llama_runtime/checker.h"
#include "llama_runtime/interpreter.h"
#include "llama_runtime/trace.h"
#include "robots/robot_factory.h"

namespace lama::cli {
namespace {

using nlohmann::json;

struct ExecOptions {
  std::string program;
  std::string scenario;
  std::uint64_t seed = 1;
  std::string trace;
  std::vector<std::string> params;
  std::string robot = "simulated";
  long long max_statements = 200'000'000;
  bool json = false;
  bool no_noise = false;
};

// Counts terminations and forwards every record to the JSON-lines trace when one is written.
class CountingSink : public llama::TraceSink {
 public:
  explicit CountingSink(llama::TraceSink* next) : next_(next) {}
  void OnMotion(const llama::MotionRecord& r) override {
    ++counts_[ToString(r.result.termination)];
    if (next_ != nullptr) next_->OnMotion(r);
  }
  const std::map<std::string, int>& counts() const { return counts_; }

 private:
  llama::TraceSink* next_;
  std::map<std::string, int> counts_{{"POSITION", 0}, {"FORCE", 0}, {"TIME", 0}};
};

json LocationJson(const std::string& message, const SourceLocation& where, const char* kind) {
  return json{{"message", message},
              {"file", where.file},
              {"line", where.line},
              {"col", where.col},
              {"kind", kind}};
}

int RunExec(const ExecOptions& opt) {
  const Scenario scenario = spatial::LoadClearScenario(opt.scenario);
  llama::ParameterTable params = llama::ParameterTable::FromRobot(scenario.robot);
  for (const std::string& p : opt.params) params.SetFromAssignment(p, SourceLocation{"--param"});
  const std::optional<RobotKind> kind = RobotKindFromString(opt.robot);
  if (!kind) {
    std::string names;
    for (const std::string& n : RobotKindNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(SourceLocation{"--robot"},
                     "unknown robot '" + opt.robot + "' (known: " + names + ")");
  }

  json out;
  llama::CheckResult checked = llama::ReadAndCheckFile(opt.program, scenario.robot, params);
  if (!checked.ok()) {
    for (const llama::Diagnostic& d : checked.errors) std::cerr << d.ToString() << "\n";
    if (opt.json) {
      json errors = json::array();
      for (const llama::Diagnostic& d : checked.errors) {
        errors.push_back(LocationJson(d.message, d.where, "check"));
      }
      out = {{"status", "error"},
             {"error", errors.front()},
             {"errors", errors},
             {"motions", 0},
             {"statements", 0}};
      std::cout << out.dump(2) << "\n";
    }
    return kExitBadInput;
  }

  std::unique_ptr<Robot> robot = MakeRobot(scenario, RobotOptions{*kind, opt.seed, !opt.no_noise});
  llama::JsonLinesTrace trace(scenario.robot);
  CountingSink sink(opt.trace.empty() ? nullptr : &trace);
  llama::RunOptions run_options;
  run_options.max_statements = opt.max_statements;
  const llama::RunResult result =
      llama::RunProgram(*checked.program, *robot, params, &sink, run_options);
  if (!opt.trace.empty()) WriteFileAtomically(opt.trace, trace.text());

  std::optional<GoalResult> goal;
  if (!scenario.goal.empty()) {
    if (const GroundTruth* gt = robot->ground_truth()) {
      goal = EvaluateGoals(scenario.goal, scenario.scene, gt->PartPoses());
    }
  }

  const bool finished = result.status == llama::RunResult::Status::kFinished;
  if (opt.json) {
    out["status"] = finished ? "finished" : "error";
    out["error"] =
        finished ? json() : LocationJson(result.message, result.where, ToString(result.status));
    out["motions"] = result.motions;
    out["statements"] = result.statements;
    out["terminations"] = sink.counts();
    out["robot"] = std::string(ToString(*kind));
    out["seed"] = opt.seed;
    out["final_axes"] = llama::AxesToJson(robot->ReadAxes(), scenario.robot);
    if (!scenario.goal.empty()) {
      out["goal_met"] = goal ? json(goal->met) : json();
      out["goal"] = goal ? goal->explanation : "the robot has no ground truth";
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{}: {} after {} motion{} ({} statement{}) on the {} robot, seed {}\n",
                             opt.program, finished ? "finished" : "stopped", result.motions,
                             result.motions == 1 ? "" : "s", result.statements,
                             result.statements == 1 ? "" : "s", ToString(*kind), opt.seed);
    if (goal) {
      std::cout << "goal " << (goal->met ? "met" : "not met") << ": " << goal->explanation << "\n";
    }
  }
  switch (result.status) {
    case llama::RunResult::Status::kFinished:
      return kExitOk;
    case llama::RunResult::Status::kRaised:
      std::cerr << result.where.ToString() << ": error: ERROR raised"
                << (result.message.empty() ? "" : ": " + result.message) << "\n";
      return kExitFailed;
    case llama::RunResult::Status::kFault:
      std::cerr << result.where.ToString() << ": error: " << result.message << "\n";
      return kExitBadInput;
  }
  return kExitFailed;
}

}  // namespace

void RegisterExec(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ExecOptions>();
  CLI::App* cmd = app.add_subcommand(
      "exec",
      "Check a LLAMA program and run it against the scenario's robot (docs/llama.md). Exit 0: "
      "the program finished; 1: it raised ERROR; 2: it could not be read or checked, or it "
      "faulted (each message located at FILE:LINE:COL).");
  cmd->add_option("PROGRAM", opt->program, "the LLAMA program (.llama)")->required();
  cmd->add_option("--scenario", opt->scenario, "scenario YAML file (scene, robot, goal)")
      ->required();
  cmd->add_option("--seed", opt->seed, "seed of every random draw of the robot (default 1)")
      ->check(SeedNumber());
  cmd->add_option("--trace", opt->trace,
                  "write the trace, one JSON object per motion (docs/llama.md), to FILE");
  cmd->add_option("--param", opt->params,
                  "set or add a parameter of the table: NAME=VALUE (a number, optionally with "
                  "mm, in, deg or rad); repeatable")
      ->allow_extra_args(false);
  cmd->add_option("--robot", opt->robot,
                  "robot implementation: simulated (Bullet, default) or kinematic (configuration-"
                  "space boxes, exact forces; fast)");
  cmd->add_flag("--no-noise", opt->no_noise,
                "no positioning error, placement uncertainty or sensor noise (simulated robot)");
  cmd->add_option("--max-statements", opt->max_statements,
                  "stop a run after this many evaluated forms (default 2e8)")
      ->check(WholeAtLeast(1));
  cmd->add_flag("--json", opt->json,
                "print a JSON summary: status, error, motions, terminations, final_axes and, when "
                "the scenario has a goal, goal_met on the true final poses");
  cmd->callback([run, opt] { *run = [opt] { return RunExec(*opt); }; });
}

}  // namespace lama::cli
