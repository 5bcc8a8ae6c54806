#pragma once
// The calibration experiments of `lama physics-check` (issue #3), shared by the CLI, the ctest
// tests and the benchmark: each drives the simulated Little Robot through the Robot interface and
// judges the outcome on ground truth.
//
// Every set-up is built from the rod-on-pin scenario (scenarios/rod_on_pin.yaml: the pin clamped in
// the vise, the rod held in the hand in front of the pin's tip, the piston on the table - the full
// piston scene of three parts, hand and vise), by moving the hand or adding a block. Expected
// figures (rim height, contact heights, full engagement, slip load) come from the geometry of the
// parts as placed, never typed in: change a part and they change with it.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "engine/physics/world_settings.h"

namespace lama {

struct CheckFigure {
  std::string name;  // json key: "depth_in", "force_n", ...
  double value = 0.0;
};

struct CheckResult {
  std::string name;  // tight_fit, rim_landing, table_touch, overforce, force_reading, noise, slip,
                     // determinism
  bool pass = false;
  std::string summary;  // one line: the deciding figures
  std::vector<CheckFigure> figures;
  std::vector<std::pair<std::string, std::string>> labels;  // e.g. termination
  double sim_s = 0.0;                                       // simulated time of the check
  double step_wall_s = 0.0;  // wall time spent stepping the physics (in Move and Hold)
  double step_cpu_s = 0.0;   // the same in this thread's CPU time (unaffected by other load)
  double wall_s = 0.0;       // wall time of the whole check, building the worlds included
};

struct PhysicsCheckOptions {
  std::uint64_t seed = 1;
  physics::WorldSettings world;  // to measure other settings than the defaults
};

CheckResult CheckTightFit(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckRimLanding(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckTableTouch(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckOverforce(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckForceReading(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckNoise(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckSlip(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);
CheckResult CheckDeterminism(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);

// All eight, in the order above.
std::vector<CheckResult> RunPhysicsChecks(const Scenario& rod_on_pin,
                                          const PhysicsCheckOptions& options);

// The realtime factor of the full piston scene at the step the fit needs, on a fixed piece of the
// rod-on-pin assembly (no noise): the rod carried up and back down in free space, moved four
// clearances aside and landed on the pin's rim by a guarded move, backed off and realigned, and
// pushed over the pin until it meets the vise (PUSH-INTO with y and z servoed to zero force).
// Simulated seconds per wall second (and per CPU second) spent stepping, per phase and in total.
struct RealtimePhase {
  std::string name;
  double sim_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  long steps = 0;
};
struct RealtimeMeasure {
  std::vector<RealtimePhase> phases;
  double sim_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  long steps = 0;
  double realtime_factor() const { return wall_s > 0 ? sim_s / wall_s : 0.0; }
  double realtime_factor_cpu() const { return cpu_s > 0 ? sim_s / cpu_s : 0.0; }
};
RealtimeMeasure MeasureRealtime(const Scenario& rod_on_pin, const PhysicsCheckOptions& options);

// Simulated seconds per wall second spent stepping, over the checks (all in the full piston
// scene: three parts, hand, vise). Building a world (about 20 ms) is left out: it happens once a
// run.
double RealtimeFactor(const std::vector<CheckResult>& results);

}  // namespace lama
