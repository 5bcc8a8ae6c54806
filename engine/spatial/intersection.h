#pragma once
// INTERSECTION (thesis IV.1, Fig 4.2, A2.3): a complex object at a pose (or a swept or interaction
// volume) against the world. For every pair of a solid of the object and a solid of the world
// that share volume, the result is the intersection volume: its exact convex pieces (polyhedral
// clipping; holes of either object subtracted as negative volumes) and their bounding box aligned
// with a requested frame G ("a list of the min-max xyz values", IV.1; for a grasp set, its own
// frame, IV.4; for a motion, the path frame, V.2.2).
//
// Exact where the thesis approximated:
// - the pieces are the exact intersection of the polyhedral models, not a space-filling
//   approximation (A2.3), and a solid meets a solid in one convex volume minus its holes' pieces;
// - a cylinder inside a coaxial cylinder-hole is treated with the true circles: when the cylinder
//   fits within the hole's radius over the hole's length (tilted or not), the part of it within
//   the hole's length is inside the hole and meets nothing of the host; prisms of the pin and the
//   hole turned about their common axis would otherwise overlap at the corners;
// - holes subtract their inscribed prisms and solids are circumscribed prisms, so the material
//   used always contains the true material: no true collision is ever missed;
// - a solid that is a cylinder is first tested exactly against the other's polyhedron, so that a
//   cylinder resting against a face its prism is not lined up with does not count as meeting it.
//
// Counting: every call and every narrow-phase pair is counted (IntersectionStats), so a planner
// can measure how many intersection operations a method costs (thesis IV.1.1's efficiency claim).

#include <string>
#include <vector>

#include "engine/spatial/cylindrical.h"
#include "engine/spatial/world.h"

namespace lama::spatial {

struct SolidRef {
  int object = -1;
  int solid = -1;
  bool operator==(const SolidRef&) const = default;
};

struct IntersectOptions {
  // The world's solids are grown by this much (in) before clipping; the default shrinks them a
  // hair so that faces merely touching (AGAINST, an object resting on the table) do not count.
  // A positive value also reports near misses ("avoid close calls", IV.7.1).
  double inflate = -1e-9;
  std::vector<int> ignore_objects;      // world objects left out (the held part, the part itself)
  std::vector<SolidRef> ignore_solids;  // single solids left out (the grasped component, IV.4)
  bool holes = true;                    // false: holes ignored, as III.3.1 does for volumes
  bool stop_at_first = false;           // a yes/no query: stop at the first intersection
};

struct IntersectionVolume {
  int query_solid = -1;  // index into the query object's solids
  SolidRef world;        // the world solid it meets
  std::string query_label;
  std::string world_label;
  std::vector<ConvexPolyhedron> pieces_W;  // the exact intersection, in convex pieces, in W
  Box3 box_G;                              // bounding box of the pieces in G
  std::vector<Box3> piece_boxes_G;         // each piece's box in G (a tighter approximation)
  double volume = 0.0;                     // in^3
};

struct IntersectionStats {
  long long queries = 0;            // INTERSECTION calls (the thesis's intersection operations)
  long long bvh_nodes_visited = 0;  // broadphase work
  long long pair_tests = 0;         // solid pairs clipped exactly
  long long volumes_found = 0;      // pairs that share volume
  IntersectionStats& operator+=(const IntersectionStats& o);
  std::string ToString() const;
};

struct IntersectionReport {
  std::vector<IntersectionVolume> volumes;
  IntersectionStats stats;
  bool empty() const { return volumes.empty(); }
  // Hull of every volume's box in G.
  Box3 Bounds() const;
};

// The query object is in W; the boxes are expressed in frame G (X_WG).
IntersectionReport Intersect(const SpatialWorld& world, const SpatialObject& query,
                             const RigidTransform& X_WG = {}, const IntersectOptions& options = {});

// An intersection volume as (r, theta, z) ranges about A's z axis (X_WA): the polar grasp sets'
// and rotary motions' description of obstacles (IV.4.2-IV.4.4, V.2.2), one or two sections per
// piece (cylindrical.h's SectionsOf).
std::vector<AnnulusSection> CylindricalRanges(const IntersectionVolume& v,
                                              const RigidTransform& X_WA);

// The exact material shared by solid `ia` of `a` and solid `ib` of `b`, holes of both subtracted:
// convex pieces in W (empty when they share no volume). `inflate` grows b's solid.
std::vector<ConvexPolyhedron> IntersectSolids(const SpatialObject& a, int ia,
                                              const SpatialObject& b, int ib,
                                              double inflate = -1e-9, bool holes = true);

// Whether the true cylinder and a convex polyhedron share interior points (the polyhedron grown by
// `inflate`): exact, by projecting the polyhedron's part between the cylinder's ends along its
// axis.
bool CylinderMeetsPolyhedron(const CylinderShape& c, const ConvexPolyhedron& p,
                             double inflate = -1e-9);

// When the true cylinder `c` lies inside the true hole `h` over the hole's length, the convex
// pieces of c's polyhedron beyond the hole's two ends (the rest of c is inside the hole);
// otherwise nothing (and `*inside` is false).
std::vector<ConvexPolyhedron> PartsOutsideCoaxialHole(const Solid& c, const Hole& h, bool* inside);

}  // namespace lama::spatial
