#pragma once
// `lama compile`: a scenario's assembly plan (Fig 1.8) through the feedback planner into one LLAMA
// program (V.3.2) with its predictions (docs/predictions.md) and the error questions the thesis's
// system would have asked, answered by the error policy (docs/policy.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "planner/feedback/error_policy.h"
#include "planner/feedback/peg_in_hole_planner.h"
#include "planner/feedback/strategy.h"

namespace lama::feedback {

struct CompileResult {
  std::string program;               // LLAMA text
  nlohmann::json predictions;        // docs/predictions.md
  std::vector<std::string> explain;  // per motion, why each number was chosen
  std::vector<ErrorQuestion> questions;
  std::vector<OperationPlan> operations;
};

// Compiles the scenario's plan (or its description when it has no plan): GRASP, UNGRASP,
// PLACE-IN-VISE and REMOVE-FROM-VISE with their grasps and paths (issue #6), INSERT by the
// strategies.
// `scenario_name` is how the scenario is named in the program's comments and the predictions.
// When it throws, `explain_so_far` (if given) holds the explanations of the motions planned
// before the failure, the failing INSERT's own included (`lama compile --explain`).
CompileResult Compile(const Scenario& scenario, const StrategyLibrary& library,
                      const ErrorPolicy& policy, const std::string& scenario_name,
                      std::vector<std::string>* explain_so_far = nullptr);

// The LLAMA text of one planned motion (its comments, the motion, its COND); `line` is the
// program's line count so far and is advanced; the motion's first code line is stored in
// `motion_line`.
std::string GenerateMotion(const PlannedMotion& m, int* line, int* motion_line);

}  // namespace lama::feedback
