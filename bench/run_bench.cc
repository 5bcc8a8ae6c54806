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
// Each prints sim_s, wall_s, sim_per_wall (the realtime factor) and goal_met; and where the wall
// time went: step_wall_s in the physics world's steps (Bullet and the world's own bookkeeping;
// the rest is the simulated robot, the runtime and the validation), of it busy_wall_s in the
// busy_steps that ended with more than 40 manifolds (parts sliding in each other's holes), and
// us_per_other_step for the rest of the steps.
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

// Runs `req` into `out` once per iteration (from an empty directory) and reports the means.
void TimeRuns(benchmark::State& state, const RunRequest& req, const fs::path& out) {
  double sim = 0, wall = 0, step_wall = 0, busy_wall = 0;
  long steps = 0, busy = 0;
  bool goal = false;
  for (auto _ : state) {
    fs::remove_all(out);
    const RunOutcome o = lama::cli::ExecuteRun(req, out.string());
    sim += o.sim_time_s;
    wall += o.wall_time_s;
    step_wall += o.step_wall_s;
    busy_wall += o.busy_wall_s;
    steps += o.steps;
    busy += o.busy_steps;
    goal = o.goal_met.value_or(false);
    if (req.render.frames) state.counters["frames"] = o.frames;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sim_s"] = sim / n;
  state.counters["wall_s"] = wall / n;
  state.counters["sim_per_wall"] = wall > 0 ? sim / wall : 0;
  state.counters["goal_met"] = goal ? 1 : 0;
  state.counters["step_wall_s"] = step_wall / n;
  state.counters["busy_steps"] = static_cast<double>(busy) / n;
  state.counters["busy_wall_s"] = busy_wall / n;
  state.counters["us_per_other_step"] =
      steps > busy ? 1e6 * (step_wall - busy_wall) / static_cast<double>(steps - busy) : 0.0;
}

RunRequest WithVideo(RunRequest r) {
  r.render.frames = true;
  r.render.video = true;
  return r;
}

void BM_RodOnPinRun(benchmark::State& state) {
  TimeRuns(state, Request(), fs::temp_directory_path() / "lama_run_bench");
}
BENCHMARK(BM_RodOnPinRun)->Unit(benchmark::kMillisecond)->MinTime(2.0);

fs::path PistonDir() { return fs::temp_directory_path() / "lama_run_bench_piston"; }

void BM_PistonRun(benchmark::State& state) {
  TimeRuns(state, PistonRequest(PistonDir() / "compiled"), PistonDir() / "out");
}
BENCHMARK(BM_PistonRun)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_PistonRunWithVideo(benchmark::State& state) {
  TimeRuns(state, WithVideo(PistonRequest(PistonDir() / "compiled")), PistonDir() / "out");
}
BENCHMARK(BM_PistonRunWithVideo)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_RodOnPinRunWithVideo(benchmark::State& state) {
  TimeRuns(state, WithVideo(Request()), fs::temp_directory_path() / "lama_run_bench_video");
}
BENCHMARK(BM_RodOnPinRunWithVideo)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
