// Monte-Carlo throughput (issue #10: goal, a speed-up of at least 1.8 from one core to two): the
// same study run with one worker and with two, each into a fresh store, on a fixed workload - the
// rod-on-pin force-feedback program (scenarios/programs/rod_on_pin_force.llama) with default
// noise, seed 1. The piston assembly replaces this workload once `lama compile` (issue #7)
// produces its program. Prints trials per second, per core, and the speed-up.
//
//   build/release/bench/montecarlo_bench [TRIALS]      (default 16)
//
// On a shared machine the speed-up is only as good as the second core is free.

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "engine/model/loader.h"
#include "montecarlo/runner.h"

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
  mc::Study study;
  study.name = "montecarlo-bench";
  study.scenario_path = root + "/scenarios/rod_on_pin.yaml";
  study.scenario = std::make_shared<const lama::Scenario>(lama::LoadScenario(study.scenario_path));
  study.trials = argc > 1 ? std::max(2, std::atoi(argv[1])) : 16;
  study.seed = 1;
  study.arms = {mc::Arm{"force", root + "/scenarios/programs/rod_on_pin_force.llama", ""}};
  const double one = Run(study, 1);
  const double two = Run(study, 2);
  std::cout << fmt::format("speed-up 1 -> 2 cores: {:.2f}x (goal >= 1.8)\n", two / one);
  return 0;
}
