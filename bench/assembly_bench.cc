// Assembly planner speed (issue #8): planning the piston assembly of Fig 1.7 into Fig 1.8.
// Run: build/bench/assembly_bench (or build/release/bench/assembly_bench)
//
//   BM_PlanPiston      scenario and operator file loaded once; PlanAssembly() per iteration
//                      (grasp sets of the three parts at their start poses, then the search)
//   BM_LoadAndPlan     the whole `lama plan` work, loading included
//   BM_PlanPistonPhysics  as BM_PlanPiston with stability on the pin settled in Bullet (--physics)

#include <benchmark/benchmark.h>

#include "engine/model/loader.h"
#include "planner/assembly/planner.h"
#include "planner/assembly/stability.h"

namespace lama::assembly {
namespace {

const char* kScenario = LAMA_SOURCE_DIR "/scenarios/piston_assembly.yaml";
const char* kOperators = LAMA_SOURCE_DIR "/scenarios/operators/assembly_operators.lisp";

void BM_PlanPiston(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kScenario);
  const OperatorLibrary ops = LoadOperators(kOperators);
  int nodes = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    PlanResult r = PlanAssembly(scenario, ops);
    nodes = r.nodes;
    steps = r.steps.size();
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["search_nodes"] = nodes;
  state.counters["plan_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_PlanPiston)->Unit(benchmark::kMillisecond);

void BM_LoadAndPlan(benchmark::State& state) {
  for (auto _ : state) {
    const Scenario scenario = LoadScenario(kScenario);
    const OperatorLibrary ops = LoadOperators(kOperators);
    PlanResult r = PlanAssembly(scenario, ops);
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_LoadAndPlan)->Unit(benchmark::kMillisecond);

void BM_PlanPistonPhysics(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kScenario);
  const OperatorLibrary ops = LoadOperators(kOperators);
  PlanOptions options;
  options.settle = BulletSettle(scenario.scene);
  for (auto _ : state) {
    PlanResult r = PlanAssembly(scenario, ops, options);
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_PlanPistonPhysics)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace lama::assembly

BENCHMARK_MAIN();
