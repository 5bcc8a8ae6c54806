#pragma once
// A part as convex collision pieces (thesis II.2.2: holes are negative volumes).
//
// A solid component without holes stays an exact primitive (a box, or an exact cylinder, chamfered
// or not). A solid with holes (its child components of type cuboid-hole / cylinder-hole) is cut
// into convex pieces: each hole H, in turn, splits every piece it touches into one piece per face f
// of H - the part of the piece outside f and inside the cone from H's center through f. For a
// cylinder-hole those are the sectors around its axis, each bounded on the inside by the flat face
// of the hole's prism, which is circumscribed about the true hole (faces tangent to the radius,
// notation.md): a pin in a hole of the same orientation is clear of every face by the true
// clearance, and the corners add radius * (1/cos(pi/n) - 1) of room, which ChooseSides keeps below
// a tenth of the fit's clearance.
//
// Every face of a piece remembers where it came from (the host's surface, a hole's surface, or an
// internal cut between pieces), so a contact on a piece maps back to (component, feature), and the
// physics can treat a pin against a hole face exactly (cylinder_face_collision.h). Bullet-free;
// lengths in inches, in the frame C of the host component.

#include <Eigen/Core>
#include <vector>

#include "engine/geometry/feature.h"
#include "engine/geometry/part.h"
#include "engine/geometry/rigid_transform.h"
#include "engine/model/scene_model.h"

namespace lama::physics {

// Where a face of a piece came from.
struct FaceOrigin {
  enum class Kind { kHost, kHole, kInternal };
  Kind kind = Kind::kInternal;
  int component = -1;                          // the host (kHost) or the hole (kHole) component
  FeatureKind feature = FeatureKind::kCenter;  // the feature of that component the face lies on
  int face_index = -1;                         // kHole: face of the hole's prism (sides first)
};

struct PieceFace {
  Eigen::Vector3d normal_C = Eigen::Vector3d::UnitZ();  // unit, pointing out of the piece
  double offset = 0.0;                                  // normal_C . x = offset on the face
  std::vector<Eigen::Vector3d> polygon_C;               // counter-clockwise seen from outside
  FaceOrigin origin;
};

enum class PieceShape { kBox, kCylinder, kConvexHull };

struct CollisionPiece {
  int component = -1;  // the solid component it belongs to
  PieceShape shape = PieceShape::kBox;
  RigidTransform X_PC;                                     // component frame C in the part frame
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // kBox (in)
  double radius = 0.0;                                     // kCylinder, axis along C's z (in)
  double half_length = 0.0;                                // kCylinder (in)
  double chamfer = 0.0;                     // kCylinder: 45-degree chamfer on both ends (in)
  std::vector<PieceFace> faces;             // kConvexHull: every face
  std::vector<Eigen::Vector3d> vertices_C;  // kConvexHull
  std::vector<int> hole_faces;  // kConvexHull: indices into `faces` of faces on a hole's surface
  double volume_in3 = 0.0;
};

struct DecompositionOptions {
  // Polygon sides for each cylindrical component, indexed like Part::components (0: the
  // primitive's own `sides`). ChooseSides computes them.
  std::vector<int> sides;
  double min_piece_volume_in3 = 1e-12;  // slivers below this are dropped
};

// Convex pieces of every solid component of `part`, each hole cut from its host (its parent).
std::vector<CollisionPiece> DecomposePart(const Part& part, const DecompositionOptions& options);

// The smallest multiple of 4 (so that faces stay normal to C's x and y) of at least `min_sides`
// for which a circumscribed polygon's corners add at most `max_corner_gap` to `radius`:
// radius * (1/cos(pi/n) - 1) <= max_corner_gap. At most 512.
int SidesForCornerGap(double radius, double max_corner_gap, int min_sides);

// The tightest radial clearance between a cylinder-hole of `hole_radius` and the solid cylinders of
// the scene that are thinner than it (in), or +inf when none is.
double TightestClearance(const SceneModel& scene, double hole_radius);

// Polygon sides for every cylindrical component of `part`: a cylinder-hole gets enough that its
// corners add at most `clearance_fraction` of its tightest clearance in the scene (or
// `outer_corner_gap` when nothing fits it); a host coaxial with holes shares the largest of their
// counts so that its pieces are clean sectors; other cylinders get `outer_corner_gap`.
std::vector<int> ChooseSides(const SceneModel& scene, const Part& part, double clearance_fraction,
                             double outer_corner_gap);

// The feature a contact on a piece lies on: among the piece's surfaces (host or hole) that pass
// within `tolerance` of the nearest one to the point, the one whose outward normal best matches the
// contact's (`normal_C`: unit, pointing out of the piece towards what it touches). At an edge - a
// pin on a hole's mouth, a box's corner - the normal decides between the hole's side and the
// host's end, or between the box's faces.
//
// "At an edge" is within kEdgeToleranceIn of it: a contact's point may lie that far off the face
// its normal names. A speculative contact (up to the contact threshold, 2e-4 in, plus a step's
// closing apart) of a box's corner edge on a wall had its point on the side face 2.2e-4 in from
// the face pressed on the wall, with the wall's normal (the rod's bar on the piston's boss, seed
// 3): with 2e-4 the side face was named, with this the pressed face is, as the planner predicts
// it. Features are 0.015 in (a chamfer) and larger, so only a point at an edge has a choice; the
// normal also names other edge contacts better with it (a pin lying on the table: its SIDE at
// the rim of its end, which was its TOP).
inline constexpr double kEdgeToleranceIn = 5e-4;
struct PieceFeature {
  int component = -1;
  FeatureKind feature = FeatureKind::kCenter;
};
PieceFeature ClassifyPoint(const Part& part, const CollisionPiece& piece,
                           const Eigen::Vector3d& p_C, const Eigen::Vector3d& normal_C,
                           double tolerance = kEdgeToleranceIn);

// The same for a box of half extents `half` (its six faces).
FeatureKind ClassifyBoxPoint(const Eigen::Vector3d& half, const Eigen::Vector3d& p_B,
                             const Eigen::Vector3d& normal_B, double tolerance = kEdgeToleranceIn);

}  // namespace lama::physics
