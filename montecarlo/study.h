#pragma once
// A Monte-Carlo study (docs/montecarlo.md): a scenario, the values to vary, an optional grid of
// fixed values and one or more arms (programs), each run for `trials` replicates per grid cell.
//
//   trial index = (cell * arms + arm) * trials + replicate
//   trial seed  = TrialSeed(seed, replicate)
//
// Every arm and every cell uses the same seeds for the same replicate (common random numbers): the
// arms of a study meet the same errors, so their difference is the programs', not the draws'.
//
// From the command line (`lama montecarlo SCENARIO --program FILE --vary ...`) a study has one
// arm and one cell; `--study FILE` reads the YAML format below, which the options then override.
//
//   lama: study
//   name: force-vs-position
//   scenario: ../rod_on_pin.yaml       # relative to the study file
//   seed: 1
//   trials: 50                         # per arm and grid cell
//   vary: {force-noise: normal(0.02, 0.005)}
//   grid: {clearance: [0.0005, 0.001], accuracy: [0.005]}
//   arms:
//     - {name: force}                  # no program: the plan compiled per world (lama compile)
//     - {name: position, program: ../programs/rod_on_pin_position.llama}

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "montecarlo/distribution.h"
#include "montecarlo/varied_parameter.h"

namespace lama::montecarlo {

struct VariedParameter {
  ParameterSpec spec;
  Distribution distribution;
  SourceLocation loc;
};

struct GridAxis {
  ParameterSpec spec;
  std::vector<double> values;
  SourceLocation loc;
};

struct Arm {
  std::string name;
  std::string program_path;      // a LLAMA program; empty: compile the scenario (issue #7)
  std::string predictions_path;  // optional
};

struct Study {
  std::string name;
  std::string file;  // the study file, or "" from the command line
  std::string scenario_path;
  std::shared_ptr<const Scenario> scenario;
  std::uint64_t seed = 1;
  int trials = 100;  // per arm and cell
  std::vector<VariedParameter> vary;
  std::vector<GridAxis> grid;
  std::vector<Arm> arms;

  int cells() const;
  std::int64_t total_trials() const;
  // Whether some trial changes the parts (the program must then be planned per trial).
  bool varies_geometry() const;
  // Column names of the varied values, grid first.
  std::vector<std::string> parameter_names() const;
};

// One trial of a study: which arm, which cell, which replicate, its seed and its values.
struct TrialSpec {
  std::int64_t index = 0;
  int arm = 0;
  int cell = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  ParameterValues values;  // study.parameter_names() order
};

TrialSpec MakeTrial(const Study& study, std::int64_t index);

// Reads a study file (loading its scenario). Throws InputError located in the file.
Study LoadStudy(const std::string& path);

// "--vary NAME=DIST" added to `study` (replacing a distribution of the same name).
void AddVary(Study* study, const std::string& assignment);

// The study as JSON, for the trial store's check that a resumed run (or a shard being merged) is
// the same run: everything that decides the trials' results, with the files' contents hashed.
std::string Fingerprint(const Study& study);

}  // namespace lama::montecarlo
