#pragma once
// Grasp sets (thesis IV.3, IV.5): the ranges of legal finger-tip positions on one primitive
// component of a part, each in a coordinate system local to the gset.
//
// Kinds (IV.3.1-IV.3.3, Figs 4.3-4.5):
// - LGSET: one side of a pair of parallel faces of a cuboid (up to 12 per cuboid). Local frame L
//   at the component's center: z along the normal of the + finger's face (the closing direction),
//   y the principal axis (from the finger tips towards the wrist), x = y x z. Coordinates (x, y):
//   the finger-tip point (the hand frame H's origin, midway between the fingers' tips).
// - PGSET[1]: a cylinder grasped from one end (two per cylinder). Frame A at the center, z along
//   the axis towards the end the hand comes from. Coordinates (theta, z): the closing direction's
//   angle about z from A's x (0 to pi: the hand is symmetric, IV.4.2) and the finger-tips' height
//   along z ("up to the length of the fingers").
// - PGSET[2]: lengthwise, a finger on each flat end. Frame A at the center, z the axis.
//   Coordinates (theta, r): the direction and distance of the finger tips from the axis. On a
//   cuboid, one at each corner of each face pair with theta over pi/2 (Fig 4.5): A at the corner.
// - PGSET[3]: across the side. Frame A at the center, z the axis. Coordinates (theta, z): the
//   direction from the axis towards the wrist and the position along the axis.
// - LGSET[2], LGSET[3] (IV.5, Fig 4.15): the Little Robot's replacements of PGSET[2] and PGSET[3]
//   on a cylinder lying on its side: LGSETs whose y axis is the manipulator's z. LGSET[2] has its z
//   along the cylinder's axis (fingers on the flat ends; x across, y up); LGSET[3] has its x along
//   the axis (fingers on the side; the tips at or below the axis's height, where the fingers meet
//   the widest line of the side).
//
// Ranges are sets of boxes in the gset's two coordinates (BoxSet2): "ranges of positions, relative
// to coordinate systems located on the object" that "can be unioned, intersected and differenced"
// (IV.1.1). Set operations are defined only between gsets of the same kind on the same frame.
//
// Holes (beyond the thesis, VII.2 item 3): a hole of the part that opens onto a grasped face
// removes the finger-tip positions over it (its footprint's bounding box), so that a finger never
// rests on a hole.

#include <string>
#include <string_view>
#include <vector>

#include "engine/geometry/part.h"
#include "engine/spatial/box_set.h"

namespace lama::pickplace {

enum class GsetKind { kLgset, kLgset2, kLgset3, kPgset1, kPgset2, kPgset3 };
// "LGSET", "LGSET[2]", "LGSET[3]", "PGSET[1]", "PGSET[2]", "PGSET[3]".
std::string_view ToString(GsetKind kind);
bool IsLinear(GsetKind kind);  // LGSET, LGSET[2], LGSET[3]: coordinates (x, y) in L
// The a-priori preference of IV.6 (0 is best): LGSET > PGSET[2] > PGSET[1] > PGSET[3], the Little
// Robot's LGSET[2] and LGSET[3] ranked with the PGSETs they replace (so LGSET[2], flat faces, is
// preferred to LGSET[3]: "the flat surfaces provide a better grip", IV.8).
int PreferenceRank(GsetKind kind);

struct Gset {
  int component = -1;  // index of the grasped component in the part
  std::string component_name;
  GsetKind kind = GsetKind::kLgset;
  std::string side;     // which faces and approach, e.g. "FRONT/BACK from TOP", "end TOP"
  RigidTransform X_PL;  // the gset's local frame in the part frame P
  // Half the distance between the finger pads (the hand's opening is twice this) for the LGSETs,
  // PGSET[1] (the radius) and PGSET[3]; the half length for PGSET[2].
  double half_gap = 0.0;
  // The legal finger-tip coordinates before pruning: (x, y) for the LGSETs, (theta, z) for
  // PGSET[1] and PGSET[3], (theta, r) for PGSET[2]. Angles in radians.
  spatial::BoxSet2 range;
  std::string coords() const;  // "x y", "theta z", "theta r"

  // Whether two gsets describe the same grasp surface (same component, kind, side and frame), so
  // that their ranges can be combined.
  bool SameSurface(const Gset& other) const;
};

// Set operations within a type (IV.1.1); `a` and `b` must be the SameSurface (LAMA_CHECK).
Gset Union(const Gset& a, const Gset& b);
Gset Intersection(const Gset& a, const Gset& b);
Gset Difference(const Gset& a, const Gset& b);

// Every gset of component `component` of `part` when the part is at X_WP: the cuboids' 12 LGSETs
// and 12 corner PGSET[2]s; a cylinder's two PGSET[1]s and, when it lies on its side (its axis
// horizontal), the Little Robot's LGSET[2] and LGSET[3], otherwise its PGSET[2] and PGSET[3].
// `finger_length` (FZ) bounds PGSET[1]'s z range. Holes are not graspable and give none.
std::vector<Gset> GsetsOfComponent(const Part& part, int component, const RigidTransform& X_WP,
                                   double finger_length);

// The hand's pose in W for finger-tip coordinates `u` of gset `g` on the part at X_WP (H's origin
// at the finger tips, its x the closing direction, its z from the tips up to the wrist, Fig 4.7).
// For PGSET[2] and PGSET[3] the hand's z is the direction from the grasped surface to the wrist.
RigidTransform HandPose(const Gset& g, const RigidTransform& X_WP, const Eigen::Vector2d& u);
// The hand's opening for the gset (the distance between the finger pads).
double Opening(const Gset& g);

}  // namespace lama::pickplace
