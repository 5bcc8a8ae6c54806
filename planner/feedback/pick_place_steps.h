#pragma once
// The plan-level operations around the insertions (thesis I.3, Fig 1.8, V.3.1): GRASP, UNGRASP,
// PLACE-IN-VISE and REMOVE-FROM-VISE, compiled from the state the previous steps leave.
//
// The compiler walks a plan step by step with a PlanState: the scene as the plan has left it so
// far (each part's nominal pose and its uncertainty, in the table, the vise or the hand), what the
// hand holds and with which grasp, what the vise clamps. Each step plans its motions from that
// state (grasps from the pick-and-place planner, planner/pickplace; transfers that rise above
// everything between, checked by swept-volume intersection) and updates it. An INSERT sees the
// state as a scene whose held part is placed in HAND and whose hand starts at the insertion's
// start pose (InsertStart), which a transfer reaches first.
//
// Motions are written in the table's frame (LOCAL-REF = T): MOVE X/Y/Z/R TO, guarded by the
// emergency stop (they should touch nothing: (COND ((CONTACT?) (ERROR)))), G and VG unguarded
// (they have no force channel) and checked afterwards by their readings.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "planner/feedback/error_policy.h"
#include "planner/feedback/motion_plan.h"
#include "planner/feedback/peg_in_hole_planner.h"

namespace lama::feedback {

// The grasp the hand holds a part with.
struct HeldGrasp {
  int part = -1;
  RigidTransform X_HP;               // nominal pose of the part in the hand
  PlacementUncertainty uncertainty;  // of that pose (V.2.1)
  std::string gset;                  // "LGSET[3] of PIN", for comments
  // Grasped as it hung tilted on a pin clamped in the vise (TiltOnClampedPin): it may be turned
  // this much in the fingers about their closing direction (rad), with why.
  double hang_tilt = 0.0;
  std::string hang_why;
  // Parts that go with it, fitted on it or into it (the pin in the piston, the rod on the pin,
  // once REMOVE-FROM-VISE lifts them out together), and their nominal poses in the hand.
  std::vector<std::pair<int, RigidTransform>> carried;
};

// An INSERT made: the moving part's feature on the fixed one's, free to turn about the fit's axis
// (a cylinder in a cylinder-hole), which is given in the fixed part's frame F.
struct Fit {
  int moving = -1;
  int fixed = -1;
  Eigen::Vector3d point_F = Eigen::Vector3d::Zero();  // a point of the axis
  Eigen::Vector3d axis_F = Eigen::Vector3d::UnitX();  // its direction (unit)
};

struct PlanState {
  SceneModel scene;  // placements as the plan leaves them; scene.hand is where the hand is
  HeldGrasp held;    // held.part < 0: the hand is empty
  int clamped = -1;  // the part the vise's jaws clamp, or -1
  // The INSERTs done: each fit's two parts stay together (one on the other).
  std::vector<Fit> fits;

  RigidTransform X_WH() const;
  // The hand is now at X_WH: the held part and the parts it carries go with it.
  void SetHand(const RigidTransform& X_WH, double opening);
  // The parts joined to `part` by the fits made so far, directly or through others, not itself.
  std::vector<int> Joined(int part) const;
  // The part's nominal pose in W.
  RigidTransform PartPose(int part) const;
};

// The parts resting on the table's top (T's xy plane) at the state's nominal poses: their lowest
// point within 1e-3 in of it. `held_too`: also the held part and what it carries (a part just
// grasped from the table, or lowered onto it).
std::vector<int> PartsOnTable(const PlanState& state, bool held_too);

// The parts resting on the table (PartsOnTable, not the hand's load) that their placement's
// uncertainty lets reach a fixture: a solid's bounding box grown by the position
// uncertainty (in xy; z by its z) and by the angle's sweep of its farthest corner about the part's
// origin meets the fixture's. The rod in its stand, 0.01 in clear of each block, placed within
// 0.01 in and 1 deg, may lean on either.
std::vector<int> PartsReachingFixtures(const PlanState& state);

// The parts of the hand's load (joined to the part it holds by the fits, neither held nor clamped)
// that turn freely on a fit and whose swing about the fit's axis, either way round, meets the
// hand before the rest of the load: hanging or toppling on their pin they may lean on the
// fingers (the rod standing on the pin in the piston's cavity).
std::vector<int> PartsSwingingOntoHand(const PlanState& state, const HandModel& hand);

// The state at the start of the plan: the part the scene places in HAND is held (with its
// placement as the grasp), the part it places in the VISE is clamped when the jaws are closed on
// it.
PlanState InitialPlanState(const Scenario& scenario);

// The scenario an INSERT is planned in: the state's scene, the held part placed in HAND.
Scenario ScenarioAt(const Scenario& scenario, const PlanState& state);

// What a pick-and-place step compiles to.
struct StepPlan {
  std::vector<PlannedMotion> motions;
  std::vector<std::string> notes;  // ";;; " lines for the program (why this grasp, this pose)
  nlohmann::json info;             // for the predictions file
};

// GRASP OBJ: [P] (`next` is the following plan step: a PLACE-IN-VISE's destination constrains
// the grasp, IV.1.3).
StepPlan PlanGraspStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                       const AssemblyStep* next, const ErrorPolicy& policy);
StepPlan PlanPlaceInViseStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                             const ErrorPolicy& policy);
StepPlan PlanUngraspStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                         const ErrorPolicy& policy);
StepPlan PlanRemoveFromViseStep(PlanState* state, const Scenario& scenario,
                                const AssemblyStep& step, const ErrorPolicy& policy);

// Before an INSERT: moves the hand from where it is to the insertion's start (the held feature
// on the fixed one's axis, its mouth `standoff` before the fixed one's free end) and records the
// hand there. A held part already at such a pose (a scene that starts there) needs no transfer.
StepPlan PlanInsertApproach(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                            const ErrorPolicy& policy);
// After an INSERT: the held part where the operation leaves it (nominally mated at the last
// motion's end), the hand there; the two parts fitted together.
void AfterInsert(PlanState* state, const OperationPlan& op);

// PUSH-INTO OBJ: [PEG] SUCH-THAT: (AND (FITS-IN [PEG] [HELD HOLE]) ...) with the held part
// carrying the peg partly in its hole (Fig 1.8's last operation, Fig 1.3 (d)): the jaws close,
// the peg's protruding end is brought before their front face, and the hand pushes it against
// the face until the held part's side meets the face too, which leaves the peg's end flush with
// the hole's mouth.
StepPlan PlanPushIntoStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                          const ErrorPolicy& policy);

// The MOVE motions of a transfer of the hand (and what it holds) from where it is to X_WH_goal:
// rise above everything between, turn, travel, descend. Each segment's swept volume is intersected
// with the world (the held part and `ignore_part` left out) and must meet nothing.
std::vector<PlannedMotion> Transfer(PlanState* state, const Scenario& scenario,
                                    const AssemblyStep& step, const RigidTransform& X_WH_goal,
                                    const std::string& label, const ErrorPolicy& policy,
                                    int ignore_part = -1);

}  // namespace lama::feedback
