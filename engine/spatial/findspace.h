#pragma once
// FINDSPACE (thesis III.3.2, Figs 3.7-3.11; Appendix 2.4): where a target box fits among obstacle
// boxes, all aligned with one frame F.
//
// The strip algorithm (2-D). The region is split into vertical strips at the obstacles' vertical
// sides (Fig 3.8). From the left, adjacent strips are collected into the narrowest group at least
// as wide as the target; the group's obstacles are merged by an inclusive OR of their vertical
// extents (Figs 3.9, 3.10), and every free vertical interval at least as tall as the target gives
// an area (the group's width by that interval). The leftmost strip is then dropped and strips are
// added on the right until the group is wide enough again. A strip that is alone as wide as the
// target completes every pending group: the search restarts after it. The areas may overlap
// (Fig 3.11); each is free of obstacles and holds the target.
//
// In 3-D the third dimension is cut into slices at the obstacles' horizontal faces, slices are
// grouped in the same way into the thinnest groups at least as tall as the target, and the 2-D
// algorithm runs on the obstacles that meet each group.
//
// Areas become ranges of the target's center by subtracting the displacements from the target's
// center to its box's sides (III.3.2). Beyond the thesis: FreeCenterPositions gives the exact set
// of center positions (the region shrunk by the target minus every obstacle grown by it: a
// configuration-space box set), which every strip-algorithm range lies in, and
// FindSpaceWithRotations admits rotations of the target about F's z (the case of Fig 3.6).

#include <vector>

#include "engine/spatial/aligned_cover.h"
#include "engine/spatial/box_set.h"
#include "engine/spatial/convex_polyhedron.h"

namespace lama::spatial {

struct FindSpace2DResult {
  std::vector<Box2> areas;          // free areas at least the target's size (may overlap)
  std::vector<double> strip_edges;  // x coordinates of the strips' sides (Fig 3.8)
  int groups = 0;                   // groups of strips merged
};

FindSpace2DResult FindSpaceStrips2D(const Box2& region, const std::vector<Box2>& obstacles,
                                    const Eigen::Vector2d& target_size);

struct FindSpace3DResult {
  std::vector<Box3> areas;
  int slice_groups = 0;
};

FindSpace3DResult FindSpaceStrips3D(const Box3& region, const std::vector<Box3>& obstacles,
                                    const Eigen::Vector3d& target_size);

// Center ranges from areas: `target_rel` is the target's box relative to its center (for a box
// centered on its center, +-half its size). Each area gives [area.lo - target_rel.lo,
// area.hi - target_rel.hi] along each axis.
template <int D>
BoxSetN<D> CenterRanges(const std::vector<BoxN<D>>& areas, const BoxN<D>& target_rel);

// The exact free set of the center (beyond the thesis): centers c with c + target_rel inside the
// region and overlapping no obstacle's interior. `targets_rel` may list several boxes moving
// together (the solids of one object); all must be free and inside.
template <int D>
BoxSetN<D> FreeCenterPositions(const BoxN<D>& region, const std::vector<BoxN<D>>& obstacles,
                               const std::vector<BoxN<D>>& targets_rel);

// Centers c with every c + target_rel free of obstacles (no region to stay inside): `candidates`
// minus the obstacles grown by each target.
BoxSet3 CollisionFreeCenters(const BoxSet3& candidates, const std::vector<Box3>& obstacles,
                             const std::vector<Box3>& targets_rel);

// FINDSPACE admitting rotations of the target about the region frame's z.
struct RotatedPlacements {
  double angle = 0.0;   // rotation of the target about F's z (rad)
  RigidTransform X_WR;  // the frame the ranges are in: F turned by `angle` about its z
  BoxSet3 centers_R;    // the target's center positions, in R
};
// `region_F` is a box in F (X_WF); obstacles are convex polyhedra in W; the target is a box of
// `target_size` centered on its center, and is tried at each of `angles` (default: every 5
// degrees of a half turn, plus the directions of the obstacles' edges). In each turned frame the
// obstacles are covered from outside by aligned boxes and the region from inside, so every range
// returned is free.
std::vector<RotatedPlacements> FindSpaceWithRotations(
    const Box3& region_F, const RigidTransform& X_WF,
    const std::vector<ConvexPolyhedron>& obstacles_W, const Eigen::Vector3d& target_size,
    std::vector<double> angles = {}, const CoverOptions& cover = {});

}  // namespace lama::spatial
