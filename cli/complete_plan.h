#pragma once
// The complete assembly plan (Fig 1.8) that `lama compile` and `lama run` compile: the scenario's
// `plan:` when it gives one, else the Assembly Planner's from its description (lama plan).

#include <string>

#include "engine/model/scenario.h"

namespace lama::cli {

struct CompletePlan {
  std::string text;   // S-expressions in the style of Fig 1.8, with a comment saying where from
  Scenario scenario;  // the scenario with `plan` set to the complete plan
};

// `plan_file`: the name the planned steps' locations carry (the file the caller writes `text` to,
// or a description of it). Throws InfeasibleError when no plan exists (exit 3), InputError for a
// bad operator file.
CompletePlan CompleteThePlan(const Scenario& scenario, const std::string& scenario_path,
                             const std::string& plan_file);

}  // namespace lama::cli
