#pragma once
// Solving constraints into ranges (thesis III.2.5, III.3): a constraint expression about one
// object becomes the position and orientation ranges of pose_range.h.
//
// 1. The expression is put in disjunctive form: ORs (and FITS-IN's two directions, CONTACT's pairs
//    of faces) give alternatives, each a conjunction of constraints and NOTs.
// 2. For each alternative the orientation range is chosen from its orientation requirements, as
//    III.2.3 fills the rows of the AT array: each axis equality fixes an axis (the object may then
//    turn about it), a second one fixes the turn; a cylinder's SIDE against a face leaves a turn
//    and a spin. Two SIDE constraints on non-perpendicular faces (Fig 3.3) fix the cylinder's axis
//    along their line.
// 3. Each constraint gives its position sets for that orientation range; the exact constraint
//    planes are intersected first (a plane, a line, a point), the base frame is chosen so that
//    they line up with its axes (III.2.5), and all the sets are intersected in it. A NOT is the
//    complement of its constraint's sets ("some" for "all" and the reverse, so that it stays
//    sound).
// 4. "No shared volume" (III.4): the object's interaction volume over each box of positions (its
//    rotation volume, then the box, III.3.1) is intersected with the scene by INTERSECTION; where
//    it meets something, the configuration-space boxes of the intersection volumes against the
//    rotation volume's boxes are removed (the FINDSPACE of III.3.2, exact for aligned boxes).
//    FREE-TO-MOVE and FREE-TO-ROTATE add their motion to that volume.

#include <optional>
#include <vector>

#include "engine/constraints/constraint_expr.h"
#include "engine/constraints/pose_range.h"
#include "engine/spatial/aligned_cover.h"

namespace lama::constraints {

struct SolveOptions {
  bool avoid_collisions = true;  // apply "no shared volume" through INTERSECTION
  // Bounds for what constraints leave unbounded; default: the table's top area, from the table's
  // bottom up to as high as the table is wide.
  std::optional<spatial::Box3> universe_W;
  spatial::CoverOptions cover;  // boxes for regions not aligned with the base frame
  // Boxes covering the intersection volumes that "no shared volume" removes (coarser: they only
  // make the free set a little smaller).
  spatial::CoverOptions collision_cover{0.02, 4};
  int max_alternatives = 256;    // disjunctive form
  int max_collision_boxes = 64;  // position boxes tested one by one for collisions
};

// The ranges of `cs.object` under `constraint`.
RangeSet SolveRanges(const Expr& constraint, const ConstraintScene& cs,
                     const SolveOptions& options = {});

// Several constraints, all to hold (their AND). Throws InputError for constraints that do not
// parse (ParseConstraint).
RangeSet SolveRanges(const std::vector<sexpr::Node>& constraints, const ConstraintScene& cs,
                     const SolveOptions& options = {});

// The default universe of a scene.
spatial::Box3 DefaultUniverse(const SceneModel& scene);

}  // namespace lama::constraints
