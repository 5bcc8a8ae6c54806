// Wall time of a whole `lama run` (issue #9: goal, simulated time / wall time >= 50) on fixed
// workloads, each on the simulated Little Robot with default noise, seed 1 - load, check,
// simulate, validate, write the results:
//
//   BM_PistonRun           the whole piston assembly (scenarios/piston_assembly.yaml: Fig 1.8's
//                          plan, compiled once by the feedback planner before the timing)
//   BM_PistonRunWithVideo  the same with the frames and the video at 640x480
//   BM_RodOnPinRun         the rod-on-pin force-feedback example
//                          (scenarios/programs/rod_on_pin_force.llama)
//
// Each prints sim_s, wall_s, sim_per_wall (the realtime factor) and goal_met.
//
//   build/release/bench/run_bench
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "cli/run_pipeline.h"
#include "engine/common/atomic_file.h"
#include "engine/model/loader.h"
#include "planner/feedback/compiler.h"

namespace {

using lama::cli::RunOutcome;
using lama::cli::RunRequest;

namespace fs = std::filesystem;

RunRequest Request() {
  RunRequest r;
  r.scenario_path = std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml";
  r.program_path = std::string(LAMA_SOURCE_DIR) + "/scenarios/programs/rod_on_pin_force.llama";
  r.seed = 1;
  r.render.progress = false;
  return r;
}

// The piston scenario's plan (its `plan:`, Fig 1.8) compiled as `lama run` compiles it, into
// program.llama and predictions.json under `dir`.
RunRequest PistonRequest(const fs::path& dir) {
  RunRequest r;
  r.scenario_path = std::string(LAMA_SOURCE_DIR) + "/scenarios/piston_assembly.yaml";
  const lama::Scenario scenario = lama::LoadScenario(r.scenario_path);
  const lama::StrategyLibrary library =
      lama::StrategyLibrary::LoadDirectory(std::string(LAMA_SOURCE_DIR) + "/scenarios/strategies");
  const lama::feedback::CompileResult c =
      lama::feedback::Compile(scenario, library, {}, r.scenario_path);
  fs::create_directories(dir);
  r.program_path = (dir / "program.llama").string();
  r.predictions_path = (dir / "predictions.json").string();
  lama::WriteFileAtomically(r.program_path, c.program);
  lama::WriteFileAtomically(r.predictions_path, c.predictions.dump(2) + "\n");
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

void RunPiston(benchmark::State& state, bool video) {
  const fs::path dir = fs::temp_directory_path() / "lama_run_bench_piston";
  RunRequest req = PistonRequest(dir / "compiled");
  req.render.frames = video;
  req.render.video = video;
  const std::string out = (dir / "out").string();
  double sim = 0, wall = 0;
  bool goal = false;
  for (auto _ : state) {
    fs::remove_all(out);
    const RunOutcome o = lama::cli::ExecuteRun(req, out);
    sim += o.sim_time_s;
    wall += o.wall_time_s;
    goal = o.goal_met.value_or(false);
    state.counters["frames"] = o.frames;
  }
  Report(state, sim / state.iterations(), wall / state.iterations(), goal);
}
void BM_PistonRun(benchmark::State& state) { RunPiston(state, false); }
BENCHMARK(BM_PistonRun)->Unit(benchmark::kMillisecond)->Iterations(2);
void BM_PistonRunWithVideo(benchmark::State& state) { RunPiston(state, true); }
BENCHMARK(BM_PistonRunWithVideo)->Unit(benchmark::kMillisecond)->Iterations(1);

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
