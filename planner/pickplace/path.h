#pragma once
// Collision-free paths of the hand and what it holds (thesis IV.1.2, IV.7): the volume swept by a
// straight translation is intersected with the world (IV.7.1.1; here the exact swept volume of
// every convex solid, swept_volume.h); when it meets something, a cuboid enclosing the objects met
// is found and the path rises above it: two via points over the start and over the destination,
// high enough for the held object's bottom to clear the cuboid by the clearance, and the same
// computation applied recursively to the three new segments (IV.7.2).
//
// Beyond the thesis (VII.2 item 6): when rising cannot clear (the obstacle is above, or the height
// is out of the z travel), the planner tries other directions: first, when the caller gives one,
// a retreat along an insertion axis far enough to clear the obstacles; then lateral detours in
// +-x and +-y around the cuboid. When nothing works within the depth and work limits, the result
// is a no-path status (never a colliding path).
//
// Every returned segment's swept volume has been intersected with the world and meets nothing
// (touching is allowed: the part leaves the table it rests on).

#include <optional>
#include <string>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/spatial/intersection.h"

namespace lama::pickplace {

enum class PathStatus { kOk, kNoPath, kStartInCollision, kGoalInCollision, kUnsupported };
std::string_view ToString(PathStatus status);  // "ok", "no-path", "start-in-collision", ...

struct PathOptions {
  double clearance = 0.05;       // in: height margin over obstacles when rising, and around detours
  int max_depth = 5;             // recursion levels of the avoidance strategies
  long long max_queries = 4000;  // INTERSECTION operations before giving up
  std::optional<Eigen::Vector3d> retreat_W;  // an insertion axis to back out along first
  spatial::IntersectOptions intersect;       // objects to leave out (the held part's old place)
  const RobotModel* robot = nullptr;         // axis travel of the hand (x, y, z); none: unlimited
  double clearance_cap = 1.0;                // in: clearances are measured up to this
};

struct PathSegment {
  Eigen::Vector3d from_W, to_W;  // the hand's origin
  // in: the largest growth of the world's solids (to the cap) the swept volume still misses - a
  // lower bound of its distance to the nearest obstacle (grown solids close over holes' mouths).
  double clearance = 0.0;
  std::string nearest;  // that obstacle's object (empty beyond the cap)
};

struct PathResult {
  PathStatus status = PathStatus::kNoPath;
  std::string message;
  std::vector<Eigen::Vector3d> via_W;  // hand origins from start to goal (the hand keeps R_WH)
  std::vector<PathSegment> segments;
  std::vector<std::string> strategies;  // "direct", "rise-above", "retreat", "lateral-detour"
  std::vector<std::string> avoided;     // objects the path was bent around
  double clearance = 0.0;               // the smallest segment clearance
  spatial::IntersectionStats stats;
};

// `carried_W` is the hand and its load at X_WH_from; the path moves it to X_WH_to, which must have
// the same orientation (turn the hand before or after; otherwise kUnsupported).
PathResult PlanPath(const spatial::SpatialWorld& world, const spatial::SpatialObject& carried_W,
                    const RigidTransform& X_WH_from, const RigidTransform& X_WH_to,
                    const PathOptions& options = {});

// Whether the object translated by d_W meets the world (its exact swept volume), counting stats.
bool SweepCollides(const spatial::SpatialWorld& world, const spatial::SpatialObject& object_W,
                   const Eigen::Vector3d& d_W, const spatial::IntersectOptions& options,
                   spatial::IntersectionStats* stats, std::vector<int>* objects_met = nullptr);

}  // namespace lama::pickplace
