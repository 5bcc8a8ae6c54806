// Monte-Carlo throughput (issue #10: goal, a speed-up of at least 1.8 from one core to two): the
// same study run with one worker and with two, each into a fresh store, on a fixed workload - the
// whole piston assembly (scenarios/piston_assembly.yaml, Fig 1.8's plan compiled once by the
// feedback planner before the timing) with default noise, seed 1; or, with --rod-on-pin, the
// rod-on-pin force-feedback program (scenarios/programs/rod_on_pin_force.llama). Prints trials
// per second, per core, and the speed-up.
//
//   build/release/bench/montecarlo_bench [TRIALS] [--rod-on-pin]   (default 8 trials; 16)
//
// On a shared machine the speed-up is only as good as the second core is free.

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "engine/common/atomic_file.h"
#include "engine/model/loader.h"
#include "montecarlo/runner.h"
#include "planner/feedback/compiler.h"

namespace {

namespace mc = lama::montecarlo;

double Run(const mc::Study& study, int jobs) {
  mc::RunOptions options;
  options.jobs = jobs;
  options.progress = false;
  options.out_dir =
      (std::filesystem::temp_directory_path() / fmt::format("lama_mc_bench_{}", jobs)).string();
  std::filesystem::remove_all(options.out_dir);
  mc::GivenPrograms programs;
  const mc::RunReport r = mc::RunStudy(study, programs, options);
  const double rate = r.ran / r.elapsed_s;
  std::cout << fmt::format(
      "jobs {}: {} trials in {:.2f} s: {:.3f} trials/s, {:.3f} trials/s per core; success {}/{}\n",
      jobs, r.ran, r.elapsed_s, rate, rate / jobs, r.summary["successes"].get<int>(), r.ran);
  std::filesystem::remove_all(options.out_dir);
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = LAMA_SOURCE_DIR;
  bool rod_on_pin = false;
  int trials = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rod-on-pin") {
      rod_on_pin = true;
    } else {
      trials = std::max(2, std::atoi(argv[i]));
    }
  }
  mc::Study study;
  study.name = "montecarlo-bench";
  study.seed = 1;
  if (rod_on_pin) {
    study.scenario_path = root + "/scenarios/rod_on_pin.yaml";
    study.arms = {mc::Arm{"force", root + "/scenarios/programs/rod_on_pin_force.llama", ""}};
    study.trials = trials > 0 ? trials : 16;
  } else {
    study.scenario_path = root + "/scenarios/piston_assembly.yaml";
    const lama::Scenario scenario = lama::LoadScenario(study.scenario_path);
    const lama::StrategyLibrary library =
        lama::StrategyLibrary::LoadDirectory(root + "/scenarios/strategies");
    const lama::feedback::CompileResult c =
        lama::feedback::Compile(scenario, library, {}, study.scenario_path);
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "lama_mc_bench_piston";
    std::filesystem::create_directories(dir);
    const std::string program = (dir / "program.llama").string();
    const std::string predictions = (dir / "predictions.json").string();
    lama::WriteFileAtomically(program, c.program);
    lama::WriteFileAtomically(predictions, c.predictions.dump(2) + "\n");
    study.arms = {mc::Arm{"compiled", program, predictions}};
    study.trials = trials > 0 ? trials : 8;
  }
  study.scenario = std::make_shared<const lama::Scenario>(lama::LoadScenario(study.scenario_path));
  std::cout << fmt::format("{}: {} trials\n", study.scenario_path, study.trials);
  const double one = Run(study, 1);
  const double two = Run(study, 2);
  std::cout << fmt::format("speed-up 1 -> 2 cores: {:.2f}x (goal >= 1.8)\n", two / one);
  return 0;
}
