#pragma once
// Instantiating a peg-in-hole strategy (thesis V.3.1, V.4): the strategy called by a plan step
// (INSERT -> PEG-IN-HOLE -> DROP-INTO, MATE, PUSH-INTO) is expanded as macros, and each of its
// motions is simulated qualitatively in turn - each motion's starting range inherited from the
// previous one's end (V.3.1) - to fill in its distance, its force guard and its tests (V.3.2).
//
// How each kind of step is specialized (the step is recognized by its axis and its SUCH-THAT):
// - a rotation by a given amount (DROP-INTO's ROTATE): its contact history decides the guard
//   ("detect-contact" if anything may be touched, else "emergency-stop") and the tests;
// - a sideways motion with no amount whose goal is a relation between the two centers (SHIFT's
//   LEFT-OF): the legal range is that relation intersected with the next step's CONTACT (the mouth
//   must overlap the peg's face, V.4 (2)), shrunk by the uncertainty; the midpoint is chosen (V.4);
// - a motion along the fit with a CONTACT goal (LANDING): the distance goes past the last possible
//   desired contact (V.3.2, V.4); every contact gets its test; (T (ERROR)) if none happens;
// - MATE's edge scans, centering, side contact and turn back, and PUSH-INTO's push, from contact
//   histories from the predicted pose after the landing (their distances: the last possible
//   contact, as for the landing; PUSH ends where the held part meets something with FITS-IN true).

#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "engine/spatial/intersection.h"
#include "planner/feedback/error_policy.h"
#include "planner/feedback/insert_setup.h"
#include "planner/feedback/motion_plan.h"
#include "planner/feedback/strategy.h"

namespace lama::feedback {

struct OperationPlan {
  std::string plan_step;  // the plan step, as written
  SourceLocation plan_loc;
  std::string strategy;  // the strategy instantiated, e.g. INSERT
  InsertSetup setup;
  std::vector<PlannedMotion> motions;
  std::vector<std::string> prerequisites;  // each PRE-REQ and implicit FITS-IN, with its values
  spatial::IntersectionStats stats;
};

// Instantiates `strategy` (INSERT, PEG-IN-HOLE, DROP-INTO, ...) for the plan step's OBJ1 (the peg)
// and OBJ2 (the hole). A prerequisite that fails (the peg does not fit the hole, a CLEARANCE
// bound) or a step that cannot be achieved is an InfeasibleError naming it; when it throws, the
// explanations of the motions planned before the failure are appended to `explain_so_far` (if
// given), as "LABEL: why".
OperationPlan PlanPegInHole(const Scenario& scenario, const StrategyLibrary& library,
                            const AssemblyStep& step, const std::string& strategy,
                            const ErrorPolicy& policy,
                            std::vector<std::string>* explain_so_far = nullptr);

// Appends each motion's explanations to `out`, as "LABEL: why" (`lama compile --explain`).
void AppendExplanations(const std::vector<PlannedMotion>& motions, std::vector<std::string>* out);

}  // namespace lama::feedback
