#pragma once
// Constraints on the position and orientation of one object, as written by users (thesis III.4,
// III.5) and read from S-expressions: the repertoire's relations between features and objects,
// the combinators AND, OR, NOT and the modifiers PARTLY and ALMOST.
//
// References follow docs/scenarios.md: [PART], [PART COMPONENT], [COMPONENT], ([PART] FEATURE),
// ([PART COMPONENT] FEATURE), the placement style (PART FEATURE) and (PART COMPONENT FEATURE),
// TABLE and (TABLE TOP), fixtures and the vise's blocks by name (VISE-JAW+, VISE-JAW-,
// VISE-PEDESTAL), and the directions UP and DOWN (T's +z and -z). Lengths are inches and angles
// radians unless written (INCH x), (MM x), (DEGREE x) or (RADIAN x).

#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/geometry/feature.h"
#include "engine/model/scene_model.h"
#include "engine/spatial/interval.h"
#include "engine/spatial/world.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama::constraints {

// A component of something constraints can name, with its frame: in O (the object being
// constrained) or in W (everything else).
struct NamedComponent {
  std::string name;
  std::vector<std::string> aliases;
  Primitive primitive;
  RigidTransform X_C;  // X_OC for the object, X_WC for the world
};

struct NamedThing {
  std::string name;
  std::vector<std::string> aliases;
  int part = -1;            // index of the scene part, or -1 (table, fixture, vise block)
  RigidTransform X_W_base;  // the frame ranges relative to it are given in (T for the table)
  std::vector<NamedComponent> components;
  bool HasName(std::string_view upper) const;
  int FindComponent(std::string_view upper) const;
};

// What constraints on one part of a scene can refer to.
struct ConstraintScene {
  const SceneModel* scene = nullptr;
  spatial::ScenePoses poses;
  int object_part = -1;
  NamedThing object;               // the part being constrained, components in its frame O
  RigidTransform X_WO_hint;        // where it is now (or identity): free choices are made near it
  std::vector<NamedThing> things;  // the table, vise blocks, fixtures and the other placed parts
  int Find(std::string_view upper) const;
};

// The object is `scene.parts[object_part]`; the others are at `poses`.
ConstraintScene MakeConstraintScene(const SceneModel& scene, const spatial::ScenePoses& poses,
                                    int object_part);

struct Ref {
  enum class Kind { kFeature, kObject, kDirection };
  Kind kind = Kind::kObject;
  bool on_object = false;  // belongs to the object being constrained
  int thing = -1;          // index into ConstraintScene::things (when not on the object)
  int component = -1;      // component index; -1: the whole object
  Feature feature;         // kFeature: X_CF in its component's frame
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  // kDirection
  std::string label;  // as it reads in messages: "([PISTON] TOP)"
  SourceLocation loc;
};

enum class Relation {
  kAgainst,
  kAlignedPlus,
  kAlignedMinus,
  kAlignedCentered,
  kFacingPlus,
  kFacingMinus,
  kOverlaps,
  kContact,
  kFitsIn,
  kLeftOf,
  kRightOf,
  kAbove,
  kBelow,
  kInFrontOf,
  kBehind,
  kWeakLeftOf,
  kWeakRightOf,
  kWeakAbove,
  kWeakBelow,
  kWeakInFrontOf,
  kWeakBehind,
  kBetween,
  kFreeToMove,
  kFreeToRotate
};
std::string_view ToString(Relation r);  // "AGAINST", "WEAK-LEFT-OF", ...

struct Atom {
  Relation relation = Relation::kAgainst;
  std::vector<Ref> args;      // the object's argument first (relations are flipped to make it so)
  double almost_angle = 0.0;  // ALMOST on ALIGNED/FACING: angular tolerance (rad)
  double almost_distance = 0.0;  // ALMOST on AGAINST/CONTACT/OVERLAPS: distance (in)
  int fit_sign = 0;              // FITS-IN: +1 axes the same way, -1 opposed (one per branch)
  bool object_second = false;    // LEFT-OF etc.: written with the object as the second argument
  bool partly = false;           // PARTLY (FITS-IN ...)
  spatial::Interval depth = spatial::Interval(0.0, 1e6);  // PARTLY: axial overlap (in)
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();      // FREE-TO-MOVE/ROTATE
  spatial::Interval motion;  // FREE-TO-MOVE (in) / FREE-TO-ROTATE (rad)
  std::string text;          // as written
  SourceLocation loc;
};

struct Expr {
  enum class Op { kAtom, kAnd, kOr, kNot };
  Op op = Op::kAtom;
  Atom atom;
  std::vector<Expr> children;
  std::string text;
  SourceLocation loc;
};

// Reads a constraint about `cs.object`. Throws lama::InputError, located at the offending
// sub-form, for unknown names, wrong arity, references to nothing, or constraints that do not
// involve the object. CONTACT between two objects becomes the OR of AGAINST between their faces;
// FITS-IN becomes the OR of its two axis directions.
Expr ParseConstraint(const sexpr::Node& form, const ConstraintScene& cs);

// The frame of a feature reference: X_OF for the object, X_WF otherwise.
RigidTransform FeatureFrame(const ConstraintScene& cs, const Ref& ref);
const NamedComponent& ComponentOf(const ConstraintScene& cs, const Ref& ref, int component);

}  // namespace lama::constraints
