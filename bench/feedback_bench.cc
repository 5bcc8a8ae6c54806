// Feedback planner speed (issue #7): compiling the rod-on-pin INSERT (one PEG-IN-HOLE: DROP-INTO,
// MATE, PUSH-INTO; 9 motions, each simulated from 5-7 poses of the uncertainty range) into LLAMA.
// The goal is the piston plan of Fig 1.8 under 2 s on one core; until GRASP / vise steps
// compile (issue #6), this measures the one operation that does, with its intersection counts.
// Run: build/release/bench/feedback_bench
//
//   BM_CompileRodOnPin   strategy library + scenario loaded once; Compile() per iteration
//   BM_LoadAndCompile    the whole `lama compile` work: loading the scenario and the library too

#include <benchmark/benchmark.h>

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

}  // namespace
}  // namespace lama::feedback

BENCHMARK_MAIN();
