#pragma once
// The pick-and-place planner's interface (thesis ch. IV): the header the feedback planner (#7) and
// the CLI call. Keep it stable.
//
//   GraspWorld w = MakeGraspWorld(scene, robot, poses, part);          // the scene without the
//   part std::vector<PrunedGset> at_start = GraspSets(w, X_WP_start);        // (a) list and prune
//   std::vector<PrunedGset> along = GraspSets(w, X_WP, d_W);            //     during a translation
//   std::vector<PrunedGset> all = GraspRangesOver(w, {{X_WP_start}, {X_WP_1, d_1}, ...});  // (b)
//   std::optional<GraspChoice> c = ChooseGrasp(all, w, X_WP_start);     // (c)
//   PathResult p = PlanPath(w.world, Carried(w, *c, X_WP_start), c->X_WH, X_WH_goal, {}); // (d)
//
// (a) GraspSets enumerates every gset of every positive component (gset.h) of the part placed at
//     X_WP and prunes each (prune.h) against the rest of the part and the scene: ranges of legal
//     finger-tip positions, whether the Little Robot can use it at all, and what blocked which
//     ranges. With a translation d_W, the ranges that stay legal over the whole motion (IV.2).
// (b) GraspRangesOver intersects, surface by surface, the ranges at the initial position, the
//     destination and every motion of an operation (IV.1.3 steps 1-3, IV.2, V.3.1).
// (c) ChooseGrasp picks one grasp (IV.6): the preference LGSET > PGSET[2] > PGSET[1] > PGSET[3],
//     then the legal area, then the distance from the grasp point to the part's center of gravity.
// (d) PlanPath (path.h) plans a collision-free path of the hand and what it holds between two hand
//     poses: rise above the obstacles (IV.7.2), recursively, and other directions when that fails.
//
// Every function is deterministic, takes plain values and returns plain values. Failures that the
// planner expects (no legal grasp, no path) are statuses, not exceptions.

#include <optional>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "engine/spatial/world.h"
#include "planner/pickplace/gset.h"
#include "planner/pickplace/path.h"
#include "planner/pickplace/prune.h"

namespace lama::pickplace {

// The scene with the part left out, and what is needed to put it back at any pose.
struct GraspWorld {
  const SceneModel* scene = nullptr;
  const RobotModel* robot = nullptr;
  int part = -1;                // scene part index
  spatial::SpatialWorld world;  // everything but the part
};
GraspWorld MakeGraspWorld(const SceneModel& scene, const RobotModel& robot,
                          const spatial::ScenePoses& poses, int part);

// (a) Every gset of the part at X_WP, pruned (held still, or translated by d_W).
std::vector<PrunedGset> GraspSets(const GraspWorld& w, const RigidTransform& X_WP,
                                  const Eigen::Vector3d& d_W = Eigen::Vector3d::Zero(),
                                  const PruneOptions& options = {});

// One situation of the part during an operation: at rest at X_WP, or translated from X_WP by d_W.
struct PartMotion {
  RigidTransform X_WP;
  Eigen::Vector3d d_W = Eigen::Vector3d::Zero();
};
// (b) The gsets of the first situation with, for each, the legal ranges intersected over every
// situation (a surface missing or inaccessible in any situation has no legal range). Blockers are
// gathered from all situations.
std::vector<PrunedGset> GraspRangesOver(const GraspWorld& w, const std::vector<PartMotion>& over,
                                        const PruneOptions& options = {});
// The same for gsets already computed per situation (each list from GraspSets).
std::vector<PrunedGset> IntersectGraspRanges(
    const std::vector<std::vector<PrunedGset>>& per_situation);

struct GraspChoice {
  int index = -1;  // into the list it was chosen from
  PrunedGset gset;
  Eigen::Vector2d u;            // the finger-tip coordinates chosen
  RigidTransform X_WH;          // the hand's pose at the part's pose given to ChooseGrasp
  RigidTransform X_PH;          // the grasp: the hand in the part's frame
  double opening = 0.0;         // the finger pads' distance (in)
  double area = 0.0;            // of the legal range
  double box_area = 0.0;        // of its largest box, where the grasp point is
  double distance_to_cg = 0.0;  // from the grasp point to the part's center of gravity (in)
  std::string why;              // the ranking, for the user
};
// (c) The best grasp among the accessible gsets with legal ranges, or nothing: by the preference
// of IV.6, then by the area of the largest legal box (the room for errors in positioning where
// the fingers go: an obstacle that cuts the range into strips leaves little), then by the whole
// legal area, then nearest the center of gravity. The grasp point is the point of the largest
// legal box nearest the center of gravity, kept a quarter of the box's size from its edges
// (errors in positioning, IV.6 (2)).
std::optional<GraspChoice> ChooseGrasp(const std::vector<PrunedGset>& gsets, const GraspWorld& w,
                                       const RigidTransform& X_WP);

// The hand holding the part with grasp `c`, at the hand pose X_WH (one object: hand + part).
spatial::SpatialObject Carried(const GraspWorld& w, const GraspChoice& c,
                               const RigidTransform& X_WH);

}  // namespace lama::pickplace
