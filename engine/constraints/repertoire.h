#pragma once
// The constraint repertoire of thesis III.4 turned into ranges: what one constraint allows of the
// reference point's position, given the orientation range the constraints of its conjunction
// chose (III.2.3: the orientation rows first, then the position).
//
// Each constraint gives its sets in its own natural frame F - the base feature's frame (z the
// face's normal), the base cylinder's frame (z its axis), or T for the spatial relations - and,
// when it pins the reference point to a plane or a line exactly, the equations of those planes
// (III.2.3's "constraint planes"), from which the solver finds the subspace of the conjunction.
// See docs/spatial.md for what each constraint produces.

#include <string>
#include <utility>
#include <vector>

#include "engine/constraints/constraint_expr.h"
#include "engine/constraints/orientation_range.h"
#include "engine/spatial/box_set.h"

namespace lama::constraints {

// An orientation requirement of a constraint: R u = v within `tolerance` (kEqual), or R u
// perpendicular to v (kPerpendicular).
struct AxisCondition {
  enum class Kind { kEqual, kPerpendicular };
  Kind kind = Kind::kEqual;
  Eigen::Vector3d u_O = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d v_W = Eigen::Vector3d::UnitZ();
  double tolerance = 0.0;  // rad (ALMOST)
  int component = -1;      // the object's component the condition is about
};

// The orientation requirements of a constraint (none for OVERLAPS, the spatial relations,
// BETWEEN and the motion constraints).
std::vector<AxisCondition> AxisConditions(const Atom& atom, const ConstraintScene& cs);

// Whether a condition holds for every orientation of a range, and for at least one.
struct Holds {
  bool all = false;
  bool some = false;
};
Holds Evaluate(const AxisCondition& c, const OrientationRange& omega);

struct AtomSets {
  bool unsupported = false;
  std::string why;  // unsupported, or why nothing is allowed
  // Exact plane equations n . q = c (n unit, in W) on the reference point q.
  std::vector<std::pair<Eigen::Vector3d, double>> planes_W;
  RigidTransform X_WF;             // the frame of the boxes
  std::string frame;               // its name
  spatial::BoxSet3 all_F;          // positions of q valid for every orientation of the range
  spatial::BoxSet3 some_F;         // positions valid for some orientation
  std::vector<std::string> notes;  // approximations made
};

// `omega` is the orientation range (without its ALMOST tilt), `q_O` the reference point,
// `universe_W` bounds what is otherwise unbounded.
AtomSets EvaluateAtom(const Atom& atom, const ConstraintScene& cs, const OrientationRange& omega,
                      const Eigen::Vector3d& q_O);

// The frame a constraint's ranges are naturally expressed in, and its name: the base component's
// frame (T for the table); T for the spatial relations, BETWEEN, directions and motions.
std::pair<RigidTransform, std::string> BaseFrameOf(const Atom& atom, const ConstraintScene& cs);

// Exact extents in W of a world thing (or one component of it): the box of its solids' true
// shapes (cylinders exactly).
spatial::Box3 TrueExtent(const ConstraintScene& cs, const Ref& ref);

}  // namespace lama::constraints
