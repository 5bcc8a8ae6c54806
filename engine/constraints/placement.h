#pragma once
// Placing an object by symbolic constraints between features (thesis II.3, III.2.3).
//
// This is the "partial AT array" method of III.2.3 for a single nominal placement: each
// constraint fixes rows of the object's rotation (an axis equal to, or perpendicular to, an axis
// of the base) and intercepts of constraint planes for its position. What the constraints leave
// free is completed as III.2.5 and V.4 do ("line up unspecified degrees of freedom with the base
// axes"): the result is the pose closest to a hint (identity relative to the base unless the user
// gives one), reached by the smallest rotation and the shortest translation. AGAINST also requires
// the two faces to overlap (III.2.4, Fig 3.4a); a position outside the overlap is moved to its
// nearest point inside.
//
// Ranges of positions and orientations, the rest of the III.4 repertoire and FINDSPACE are in
// engine/constraints/range_solver.h (and `lama where`) and engine/spatial.

#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/geometry/feature.h"
#include "engine/geometry/rigid_transform.h"

namespace lama {

enum class PlacementRelation {
  kAgainst,       // faces coplanar with opposed normals and overlapping; a cylinder SIDE a radius
                  // from a face with its axis in the face's plane
  kAligned,       // II.3's ALIGNED: the orientation vectors point the same way (III.4's FACING+)
  kAlignedPlus,   // III.4 ALIGNED+: faces coplanar, normals the same way
  kAlignedMinus,  // III.4 ALIGNED-: faces coplanar, normals opposed
  kFacingPlus,    // III.4 FACING+: orientation vectors parallel, same way
  kFacingMinus,   // III.4 FACING-: orientation vectors opposed
};

// "AGAINST", "ALIGNED", ...
std::string ToString(PlacementRelation relation);
bool PlacementRelationFromString(const std::string& upper_name, PlacementRelation* out);

// One constraint between a feature of the object being placed (frame O) and a feature of the
// base (frame B, already placed).
struct PlacementConstraint {
  PlacementRelation relation = PlacementRelation::kAgainst;
  Feature related;     // the feature of the object; its X_CF is X_OF (in the object frame O)
  Feature base;        // the base's feature; its X_CF is X_BF (in the base frame B)
  SourceLocation loc;  // where the constraint is written
  std::string text;    // the constraint as written, for messages
};

struct PlacementResult {
  bool ok = false;
  RigidTransform X_BO;   // the placement (valid when ok)
  std::string message;   // why not (when !ok)
  SourceLocation where;  // the constraint that could not be met (when !ok)
};

// Solves for X_BO. `X_BO_hint` is the pose the free degrees of freedom are completed towards.
PlacementResult SolvePlacement(const std::vector<PlacementConstraint>& constraints,
                               const RigidTransform& X_BO_hint = RigidTransform());

// Whether X_BO satisfies one constraint within `tolerance` (inches / radians).
bool SatisfiesPlacement(const PlacementConstraint& constraint, const RigidTransform& X_BO,
                        double tolerance = 1e-9);

}  // namespace lama
