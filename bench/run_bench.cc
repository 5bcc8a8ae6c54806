// Wall time of a whole `lama run` (issue #9: goal, simulated time / wall time >= 50) on a fixed
// workload: the rod-on-pin force-feedback example (scenarios/programs/rod_on_pin_force.llama)
// on the simulated Little Robot with default noise, seed 1, no frames - load, check, simulate,
// validate. The piston assembly's full run replaces this workload once `lama compile` (issue #7)
// produces its program. A second case adds the frames and the video at 640x480.
//
//   build/release/bench/run_bench

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "cli/run_pipeline.h"

namespace {

using lama::cli::RunOutcome;
using lama::cli::RunRequest;

RunRequest Request() {
  RunRequest r;
  r.scenario_path = std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml";
  r.program_path = std::string(LAMA_SOURCE_DIR) + "/scenarios/programs/rod_on_pin_force.llama";
  r.seed = 1;
  r.render.progress = false;
  return r;
}

void Report(benchmark::State& state, double sim_s, double wall_s, bool goal) {
  state.counters["sim_s"] = sim_s;
  state.counters["wall_s"] = wall_s;
  state.counters["sim_per_wall"] = wall_s > 0 ? sim_s / wall_s : 0;
  state.counters["goal_met"] = goal ? 1 : 0;
}

void BM_RodOnPinRun(benchmark::State& state) {
  const RunRequest req = Request();
  const std::string out = (std::filesystem::temp_directory_path() / "lama_run_bench").string();
  double sim = 0, wall = 0;
  bool goal = false;
  for (auto _ : state) {
    const RunOutcome o = lama::cli::ExecuteRun(req, out);
    sim += o.sim_time_s;
    wall += o.wall_time_s;
    goal = o.goal_met.value_or(false);
  }
  Report(state, sim / state.iterations(), wall / state.iterations(), goal);
}
BENCHMARK(BM_RodOnPinRun)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RodOnPinRunWithVideo(benchmark::State& state) {
  RunRequest req = Request();
  req.render.frames = true;
  req.render.video = true;
  const std::string out =
      (std::filesystem::temp_directory_path() / "lama_run_bench_video").string();
  double sim = 0, wall = 0;
  bool goal = false;
  for (auto _ : state) {
    std::filesystem::remove_all(out);
    const RunOutcome o = lama::cli::ExecuteRun(req, out);
    sim += o.sim_time_s;
    wall += o.wall_time_s;
    goal = o.goal_met.value_or(false);
    state.counters["frames"] = o.frames;
  }
  Report(state, sim / state.iterations(), wall / state.iterations(), goal);
}
BENCHMARK(BM_RodOnPinRunWithVideo)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
