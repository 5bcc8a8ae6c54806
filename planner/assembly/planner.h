#pragma once
// The Assembly Planner (thesis ch. VI, I.2.3 stage (1)): from an assembly description (Fig 1.7)
// to a complete assembly plan (Fig 1.8), as constraint satisfaction with bounded backtracking
// search (VI.3).
//
//   OperatorLibrary ops = LoadOperators("scenarios/operators/assembly_operators.lisp");
//   PlanResult r = PlanAssembly(scenario, ops);
//   if (r.feasible) std::cout << FormatPlan(r);   // S-expressions in the style of Fig 1.8
//
// The description's steps are taken in order. For each, the planner tries the operator's options
// (ops file: which part is held, which clamped) in turn and inserts the GRASP / UNGRASP /
// PLACE-IN-VISE / REMOVE-FROM-VISE steps that establish the option's prerequisites, checking every
// requirement the operator file lists against the scene: grasp feasibility (the pick-and-place
// planner's grasp sets at the part's start pose), what the vise can clamp (its opening, jaw depth
// and grip), the vise angle (-90, 0, +90 degrees) that lines the fit's axes up given that the hand
// turns only about the vertical, whether a released part stays put (a part free to turn on a pin
// hangs its center of mass below it, Fig 6.2), a path into a cavity from above (VI.2), clearance
// and tolerated uncertainty. When a later step finds no option it backtracks; the search is
// bounded by PlanOptions::max_nodes. Everything it tried is in PlanResult::tried.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "planner/assembly/operators.h"

namespace lama::assembly {

// Stability by physics (stability.h, Fig 6.2): how far (rad) a holed part let go on a clamped pin
// turns about it, the pin clamped at `vise_angle` and the part put on rolled by `roll` from the
// orientation the hand holds it in.
using SettleFn = std::function<double(int peg_part, int peg_comp, int hole_part, int hole_comp,
                                      double vise_angle, double roll)>;

struct PlanOptions {
  int max_nodes = 10000;  // operator applications tried before the search gives up
  // When set, SUPPORTED of a part free to turn on a horizontal pin is decided by settling it at
  // the part's declared angular uncertainty either way (at least 1 degree): it stays as placed if
  // it turns less than `settle_turn_limit`. Unset: the static test (center of mass below the pin).
  SettleFn settle;
  double settle_turn_limit = 0.5;  // rad
  // When set, CLAMPABLE also asks for what the feedback planner's PLACE-IN-VISE can clamp (a
  // part's longest solid cylinder, lying horizontal as held), so that the plan compiles: lama
  // compile and lama run plan so. Unset (lama plan): the thesis's vise, which also takes a part
  // standing upright at -90 deg and blocks (VI.2's first try, the piston in the vise).
  bool clamps_as_compiled = false;
};

// One step of the plan: an operator with its arguments as the thesis writes them.
struct PlanStep {
  std::string op;                                         // GRASP, INSERT, ...
  std::vector<std::pair<std::string, std::string>> args;  // ("OBJ", "[PISTON-PIN]"), ...
  std::string such_that;                                  // text of the SUCH-THAT, or ""
  std::string comment;                                    // e.g. "vise at 0 deg"
  std::string why;                                        // for --explain
  std::vector<int> parts;                                 // scene parts named by the args
  int description_step = -1;  // the description step this is (or prepares), 0-based
  bool from_description = false;
};

struct PlanResult {
  bool feasible = false;
  std::vector<PlanStep> steps;
  std::string reason;              // when infeasible: why (the failures of every option)
  std::vector<std::string> tried;  // the search, one line per option tried, indented by depth
  std::vector<std::string> facts;  // what the planner computed from the scene, per part
  int nodes = 0;                   // operator applications tried
  double vise_angle = 0.0;         // rad, of the last PLACE-IN-VISE
};

PlanResult PlanAssembly(const Scenario& scenario, const OperatorLibrary& ops,
                        const PlanOptions& options = {});

// The plan as S-expressions in the style of Fig 1.8 (one step per form, continuation lines
// aligned), readable back by ParseAssemblySteps.
std::string FormatPlan(const PlanResult& result);
// {"feasible": true, "plan": [{"op": "GRASP", "obj": "[PISTON-PIN]", "such_that": ...}, ...]}.
nlohmann::json PlanJson(const PlanResult& result);

}  // namespace lama::assembly
