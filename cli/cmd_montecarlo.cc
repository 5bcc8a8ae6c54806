// lama montecarlo [SCENARIO] [--program FILE] [--study FILE] [--trials N] [--seed S] [--jobs J]
// [--out DIR] [--vary NAME=DIST ...] [--shard K/N] [--json]: Monte-Carlo error studies (issue #10),
// montecarlo/runner.h; docs/montecarlo.md.
//
// lama merge DIR... --out DIR: the shards of a run combined into the files a single run writes.
//
// Exit codes: 0 every trial of the shard is recorded (whatever their success); 1 a worker stopped
// (the finished trials are kept: rerun to resume); 2 bad input; 3 no plan or program exists for
// an arm (without --program the scenario's plan is compiled, as lama compile does).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/complete_plan.h"
#include "cli/data_files.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/validators.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "montecarlo/export.h"
#include "montecarlo/runner.h"
#include "planner/feedback/compiler.h"

namespace lama::cli {
namespace {

namespace mc = lama::montecarlo;

// The arms' program files; an arm without one runs the scenario's complete plan compiled by the
// feedback planner, as `lama compile` does, for each world the runner asks about (once when only
// the execution varies, per trial when the parts do).
class CompiledPlans : public mc::ProgramSource {
 public:
  mc::TrialProgram Program(const mc::Arm& arm, const Scenario& scenario,
                           const std::string& run_dir) override {
    if (!arm.program_path.empty()) {
      return mc::TrialProgram{arm.program_path, arm.predictions_path, ""};
    }
    const StrategyLibrary library = StrategyLibrary::LoadDirectory(
        FindBesideScenario(scenario.file, "strategies", LAMA_DATA_DIR, "the strategy library"));
    // Named by the arm and a hash of the program, in DIR/compiled/ and located relative to DIR:
    // the same program has the same name in every worker, run and shard, so a failing
    // statement's location (trials.csv) depends on neither --jobs, --out nor --shard.
    const std::filesystem::path dir = std::filesystem::path(run_dir) / mc::kCompiledDir;
    const CompletePlan plan =
        CompleteThePlan(scenario, scenario.file, "the plan of " + scenario.file);
    const feedback::CompileResult c =
        feedback::Compile(plan.scenario, library, feedback::ErrorPolicy{}, scenario.file);
    const std::string name = fmt::format("{}_{:016x}", arm.name.empty() ? "compiled" : arm.name,
                                         std::hash<std::string>{}(c.program));
    const std::string base = (dir / name).string();
    std::filesystem::create_directories(dir);
    WriteFileAtomically(base + ".plan.sexp", plan.text);
    WriteFileAtomically(base + ".llama", c.program);
    WriteFileAtomically(base + ".predictions.json", c.predictions.dump(2) + "\n");
    return mc::TrialProgram{base + ".llama", base + ".predictions.json",
                            (std::filesystem::path(mc::kCompiledDir) / (name + ".llama")).string()};
  }
  std::string Describe() const override {
    return "the arms' program files, else the plan compiled by lama compile";
  }
};

struct MonteCarloCliOptions {
  std::string scenario;
  std::string program;
  std::string predictions;
  std::string study;
  int trials = 100;
  std::uint64_t seed = 1;
  std::vector<std::string> vary;
  std::string shard;
  mc::RunOptions run;
  bool json = false;
  CLI::Option* trials_opt = nullptr;
  CLI::Option* seed_opt = nullptr;
};

mc::Study MakeStudy(const MonteCarloCliOptions& opt) {
  mc::Study s;
  if (!opt.study.empty()) {
    if (!opt.scenario.empty()) {
      throw InputError(SourceLocation{opt.scenario},
                       "give either SCENARIO or --study (the study names its scenario)");
    }
    s = mc::LoadStudy(opt.study);
  } else {
    if (opt.scenario.empty()) {
      throw InputError(SourceLocation{"lama montecarlo"}, "expected SCENARIO or --study FILE");
    }
    s.scenario_path = opt.scenario;
    s.scenario = std::make_shared<const Scenario>(spatial::LoadClearScenario(opt.scenario));
    s.name = s.scenario->name;
    s.trials = opt.trials;
  }
  if (s.arms.empty()) {
    s.arms.push_back(mc::Arm{
        opt.program.empty() ? "compiled" : std::filesystem::path(opt.program).stem().string(), "",
        ""});
  }
  for (mc::Arm& arm : s.arms) {
    if (arm.program_path.empty()) {
      arm.program_path = opt.program;
      arm.predictions_path = opt.predictions;
    }
  }
  if (opt.trials_opt->count() > 0) s.trials = opt.trials;
  if (opt.seed_opt->count() > 0) s.seed = opt.seed;
  if (s.trials < 1) throw InputError(SourceLocation{"--trials"}, "expected at least 1 trial");
  for (const std::string& v : opt.vary) mc::AddVary(&s, v);
  return s;
}

int RunMonteCarlo(MonteCarloCliOptions& opt) {
  CheckOutputDirectory("--out", opt.run.out_dir);
  const mc::Study study = MakeStudy(opt);
  if (!opt.shard.empty()) opt.run.shard = mc::ParseShard(opt.shard);
  if (opt.run.jobs < 0) throw InputError(SourceLocation{"--jobs"}, "expected a number >= 0");
  opt.run.progress = !opt.json;
  CompiledPlans programs;
  const mc::RunReport r = mc::RunStudy(study, programs, opt.run);
  if (opt.json) {
    std::cout << r.summary.dump(2) << "\n";
  } else {
    std::cout << mc::SummaryText(r.summary);
    std::cout << fmt::format(
        "{} trials run now ({} recorded before) with {} job{} in {:.1f} s; "
        "results in {}/\n",
        r.ran, r.already, r.jobs, r.jobs == 1 ? "" : "s", r.elapsed_s, opt.run.out_dir);
  }
  return kExitOk;
}

}  // namespace

void RegisterMonteCarlo(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<MonteCarloCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo",
      "Monte-Carlo error study: N seeded trials of `lama run` under sampled errors (--vary) or a "
      "study file's grid and arms, in parallel worker processes, recorded durably in DIR/"
      "trials.db (a killed run resumes when started again); writes DIR/trials.csv, summary.json "
      "(success rate with its Wilson 95% interval, failures by statement, contact precision and "
      "recall) and report.html. Exit 0: all trials recorded; 1: a worker stopped; 2: bad input; "
      "3: no program.");
  cmd->add_option("SCENARIO", opt->scenario, "scenario YAML file (or --study)");
  cmd->add_option("--program", opt->program,
                  "the LLAMA program of every trial (of the study's arms that name none); "
                  "default: the scenario's plan compiled as by lama compile");
  cmd->add_option("--predictions", opt->predictions, "predictions.json of the program");
  cmd->add_option("--study", opt->study, "a study file: grid and arms (docs/montecarlo.md)");
  opt->trials_opt =
      cmd->add_option("--trials", opt->trials, "trials (per arm and grid cell; default 100)");
  opt->seed_opt =
      cmd->add_option("--seed", opt->seed, "the run's seed (default 1)")->check(SeedNumber());
  cmd->add_option("--jobs", opt->run.jobs, "worker processes (default: every core)");
  cmd->add_option("--out", opt->run.out_dir, "output directory (default montecarlo_out)");
  cmd->add_option("--vary", opt->vary,
                  "NAME=DIST with DIST fixed(V), uniform(LO,HI) or normal(MEAN,SD); NAME one of " +
                      mc::KnownParameterNames() + "; repeatable");
  cmd->add_option("--shard", opt->shard,
                  "run only the trials with index mod N = K (0 <= K < N); combine with lama merge");
  cmd->add_flag("--json", opt->json, "print summary.json instead of the text summary");
  cmd->callback([run, opt] { *run = [opt] { return RunMonteCarlo(*opt); }; });
}

void RegisterMerge(CLI::App& app, Runner* run) {
  struct MergeOptions {
    std::vector<std::string> dirs;
    std::string out;
    bool json = false;
  };
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Combine the output directories of the shards of one lama montecarlo run (--shard K/N) "
      "into OUT/trials.db, trials.csv, summary.json and report.html, as a single run writes "
      "them. Exit 2 when the directories are of different runs or trials are missing.");
  cmd->add_option("DIR", opt->dirs, "the shards' output directories")->required();
  cmd->add_option("--out", opt->out, "where to write the merged run")->required();
  cmd->add_flag("--json", opt->json, "print summary.json instead of the text summary");
  cmd->callback([run, opt] {
    *run = [opt] {
      CheckOutputDirectory("--out", opt->out);
      const nlohmann::json summary = mc::MergeRuns(opt->dirs, opt->out);
      std::cout << (opt->json ? summary.dump(2) + "\n" : mc::SummaryText(summary));
      return kExitOk;
    };
  });
}

}  // namespace lama::cli
