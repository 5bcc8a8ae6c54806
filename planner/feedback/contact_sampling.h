#pragma once
// Contact histories of single-axis motions under uncertainty (thesis V.2.1-V.2.2), as the feedback
// planner uses them: the hand and the part it holds move along (or turn about) one axis of the
// strategy's frame R; the world is everything else. The uncertainty of the held object relative to
// the fixed one is carried as a range (V.2.1): the motion is simulated from the nominal pose and
// from the extreme poses of the range across the motion (+-lateral, +-vertical, +-angle), and the
// uncertainty along the motion widens every contact's range by its bound. Over these poses each
// potential contact gets its earliest and latest axis position (V.2.2 (5)); a contact that
// happens from every pose is unavoidable, one whose range overlaps a contact with another object
// is ambiguous (V.2.2 (4)).
//
// Stage one is engine/spatial's TranslationContacts / RotationContacts (conservative: they ignore
// the holes of the moving solids). Where the moving solid has holes - a hole going onto a pin - the
// first touch is then found exactly by stepping the true INTERSECTION (holes subtracted) along the
// motion from the conservative earliest travel and bisecting, so a pin the hole swallows is no
// contact, and a pin's edge that dips into a tilted mouth lands where it really lands.

#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "engine/spatial/contacts.h"
#include "engine/spatial/world.h"
#include "planner/feedback/insert_setup.h"
#include "planner/feedback/motion_plan.h"

namespace lama::feedback {

struct SimWorld {
  const SceneModel* scene = nullptr;
  InsertSetup setup;
  spatial::SpatialWorld world;     // every solid but the hand and the held part
  spatial::SpatialObject moving0;  // the hand and the held part at the start, in W
  RigidTransform X_WP_held0;       // the held part at the start
  int hand_solids = 0;             // moving0's first solids are the hand's
  spatial::ScenePoses poses;       // nominal poses of the scene
  // The range the motions are simulated over: the setup's uncertainty at first; once a step has
  // put the held object on the fixed one (MATE), only what the fit leaves (V.2.1: constraints
  // reduce uncertainty).
  RelativeUncertainty sampling;
};

// The cylinders of the two mating components are modeled with `mating_sides`-gons (the
// clearance is far below an octagon's error); other parts keep their own.
SimWorld BuildSimWorld(const Scenario& scenario, const InsertSetup& setup, int mating_sides = 32);

// The moving object's pose relative to its start: X_offset moves moving0 (in W).
struct MovingPose {
  RigidTransform X_offset;
};

// Contacts of a translation along R's axis `axis_R` (0, 1, 2) by `distance` (signed, in) from
// `pose`, the axis reading being `start` there. Contacts beyond the motion are not reported.
std::vector<PredictedContact> TranslationHistory(const SimWorld& sim, const MovingPose& pose,
                                                 int axis_R, double distance, double start,
                                                 spatial::IntersectionStats* stats);

// Contacts of a turn about the hand's z axis by `angle` (rad, signed) from `pose`.
std::vector<PredictedContact> RotationHistory(const SimWorld& sim, const MovingPose& pose,
                                              double angle, double start,
                                              spatial::IntersectionStats* stats);

// The pose after a translation / turn of the moving object (nominal).
MovingPose Translated(const SimWorld& sim, const MovingPose& pose, int axis_R, double distance);
MovingPose Turned(const SimWorld& sim, const MovingPose& pose, double angle);

// Whether the held object, moved from `pose`, touches anything (holes subtracted).
bool Touches(const SimWorld& sim, const MovingPose& pose);

}  // namespace lama::feedback
