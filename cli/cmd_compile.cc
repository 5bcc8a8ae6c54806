// lama compile SCENARIO -o PROGRAM.llama [--predictions FILE] [--policy FILE] [--strategies DIR]
// [--explain]: the feedback planner (thesis V.3): the scenario's assembly plan, through the
// strategy library and a qualitative simulation under uncertainty, into one LLAMA program with
// its predicted contacts (docs/predictions.md) and the error questions answered by the policy
// (docs/policy.md).

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/complete_plan.h"
#include "cli/data_files.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "llama_runtime/checker.h"
#include "planner/feedback/compiler.h"

namespace lama::cli {
namespace {

struct CompileOptions {
  std::string scenario;
  std::string output;
  std::string predictions;
  std::string policy;
  std::string strategies;
  bool explain = false;
};

// The strategy library: as given, else `strategies/` beside the scenario, else the source tree's.
std::string FindStrategies(const CompileOptions& opt) {
  if (!opt.strategies.empty()) return opt.strategies;
  return FindBesideScenario(opt.scenario, "strategies", LAMA_DATA_DIR,
                            "the strategy library; give it with --strategies DIR");
}

// The shipped strategies and the built-in error policy generate programs that pass the checker
// (tests/feedback); a program that does not comes from a user's strategy file or policy: an
// unknown parameter or function in a step's forms or in a policy's action. Each error is reported
// at the strategy step the generated line comes from (the ";; LABEL  (strategy step FILE:L:C)"
// comment above it), with the generated line; exit 2.
[[noreturn]] void ReportUncheckedProgram(const std::string& program,
                                         const llama::CheckResult& check,
                                         const std::string& policy) {
  std::vector<std::string> lines;
  {
    std::istringstream in(program);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const std::string marker = "(strategy step ";
  std::optional<InputError> first;
  for (const llama::Diagnostic& d : check.errors) {
    const int line = d.where.line;
    SourceLocation step;
    for (int i = std::min<int>(line, static_cast<int>(lines.size())) - 1; i >= 0; --i) {
      const std::string& l = lines[static_cast<std::size_t>(i)];
      const std::size_t at = l.rfind(marker);
      if (l.rfind(";;", 0) != 0 || at == std::string::npos) continue;
      // FILE:LINE:COL)
      const std::string where = l.substr(at + marker.size(), l.size() - at - marker.size() - 1);
      const std::size_t c2 = where.rfind(':');
      const std::size_t c1 = c2 == std::string::npos ? c2 : where.rfind(':', c2 - 1);
      if (c1 == std::string::npos) break;
      step.file = where.substr(0, c1);
      step.line = std::atoi(where.substr(c1 + 1, c2 - c1 - 1).c_str());
      step.col = std::atoi(where.substr(c2 + 1).c_str());
      break;
    }
    const std::string generated = line >= 1 && line <= static_cast<int>(lines.size())
                                      ? lines[static_cast<std::size_t>(line - 1)]
                                      : std::string();
    std::string message =
        "the program generated for this strategy step does not check: " + d.message +
        " (generated line " + std::to_string(line) + ":" + std::to_string(d.where.col) + ": " +
        generated + ")";
    if (!policy.empty()) message += "; the step's own forms, or an action of " + policy;
    InputError e(
        step.file.empty() ? SourceLocation{"the generated program", line, d.where.col} : step,
        message);
    if (!first) {
      first = e;
    } else {
      std::cerr << e.what() << "\n";
    }
  }
  if (!first) throw InternalError("the generated program does not pass the LLAMA checker");
  throw *first;
}

int RunCompile(const CompileOptions& opt) {
  const lama::StrategyLibrary library = lama::StrategyLibrary::LoadDirectory(FindStrategies(opt));
  const feedback::ErrorPolicy policy =
      opt.policy.empty() ? feedback::ErrorPolicy{} : feedback::LoadErrorPolicy(opt.policy);
  // With --explain, a compilation that fails still shows why the numbers up to the failure were
  // chosen (the failing INSERT's own motions included).
  const auto compile = [&](const Scenario& s) {
    std::vector<std::string> explained;
    try {
      return feedback::Compile(s, library, policy, opt.scenario,
                               opt.explain ? &explained : nullptr);
    } catch (const InfeasibleError&) {
      if (opt.explain) {
        std::cout << "why each number was chosen, up to the failure:\n";
        for (const std::string& e : explained) std::cout << "  " << e << "\n";
      }
      throw;
    }
  };
  // The scenario's plan, else the Assembly Planner's from its description (issue #8).
  Scenario scenario = spatial::LoadClearScenario(opt.scenario);
  try {
    // A planned step's location is a line of the plan `lama plan` prints.
    scenario = CompleteThePlan(scenario, opt.scenario,
                               "the plan of `lama plan --compilable " + opt.scenario + "`")
                   .scenario;
  } catch (const InfeasibleError&) {
    // No plan: when the description's own steps fail a strategy's prerequisite, the feedback
    // planner names it (FITS-IN, CLEARANCE); else the Assembly Planner's reason stands - also
    // when the description's steps are no plan the feedback planner could take at all (nothing
    // is held at the start: that is what the Assembly Planner was asked to arrange).
    if (!scenario.plan) {
      try {
        compile(scenario);
      } catch (const InputError&) {
      }
    }
    throw;
  }
  const feedback::CompileResult result = compile(scenario);
  // The generated program must pass the checker before it is written (issue #4).
  const llama::CheckResult check = llama::ReadAndCheck(
      result.program, opt.output, scenario.robot, llama::ParameterTable::FromRobot(scenario.robot));
  if (!check.ok()) ReportUncheckedProgram(result.program, check, opt.policy);
  // Both files or neither: each is written whole (atomically), and both directories are checked
  // before the first is written.
  for (const auto& [flag, path] :
       {std::pair<const char*, std::string>{"-o", opt.output},
        std::pair<const char*, std::string>{"--predictions", opt.predictions}}) {
    if (path.empty()) continue;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw InputError(SourceLocation{flag, 0, 0}, "cannot write " + path + ": its directory " +
                                                       dir.string() + " does not exist");
    }
  }
  WriteFileAtomically(opt.output, result.program);
  if (!opt.predictions.empty())
    WriteFileAtomically(opt.predictions, result.predictions.dump(2) + "\n");
  std::cout << fmt::format("compiled {} operation(s), {} motion(s) into {}\n",
                           result.predictions["operations"].size(),
                           result.predictions["operations"].size() == 0
                                                         ? 0
                                                         : [&] {
                                                             std::size_t n = 0;
                                                             for (const auto& o :
                                                                  result.predictions["operations"])
                                                               n += o["motions"].size();
                                                             return n;
                                                           }(),
                           opt.output);
  std::cout << fmt::format("error questions (V.3.2), decided by {}:\n",
                           policy.file.empty() ? "the built-in defaults" : policy.file);
  for (const feedback::ErrorQuestion& q : result.questions) {
    std::cout << fmt::format("  - {}\n    -> {}{} ({})\n", q.question,
                             feedback::ToString(q.decision),
                             q.action.empty() ? "" : ": " + q.action, q.rule);
  }
  if (opt.explain) {
    std::cout << "why each number was chosen:\n";
    for (const std::string& e : result.explain) std::cout << "  " << e << "\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterCompile(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<CompileOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compile",
      "Compile a scenario's assembly plan into a LLAMA program with the feedback planner "
      "(thesis V.3): strategies specialized by qualitative simulation under uncertainty, with "
      "predicted contacts and error tests. Exit 0 compiled, 2 bad input, 3 a prerequisite fails "
      "or a step is impossible.");
  cmd->add_option("scenario", opt->scenario, "scenario file (YAML)")->required();
  cmd->add_option("-o,--output", opt->output, "the LLAMA program to write")->required();
  cmd->add_option("--predictions", opt->predictions,
                  "write the predictions (JSON, docs/predictions.md)");
  cmd->add_option("--policy", opt->policy, "error policy file (YAML, docs/policy.md)");
  cmd->add_option("--strategies", opt->strategies,
                  "strategy library folder (default: strategies/ beside the scenario)");
  cmd->add_flag("--explain", opt->explain, "print why each number was chosen, per motion");
  cmd->callback([opt, run] { *run = [opt] { return RunCompile(*opt); }; });
}

}  // namespace lama::cli
