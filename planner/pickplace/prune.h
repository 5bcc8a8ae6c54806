#pragma once
// Pruning grasp sets (thesis IV.4): which finger-tip positions of a gset the hand can reach
// without its fingers or wrist sharing volume with the rest of the part or the environment, within
// the manipulator's reach.
//
// For each gset three volumes are swept over its range (the two fingers and the wrist of the
// disembodied hand, Fig 4.7) and intersected with the world (one INTERSECTION operation). Each
// intersection volume, expressed in the gset's frame, removes the finger-tip positions at which
// the finger or the wrist would overlap it:
// - LGSETs (IV.4.1): an obstacle box [x0, x1] x [y0, y1] removes the tips within a finger's width
//   (FY/2) of its sides and below its top - exactly, those whose finger [y, y + FZ] overlaps it;
//   for the wrist, those within WY/2 whose wrist [y + FZ, y + FZ + WZ] overlaps it.
// - PGSET[1] (IV.4.2): obstacles as (r, theta, z) sections about the axis. A finger at angle phi is
//   blocked where the section's angles, grown by the finger's half-width seen from the section's
//   inner radius, meet phi or phi + pi, below the section's top. The wrist: an obstacle within the
//   circle of diameter min(WX, WY) forces the wrist above it (raising it); one outside only blocks
//   the orientations at which the wrist's rectangle reaches it (rotating the wrist,
//   Figs 4.10-4.12): the rectangle's outer edges, at the section's inner radius, decide.
// - PGSET[2] and PGSET[3] (IV.4.3-IV.4.4) need a hand that turns about a horizontal axis: on the
//   Little Robot they are not accessible and are not pruned (IV.5); lying cylinders get the
//   LGSET[2] and LGSET[3] that replace them.
// Accessibility (IV.5): an LGSET only when its y axis is the manipulator's z (up), PGSET[1] only
// when its z axis is up; and the hand must open wide enough.
//
// Motions (IV.2): with a translation d, the hand volumes are swept along d as well, and each
// obstacle is grown by -d before the rules apply: the tips that stay clear during the whole motion.

#include <string>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/spatial/intersection.h"
#include "planner/pickplace/gset.h"

namespace lama::pickplace {

// What removed part of a gset.
struct Blocker {
  std::string object;      // world object: a part's name, TABLE, VISE-JAW+, ...
  std::string solid;       // its solid ("PISTON-ROD SHAFT-END-CYL"), or "reach" for axis travel
  std::string hand_piece;  // "fingers", "wrist", or "reach"
  spatial::Box2 removed;   // the finger-tip positions it removed (within the gset's range)
};

enum class GsetStatus { kClear, kPartlyBlocked, kBlocked, kInaccessible };
std::string_view ToString(
    GsetStatus status);  // "clear", "partly-blocked", "blocked", "inaccessible"

struct PrunedGset {
  Gset gset;                // its range is the full, unpruned range
  bool accessible = false;  // the manipulator can hold it this way at all (IV.5)
  std::string reason;       // why not, when not accessible
  spatial::BoxSet2 legal;   // the remaining legal finger-tip positions
  std::vector<Blocker> blocked_by;
  spatial::IntersectionStats stats;

  GsetStatus status() const;
  double LegalArea() const { return legal.Volume(); }
};

struct PruneOptions {
  // Apply IV.4.1's rule to the wrist literally, as to the fingers: remove every tip position below
  // the top of an obstacle the wrist's volume meets (within WY/2 of its sides). The default removes
  // only the tips at which the wrist, FZ above them, overlaps the obstacle.
  bool thesis_wrist_rule = false;
};

struct PruneContext {
  const spatial::SpatialWorld* world = nullptr;  // must contain the part (its other components)
  int part_object = -1;                          // the part's object in `world`
  const RobotModel* robot = nullptr;             // hand dimensions, axis travel
  double level_tolerance = 1e-6;  // 1 - cos of the angle allowed between a principal axis and up
  PruneOptions options;
};

// Prunes `g` of the part at X_WP (held still, or moved by d_W over the motion).
PrunedGset Prune(const Gset& g, const RigidTransform& X_WP, const PruneContext& ctx,
                 const Eigen::Vector3d& d_W = Eigen::Vector3d::Zero());

}  // namespace lama::pickplace
