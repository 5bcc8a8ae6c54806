#pragma once
// The result of solving constraints on an object: ranges of its position and orientation relative
// to a base frame chosen as in thesis III.2.5.
//
// One PoseRange is an orientation range and two sets of positions of the object's reference point
// (a point fixed in the object, the center of its constrained component: the free turns are about
// it), both box sets aligned with the base frame B:
// - `all_B`: every orientation of the range combined with every position of the set satisfies the
//   constraints (and, unless asked otherwise, shares no volume with anything: III.4's "no two
//   objects should share any volume of space"). This is the thesis's meaning: "the areas where the
//   object can be placed in any of its legal rotations" (III.3.2). Use it to choose a placement.
// - `some_B`: contains every position that satisfies the constraints for at least one orientation
//   of the range (collisions aside). Use it to bound where the object may be (uncertainty,
//   contacts).
// Where a constraint is exactly representable (fixed orientation, aligned faces, perpendicular
// constraint planes), all_B == some_B up to collisions. B is the base object's frame - the table's
// T, or the base component's frame - unless the constraint planes make another frame line up with
// them (Fig 3.3's line of a cylinder between two faces).
//
// A RangeSet is the union of several PoseRanges (OR, the two directions of FITS-IN, CONTACT's pairs
// of faces) with a status saying why it is empty or could not be computed.

#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/constraints/orientation_range.h"
#include "engine/spatial/box_set.h"
#include "engine/spatial/intersection.h"

namespace lama::constraints {

struct PoseRange {
  std::string base;     // the base frame's name: "TABLE", "PISTON BODY", "T"
  RigidTransform X_WB;  // the base frame
  Eigen::Vector3d p_O_ref = Eigen::Vector3d::Zero();  // the reference point in the object frame O
  std::string reference;                              // what it is: "center of PISTON BODY"
  OrientationRange orientation;                       // in W
  spatial::BoxSet3 all_B;
  spatial::BoxSet3 some_B;
  std::vector<std::string> notes;  // approximations applied, why positions were removed
  std::string constraints;         // the conjunction this range came from

  // The object's pose X_WO for a reference point p_B in B and the orientation's angles.
  RigidTransform Pose(const Eigen::Vector3d& p_B, double theta = 0.0, double psi = 0.0) const;
  // A pose of the range (the first angles, the center of the first box of all_B), when all_B is
  // not empty.
  std::optional<RigidTransform> SomePose() const;
};

enum class RangeStatus {
  kOk,           // ranges found (all_B of at least one range is not empty)
  kEmpty,        // no position satisfies the constraints (for every orientation of a range)
  kUnsupported,  // a constraint (or combination) this implementation cannot turn into ranges
  kTooComplex,   // the ORs multiply into more alternatives than the limit
};
std::string_view ToString(RangeStatus s);  // "ok", "empty", "unsupported", "too-complex"

struct RangeSet {
  RangeStatus status = RangeStatus::kOk;
  std::string message;               // why empty / unsupported
  SourceLocation where;              // the constraint concerned
  std::vector<PoseRange> ranges;     // also the empty ones, with their notes, when status is kEmpty
  spatial::IntersectionStats stats;  // INTERSECTION operations spent on "no shared volume"
  bool ok() const { return status == RangeStatus::kOk; }
};

}  // namespace lama::constraints
