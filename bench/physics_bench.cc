// Steps per second of the simulated Little Robot in the full piston scene
// (scenarios/rod_on_pin.yaml: the pin clamped in the vise, the rod in the hand, the piston on the
// table) at the step the 0.0005 in fit needs (engine/physics/world_settings.h). Each benchmark
// reports steps/s and the realtime factor (simulated s per CPU s) as counters; Google Benchmark
// measures CPU time, so the figures hold on one core whatever else the machine runs.
//
//   build/release/bench/physics_bench

#include <benchmark/benchmark.h>

#include <string>

#include "engine/model/loader.h"
#include "robots/simulated_little_robot.h"

namespace lama {
namespace {

const Scenario& RodOnPin() {
  static const Scenario s =
      LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml");
  return s;
}

SimulationOptions Exact() {
  SimulationOptions o;
  o.noise = false;
  return o;
}

ForceCondition Less(ForceChannel c, double threshold) {
  ForceCondition f;
  f.channel = c;
  f.op = ForceCondition::Op::kLess;
  f.threshold = threshold;
  return f;
}

void Report(benchmark::State& state, double steps, double sim_s) {
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}

// Everything at rest: the rod held over the pin, the piston standing on the table.
void BM_HoldFullScene(benchmark::State& state) {
  auto robot = MakeSimulatedLittleRobot(RodOnPin(), Exact());
  robot->Hold(0.05);
  double steps = 0;
  double sim = 0;
  for (auto _ : state) {
    const long s0 = robot->steps();
    const double t0 = robot->TimeSeconds();
    robot->Hold(0.1);
    steps += static_cast<double>(robot->steps() - s0);
    sim += robot->TimeSeconds() - t0;
  }
  Report(state, steps, sim);
}
BENCHMARK(BM_HoldFullScene)->Unit(benchmark::kMillisecond);

// The hand carrying the rod up and down in free space.
void BM_FreeMotion(benchmark::State& state) {
  auto robot = MakeSimulatedLittleRobot(RodOnPin(), Exact());
  double steps = 0;
  double sim = 0;
  double dz = 0.2;
  for (auto _ : state) {
    const long s0 = robot->steps();
    const double t0 = robot->TimeSeconds();
    MotionRequest m;
    m.goals.push_back({Axis::kZ, robot->ReadAxes()[static_cast<std::size_t>(Axis::kZ)] + dz});
    robot->Move(m);
    dz = -dz;
    steps += static_cast<double>(robot->steps() - s0);
    sim += robot->TimeSeconds() - t0;
  }
  Report(state, steps, sim);
}
BENCHMARK(BM_FreeMotion)->Unit(benchmark::kMillisecond);

// The tight fit: the rod's small end pushed over the pin (PUSH-INTO: x force-driven, y and z
// servoed to zero force, so the hole rides on the pin) until it meets the vise. The world is
// built outside the timing.
void BM_TightFitInsertion(benchmark::State& state) {
  double steps = 0;
  double sim = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto robot = MakeSimulatedLittleRobot(RodOnPin(), Exact());
    MotionRequest m;
    m.goals.push_back({Axis::kX, robot->ReadAxes()[static_cast<std::size_t>(Axis::kX)] - 0.45});
    m.servos = {{Axis::kY, 0.0}, {Axis::kZ, 0.0}};
    m.stop_when = Less(ForceChannel::kX, -2.0);
    state.ResumeTiming();
    const MotionResult r = robot->Move(m);
    steps += static_cast<double>(robot->steps());
    sim += r.end_time_s - r.start_time_s;
  }
  Report(state, steps, sim);
}
BENCHMARK(BM_TightFitInsertion)->Unit(benchmark::kMillisecond);

// Building the world: parts cut into pieces, Bullet shapes, bodies.
void BM_BuildWorld(benchmark::State& state) {
  for (auto _ : state) {
    auto robot = MakeSimulatedLittleRobot(RodOnPin(), Exact());
    benchmark::DoNotOptimize(robot.get());
  }
}
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lama

BENCHMARK_MAIN();
