// LLAMA interpreter speed (issue #4): statements per second on the kinematic robot, so that
// interpretation never dominates simulation (goal: at least 1e6 statements/s). A "statement" is
// an evaluated form - a call or a special form, motions included; constants and variables are
// free (RunResult::statements). Run: build/release/bench/llama_bench
//
//   BM_LispLoop         arithmetic, SETQ, COND and GO only
//   BM_MotionLoop       the same loop with one free-space motion per round (empty world)
//   BM_MotionLoopScene  ... against the rod-on-pin scene's boxes
//   BM_MotionLoopTraced ... writing the JSON-lines trace
//   BM_CheckExample     reading and checking scenarios/programs/rod_on_pin_force.llama

#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "engine/model/loader.h"
#include "llama_runtime/checker.h"
#include "llama_runtime/interpreter.h"
#include "llama_runtime/trace.h"
#include "robots/kinematic_robot.h"

namespace lama::llama {
namespace {

const Scenario& RodOnPin() {
  static const Scenario s = LoadScenario(LAMA_SOURCE_DIR "/scenarios/rod_on_pin.yaml");
  return s;
}

std::unique_ptr<Program> Compile(const std::string& text) {
  CheckResult r = ReadAndCheck(text, "bench.llama", RodOnPin().robot,
                               ParameterTable::FromRobot(RodOnPin().robot));
  if (!r.ok()) throw std::runtime_error(r.errors[0].ToString());
  return std::move(r.program);
}

// Rounds of: a counter, a little arithmetic, a test and a jump (6 statements per round, plus
// the motion's 2 when there is one).
std::string Loop(int rounds, bool motion) {
  std::ostringstream s;
  s << "(PROG (I D)\n"
       "  (SETQ I 0)\n"
       "  (SETQ D 0.001)\n"
       " LOOP\n";
  if (motion) s << "  (CHANGE Z BY D)\n  (SETQ D (- D))\n";
  s << "  (SETQ I (+ I 1))\n"
       "  (COND ((< I "
    << rounds << ") (GO LOOP))))\n";
  return s.str();
}

void Report(benchmark::State& state, long long statements, long long motions) {
  state.counters["statements/s"] =
      benchmark::Counter(static_cast<double>(statements), benchmark::Counter::kIsRate);
  if (motions > 0) {
    state.counters["motions/s"] =
        benchmark::Counter(static_cast<double>(motions), benchmark::Counter::kIsRate);
  }
}

void BM_LispLoop(benchmark::State& state) {
  auto program = Compile(Loop(100000, false));
  KinematicRobot robot(RodOnPin().robot, AxisValues{}, {}, KinematicOptions{});
  const ParameterTable params = ParameterTable::FromRobot(RodOnPin().robot);
  long long statements = 0;
  for (auto _ : state) {
    const RunResult r = RunProgram(*program, robot, params, nullptr);
    statements += r.statements;
  }
  Report(state, statements, 0);
}
BENCHMARK(BM_LispLoop)->Unit(benchmark::kMillisecond);

void MotionLoop(benchmark::State& state, bool scene, bool traced) {
  auto program = Compile(Loop(20000, true));
  const ParameterTable params = ParameterTable::FromRobot(RodOnPin().robot);
  long long statements = 0;
  long long motions = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<KinematicRobot> robot =
        scene
            ? MakeKinematicRobot(RodOnPin(), KinematicOptions{})
            : std::make_unique<KinematicRobot>(
                  RodOnPin().robot, MakeKinematicRobot(RodOnPin(), KinematicOptions{})->ReadAxes(),
                  std::vector<KinematicObstacle>{}, KinematicOptions{});
    JsonLinesTrace trace(RodOnPin().robot);
    state.ResumeTiming();
    const RunResult r = RunProgram(*program, *robot, params, traced ? &trace : nullptr);
    if (r.status != RunResult::Status::kFinished) state.SkipWithError(r.message.c_str());
    statements += r.statements;
    motions += r.motions;
  }
  Report(state, statements, motions);
}

void BM_MotionLoop(benchmark::State& state) { MotionLoop(state, false, false); }
void BM_MotionLoopScene(benchmark::State& state) { MotionLoop(state, true, false); }
void BM_MotionLoopTraced(benchmark::State& state) { MotionLoop(state, false, true); }
BENCHMARK(BM_MotionLoop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionLoopScene)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionLoopTraced)->Unit(benchmark::kMillisecond);

void BM_CheckExample(benchmark::State& state) {
  std::ifstream in(LAMA_SOURCE_DIR "/scenarios/programs/rod_on_pin_force.llama");
  std::stringstream text;
  text << in.rdbuf();
  const ParameterTable params = ParameterTable::FromRobot(RodOnPin().robot);
  for (auto _ : state) {
    CheckResult r = ReadAndCheck(text.str(), "example.llama", RodOnPin().robot, params);
    benchmark::DoNotOptimize(r.program.get());
  }
  state.counters["programs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CheckExample)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lama::llama

BENCHMARK_MAIN();
