#pragma once
// Parts: trees of primitive components (thesis II.2.2, Fig 1.5).
//
// A part's frame P is the frame of its root component (the first component, placed relative to
// nothing). Every other component is placed relative to a parent component, by LINK (offset and
// angles, II.3) or by symbolic constraints resolved to the same transform when the part is built.
// Components are stored parent-first, so a single forward pass computes every X_PC.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/geometry/feature.h"
#include "engine/geometry/primitive.h"
#include "engine/geometry/rigid_transform.h"

namespace lama {

struct Component {
  std::string name;  // upper-cased, unique within the part
  std::vector<std::string>
      aliases;  // other names the thesis uses (SMALL-END-HOLE for PIN-END-HOLE)
  Primitive primitive;
  int parent = -1;              // index of the parent component; -1 for the root
  RigidTransform X_parent_C;    // pose in the parent component's frame (identity for the root)
  RigidTransform X_PC;          // pose in the part frame
  std::string material;         // empty: the part's material
  SourceLocation material_loc;  // where `material` is written (line 0: not written)
  SourceLocation loc;           // where it is defined

  bool HasName(std::string_view upper_name) const;
};

// Mass properties of a part from its materials' densities; holes remove the mass of the volume
// they cut from their host (their parent component). Where holes of one host overlap, or a hole
// reaches out of its host, the material is removed once and only where there was some
// (HoleOverlapCorrection).
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_P = Eigen::Vector3d::Zero();          // center of mass in P (in)
  Eigen::Matrix3d inertia_com_P = Eigen::Matrix3d::Zero();  // about the com, in P (kg in^2)
};

// A feature of a component of a part, named as in the thesis: (COMPONENT FEATURE).
struct FeatureRef {
  int component = -1;
  FeatureKind kind = FeatureKind::kCenter;
};

class Part {
 public:
  std::string name;                  // upper-cased
  std::vector<std::string> aliases;  // e.g. PIN for PISTON-PIN
  std::string material;              // default material of the components
  SourceLocation material_loc;       // where `material` is written (line 0: not written)
  std::vector<Component> components;
  SourceLocation loc;

  bool HasName(std::string_view upper_name) const;
  // Index of the component named `upper_name` (or an alias), or -1.
  int FindComponent(std::string_view upper_name) const;
  const Component& component(int index) const {
    return components.at(static_cast<std::size_t>(index));
  }
  // The component's material, or the part's when it names none.
  const std::string& MaterialOf(const Component& c) const {
    return c.material.empty() ? material : c.material;
  }

  // Recomputes X_PC for every component from X_parent_C (components are parent-first).
  void UpdatePoses();
  // The feature's frame in P, or nothing when the component has no such feature.
  std::optional<RigidTransform> FeatureFrame(const FeatureRef& ref) const;

  // Mass properties from the density (g/cm^3) of each component's material.
  template <typename DensityOf>
  MassProperties ComputeMass(DensityOf density_g_cm3) const;

  // Bounding box of the positive components in P: (min, max).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> BoundingBox() const;
};

// Mass properties of a single primitive in its own frame: volume-weighted, density g/cm^3.
MassProperties PrimitiveMass(const Primitive& primitive, double density_g_cm3);
// Sums (or, with sign -1, subtracts) `part` placed at X_PC into `total` (parallel axis theorem).
void AccumulateMass(const MassProperties& part, const RigidTransform& X_PC, double sign,
                    MassProperties* total);
// What subtracting hole `hole` (a component index) whole removes too much: the part of it outside
// its host, and its share of the volume it has in common with the host's other holes (a point in
// n holes is subtracted n times but removed once). Zero, exactly, for a hole inside its host that
// overlaps no other hole of it; otherwise integrated exactly along the hole's axis, in columns over
// its cross-section by the midpoint rule: on a cylinder-hole cells_per_axis / 2 rings of equal area
// cut into about pi cells_per_axis / 2 sectors, on a cuboid-hole a grid of about cells_per_axis
// squares across; in P, with density g/cm^3, to be added back (sign +1).
MassProperties HoleOverlapCorrection(const Part& part, int hole, double density_g_cm3,
                                     int cells_per_axis = 64);

// Where a cylinder-hole opens into another hole of its host (the piston's pin bore into its
// cavity): the points, strictly inside the hole's length, where its axis leaves the union of the
// host's other holes. A mouth is taken as square to the hole's axis there.
struct HoleMouth {
  double z = 0.0;     // along the hole's axis, in its frame (in)
  double open = 1.0;  // +1 when the other hole lies towards +z, -1 towards -z
  double bore = 0.0;  // how far the hole runs on, away from the opening, to its end or next mouth
};
std::vector<HoleMouth> InnerMouths(const Part& part, int hole);
// The inner mouths that Primitive::mouth_chamfer chamfers: all of them, or those within
// kMouthMatch of a place in mouth_chamfer_at; none when the hole has no mouth chamfer.
constexpr double kMouthMatch = 1e-3;  // in
std::vector<HoleMouth> ChamferedMouths(const Part& part, int hole);
// The material a hole's mouth chamfers (Primitive::mouth_chamfer) take off: each ring between the
// 45-degree cone and the bore, pi (r c^2 + c^3 / 3), as a point mass at the mouth, in P (to be
// subtracted, sign -1).
MassProperties MouthChamferMass(const Part& part, int hole, double density_g_cm3);

template <typename DensityOf>
MassProperties Part::ComputeMass(DensityOf density_g_cm3) const {
  MassProperties total;
  for (std::size_t i = 0; i < components.size(); ++i) {
    const Component& c = components[i];
    const std::string& mat = MaterialOf(c);
    // A hole removes its host's material.
    std::string removed = mat;
    if (c.primitive.is_hole() && c.parent >= 0) {
      const Component& host = component(c.parent);
      removed = MaterialOf(host);
    }
    const double density = density_g_cm3(c.primitive.is_hole() ? removed : mat);
    AccumulateMass(PrimitiveMass(c.primitive, density), c.X_PC, c.primitive.is_hole() ? -1 : 1,
                   &total);
    if (c.primitive.is_hole() && c.parent >= 0) {
      AccumulateMass(HoleOverlapCorrection(*this, static_cast<int>(i), density),
                     RigidTransform::Identity(), 1, &total);
      if (c.primitive.mouth_chamfer > 0)
        AccumulateMass(MouthChamferMass(*this, static_cast<int>(i), density),
                       RigidTransform::Identity(), -1, &total);
    }
  }
  return total;
}

// Why `hole` (a hole component of a part) does not fit inside `host` (the solid it is cut from),
// or "" when it does: a hole in a hole, a coaxial cylinder-hole as wide as its cylinder, a hole
// beyond its host's box, or one spanning the host along two axes (cutting it apart).
std::string HoleOutsideHost(const Component& hole, const Component& host);

}  // namespace lama
