// Feedback planner speed (issue #7): compiling the rod-on-pin INSERT (one PEG-IN-HOLE: DROP-INTO,
// MATE, PUSH-INTO; 9 motions, each simulated from 5-7 poses of the uncertainty range) into LLAMA,
// and the first half of the piston plan (Fig 1.8's steps 1-6: two GRASPs with their grasp sets,
// PLACE-IN-VISE, two UNGRASPs, the transfer and a partial INSERT; 35 motions). The goal is
// the whole piston plan under 2 s on one core; it compiles up to its second INSERT (see
// docs/strategies.md), so the first half is what is measured.
// Run: build/release/bench/feedback_bench
//
//   BM_CompileRodOnPin     strategy library + scenario loaded once; Compile() per iteration
//   BM_LoadAndCompile      the whole `lama compile` work: loading the scenario and the library too
//   BM_CompilePistonOnPin  scenarios/piston_on_pin.yaml, Compile() per iteration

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

void BM_CompilePistonOnPin(benchmark::State& state) {
  const Scenario scenario = LoadScenario(LAMA_SOURCE_DIR "/scenarios/piston_on_pin.yaml");
  const StrategyLibrary library = StrategyLibrary::LoadDirectory(kLibrary);
  std::size_t motions = 0;
  for (auto _ : state) {
    CompileResult r = Compile(scenario, library, {}, "scenarios/piston_on_pin.yaml");
    motions = 0;
    for (const auto& op : r.predictions.at("operations")) motions += op.at("motions").size();
    benchmark::DoNotOptimize(r.program);
  }
  state.counters["motions"] = static_cast<double>(motions);
}
BENCHMARK(BM_CompilePistonOnPin)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lama::feedback

BENCHMARK_MAIN();
