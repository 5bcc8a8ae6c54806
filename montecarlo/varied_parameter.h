#pragma once
// What a Monte-Carlo study can vary (thesis V.2.1's sources of error, and the fit of I.1), and how
// a trial's values change the world it runs in.
//
//   accuracy        in    positioning accuracy of the x, y and z axes: each run's hidden error is
//                         drawn uniformly within +-accuracy per axis (robots/little_robot.yaml
//                         says 0.005, thesis I.1)
//   force-noise     N     standard deviation of the wrist's force noise
//   force-bias      N     bound of the wrist's per-run force bias
//   clearance       in    radial clearance of every FITS-IN of the goal: the hole's radius becomes
//                         the peg's plus this (geometry: a planner must re-plan for it)
//   friction        x     factor on every friction coefficient
//   grip            x     factor on the hand's grip force
//   placement       x     factor on every placement's declared uncertainty (the true initial poses
//                         are drawn within the scaled ranges)
//   offset.PART.X   in    the part's true initial pose moved along T's x (also .y, .z), beyond
//                         its declared uncertainty
//
// The program (and its planner) keeps the scenario's declared values: these change only the world
// the trial runs in, which is the point of an error study - the plan is made for the model, the
// run meets the world.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/model/scenario.h"
#include "montecarlo/distribution.h"
#include "robots/simulated_little_robot.h"

namespace lama::montecarlo {

struct ParameterSpec {
  std::string name;  // lower-case, as written in --vary
  std::string unit;  // "in", "N", "x" (a factor)
  Interval domain;
  bool geometry = false;  // changes the parts: the program must be planned for each trial
};

// The spec of `name` (case-insensitive), checked against the scenario (offset.PART needs the part,
// clearance a FITS-IN goal). Throws InputError at `where` for an unknown name.
ParameterSpec FindParameter(const std::string& name, const Scenario& scenario,
                            const SourceLocation& where);

// The names FindParameter knows, for messages and --help.
std::string KnownParameterNames();

// One value per varied parameter, in the study's order.
using ParameterValues = std::vector<std::pair<std::string, double>>;

// The world of one trial.
struct TrialWorld {
  std::shared_ptr<const Scenario> scenario;  // the base scenario, or a changed copy
  double friction_scale = 1.0;
  double grip_scale = 1.0;
  std::vector<PartOffsetFault> offsets;

  // Applies the simulation-side values (RunRequest::configure_simulation).
  void Configure(SimulationOptions* options) const;
};

// `base` changed by `values` (names as FindParameter accepted them). Shares `base` when nothing
// in the scenario itself changes.
TrialWorld MakeTrialWorld(const std::shared_ptr<const Scenario>& base,
                          const ParameterValues& values);

}  // namespace lama::montecarlo
