// Feedback planner speed (issue #7): compiling the rod-on-pin INSERT (one PEG-IN-HOLE: DROP-INTO,
// MATE, PUSH-INTO; 9 motions, each simulated from 5-7 poses of the uncertainty range) into LLAMA,
// the first half of the piston plan (Fig 1.8's steps 1-6: two GRASPs with their grasp sets,
// PLACE-IN-VISE, two UNGRASPs, the transfer and a partial INSERT; 37 motions), and the whole
// piston plan (Fig 1.8's thirteen steps, 80 motions), whose goal is under 2 s on one core.
// Run: build/release/bench/feedback_bench
//
//   BM_CompileRodOnPin     strategy library + scenario loaded once; Compile() per iteration
//   BM_LoadAndCompile      the whole `lama compile` work: loading the scenario and the library too
//   BM_CompilePistonOnPin  scenarios/piston_on_pin.yaml, Compile() per iteration
//   BM_CompilePistonPlan   scenarios/piston_assembly.yaml, Compile() per iteration

#include <benchmark/benchmark.h>

#include <string>

#include "engine/model/loader.h"
#include "planner/feedback/compiler.h"

namespace lama::feedback {
namespace {

const char* kScenario = LAMA_SOURCE_DIR "/scenarios/rod_on_pin.yaml";
const char* kLibrary = LAMA_SOURCE_DIR "/scenarios/strategies";

void BM_CompileRodOnPin(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kScenario);
  const StrategyLibrary library = StrategyLibrary::LoadDirectory(kLibrary);
  long long queries = 0, pairs = 0;
  for (auto _ : state) {
    CompileResult r = Compile(scenario, library, {}, "scenarios/rod_on_pin.yaml");
    queries = r.operations[0].stats.queries;
    pairs = r.operations[0].stats.pair_tests;
    benchmark::DoNotOptimize(r.program);
  }
  state.counters["intersections"] = static_cast<double>(queries);
  state.counters["pair_tests"] = static_cast<double>(pairs);
}
BENCHMARK(BM_CompileRodOnPin)->Unit(benchmark::kMillisecond);

void BM_LoadAndCompile(benchmark::State& state) {
  for (auto _ : state) {
    const Scenario scenario = LoadScenario(kScenario);
    const StrategyLibrary library = StrategyLibrary::LoadDirectory(kLibrary);
    CompileResult r = Compile(scenario, library, {}, "scenarios/rod_on_pin.yaml");
    benchmark::DoNotOptimize(r.program);
  }
}
BENCHMARK(BM_LoadAndCompile)->Unit(benchmark::kMillisecond);

// Compile() of the plan of `file` (relative to the source tree) per iteration.
void CompilePlan(benchmark::State& state, const char* file) {
  const Scenario scenario = LoadScenario(std::string(LAMA_SOURCE_DIR "/") + file);
  const StrategyLibrary library = StrategyLibrary::LoadDirectory(kLibrary);
  std::size_t motions = 0;
  for (auto _ : state) {
    CompileResult r = Compile(scenario, library, {}, file);
    motions = 0;
    for (const auto& op : r.predictions.at("operations")) motions += op.at("motions").size();
    benchmark::DoNotOptimize(r.program);
  }
  state.counters["motions"] = static_cast<double>(motions);
}
void BM_CompilePistonOnPin(benchmark::State& state) {
  CompilePlan(state, "scenarios/piston_on_pin.yaml");
}
BENCHMARK(BM_CompilePistonOnPin)->Unit(benchmark::kMillisecond);
void BM_CompilePistonPlan(benchmark::State& state) {
  CompilePlan(state, "scenarios/piston_assembly.yaml");
}
BENCHMARK(BM_CompilePistonPlan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lama::feedback

BENCHMARK_MAIN();
