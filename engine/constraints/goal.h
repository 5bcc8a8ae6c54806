#pragma once
// Evaluating constraints on actual poses: the assembly goal of a scenario ("the pin FITS-IN the
// piston's pin-hole and the rod's small-end hole") checked on the true final poses, apart from
// whether the program finished (issue #9's goal check, `lama exec --json`'s goal_met).
//
// Supported (thesis III.4-III.5): FITS-IN, PARTLY FITS-IN with an optional depth range, AND, OR,
// NOT. (The whole repertoire as ranges of positions is in range_solver.h.)
// FITS-IN of a cylinder in a cylinder-hole (III.4 (9)): the axes are parallel (either way) within
// `angle_tolerance`, the peg's axis lies within the radial clearance (hole radius - peg radius,
// plus `position_tolerance`) of the hole's, and the peg's radius is smaller than the hole's; and,
// along the axis, the shorter of the two lies entirely within the other (within
// `position_tolerance`). PARTLY: the same with an axial overlap of at least the depth (any overlap
// when none is given) and, when a second depth is given, at most that.

#include <string>
#include <vector>

#include "engine/geometry/rigid_transform.h"
#include "engine/model/scene_model.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama {

struct GoalTolerance {
  double angle = 0.02;                // rad
  double position_tolerance = 0.002;  // in
};

struct GoalResult {
  bool met = false;
  std::string explanation;  // why it holds or fails, with the measured figures
};

// `X_TP[i]` is the pose of scene part i. Throws InputError for constraints it cannot evaluate
// (an unsupported constraint, a FITS-IN between objects that are not a cylinder and a hole).
GoalResult EvaluateGoal(const sexpr::Node& constraint, const SceneModel& scene,
                        const std::vector<RigidTransform>& X_TP, const GoalTolerance& tol = {});

// Every goal of a scenario; met when all are.
GoalResult EvaluateGoals(const std::vector<sexpr::Node>& goals, const SceneModel& scene,
                         const std::vector<RigidTransform>& X_TP, const GoalTolerance& tol = {});

// The peg and the hole of a fit (scene part and component indices): the first cylinder and
// cylinder-hole of FITS-IN's two objects, as EvaluateGoal takes them.
struct GoalFit {
  int peg_part = -1;
  int peg_component = -1;
  int hole_part = -1;
  int hole_component = -1;
};

// Every FITS-IN of the goals (also inside PARTLY, AND, OR, NOT), in order; for changing a fit's
// clearance (lama montecarlo, issue #10). Throws InputError for references it cannot resolve.
std::vector<GoalFit> GoalFits(const std::vector<sexpr::Node>& goals, const SceneModel& scene);

}  // namespace lama
