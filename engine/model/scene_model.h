#pragma once
// The immutable model of a workcell and the parts in it (MuJoCo's mjModel in spirit): loaded once
// from scenes/*.yaml, shared read-only by the planner, the runtime, the physics and the renderer.
//
// Frames (docs/notation.md): T is the table frame (origin at the center of the table's top face,
// z up); it is also the world frame W. V is the vise frame (origin on the vise's rotation axis,
// midway between the jaws' clamping faces; y along the rotation axis, parallel to T's y; the jaws
// close along V's y; a clamped part sticks out of the jaws towards V's +x). H is the hand frame of
// the robot (robots/robot_model.h). Lengths in inches, angles in radians.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/geometry/part.h"
#include "engine/geometry/rigid_transform.h"

namespace lama {

struct Material {
  std::string name;            // lower-case
  double density_g_cm3 = 0.0;  // g/cm^3
  SourceLocation loc;
};

// Coulomb friction coefficient between two materials (order does not matter).
struct FrictionPair {
  std::string a;
  std::string b;
  double mu = 0.0;
  SourceLocation loc;
};

// The table: a cuboid whose top face is T's xy plane, centered on T's origin.
struct Table {
  Eigen::Vector3d size = Eigen::Vector3d(12, 12, 1);
  std::string material;
  // X_TB: the table's box center in T.
  RigidTransform X_T_box() const { return RigidTransform(Eigen::Vector3d(0, 0, -size.z() / 2)); }
  // Empty when a part with its origin at p_T starts over the table and above its top; else what
  // is wrong, as "PART starts at (x, y, z) in, off the table (...)".
  std::string WhereOff(const std::string& part, const Eigen::Vector3d& p_T) const;
};

// The vise: two jaws rotating together about V's y axis (axis vry) and closing along V's y
// (axis vg, the gap between the clamping faces), on a fixed pedestal.
struct Vise {
  Eigen::Vector3d pivot_T = Eigen::Vector3d::Zero();          // V's origin in T at vry = 0
  double angle = 0.0;                                         // initial vry (rad), about T's y
  double opening = 0.0;                                       // initial jaw gap vg (in)
  Eigen::Vector3d jaw_size = Eigen::Vector3d(0.5, 0.3, 0.6);  // each jaw: spans V x in [-x, 0]
  Eigen::Vector3d pedestal_size = Eigen::Vector3d(1, 1, 1);
  Eigen::Vector3d pedestal_center_T = Eigen::Vector3d::Zero();  // fixed block under the jaws
  std::string material;
  SourceLocation loc;
  SourceLocation angle_loc, opening_loc;  // where `angle` and `opening` are written (if they are)

  // X_TV for a vise rotation `vry`.
  RigidTransform X_TV(double vry) const;
  // Jaw box centers in V for a gap `vg`: jaw +1 is on V's +y side.
  RigidTransform X_V_jaw(int side, double vg) const;
};

// A fixed block on the table (a stand, a stop, a jig): a cuboid at a pose in T.
struct Fixture {
  std::string name;  // upper-cased
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  RigidTransform X_TF;  // the block's center in T
  std::string material;
  SourceLocation loc;
};

// Where the hand starts (the robot's axes x, y, z, rz, g at the start of a run).
struct HandStart {
  Eigen::Vector3d position_T = Eigen::Vector3d(0, 0, 3);
  double angle = 0.0;    // rz
  double opening = 1.0;  // g
  bool given = false;    // false: the robot's home values are used
  // Where each value is written (line 0: not written).
  SourceLocation position_loc, angle_loc, opening_loc;
};

enum class PlacementFrame { kTable, kVise, kHand };
std::string_view ToString(PlacementFrame frame);  // "TABLE", "VISE", "HAND"

// Declared placement uncertainty of a part (thesis V.2.1): the true pose is within
// `position_radius` of the nominal in T's xy plane, within +-`z` along T's z, and rotated by at
// most +-`angle` about T's z.
struct PlacementUncertainty {
  double position_radius = 0.0;
  double z = 0.0;
  double angle = 0.0;
  // A part held in the hand or clamped in the vise is centered along the holder's closing
  // direction (H's x, V's y) to within `across` (in); < 0: `position_radius` there too. Set by the
  // feedback planner for the grasps and clampings it plans (the scene format has no key for it).
  double across = -1.0;
  // Along the holder's other horizontal axis (H's y, V's x), where a clamped part keeps what the
  // hand that placed it knew (a pin held by its two ends is centered along its axis, and stays so
  // in the jaws); < 0: `position_radius` there too.
  double along = -1.0;

  // The bound along the horizontal unit direction d (W), for a part whose holder closes along
  // `closing` (W) with `other` its other horizontal axis: `across`, `along`, or, off those axes,
  // `position_radius`.
  double Toward(const Eigen::Vector3d& closing, const Eigen::Vector3d& other,
                const Eigen::Vector3d& d) const {
    if (across >= 0 && std::abs(closing.dot(d)) > 0.9) return across;
    if (along >= 0 && std::abs(other.dot(d)) > 0.9) return along;
    return position_radius;
  }
};

struct Placement {
  int part = -1;  // index into SceneModel::parts
  PlacementFrame frame = PlacementFrame::kTable;
  RigidTransform X_FP;  // nominal pose of the part frame P in T, V or H
  PlacementUncertainty uncertainty;
  std::vector<std::string> constraints;  // as written, when placed by constraints
  SourceLocation loc;
};

struct SceneModel {
  std::string file;  // the scene file as named by the user
  std::vector<Material> materials;
  double default_friction = 0.3;
  std::vector<FrictionPair> friction;
  std::vector<Part> parts;
  Table table;
  std::optional<Vise> vise;
  std::vector<Fixture> fixtures;
  HandStart hand;
  std::vector<Placement> placements;

  // Index of the part with this (upper-case) name or alias, or -1.
  int FindPart(std::string_view upper_name) const;
  // "PISTON-ROD, PISTON-PIN, PISTON" (or "no parts"), for messages.
  std::string PartNames() const;
  const Part& part(int index) const { return parts.at(static_cast<std::size_t>(index)); }
  const Material* FindMaterial(std::string_view name) const;
  double Density(std::string_view material) const;  // g/cm^3; throws InternalError if unknown
  double Friction(std::string_view a, std::string_view b) const;
  MassProperties PartMass(int index) const;
  // The placement of a part, or nullptr when the scene does not place it.
  const Placement* PlacementOf(int part_index) const;
};

}  // namespace lama
