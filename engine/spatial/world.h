#pragma once
// The spatial world: every solid of a scene at given poses (parts with their components, the
// table, the vise's jaws and pedestal, fixtures), plus movable objects built on demand (the hand of
// Fig 4.7, a held part, swept and interaction volumes), and a bounding-volume tree over the solids.
//
// An object is the thesis's complex object (II.2.2): a union of convex positive solids minus a
// union of holes (negative volumes). Every solid is kept twice: as its exact shape (a cylinder's
// axis and radius, when it is one) and as a convex polyhedron in W (cylinders: the circumscribed
// n-gon prism, so it contains the solid). Holes are kept as their inscribed prisms, inside the
// true hole. A hole of a part cuts every solid of that part it overlaps.
//
// Everything is in the world frame W (= the table frame T, docs/notation.md), inches.

#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/part.h"
#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "engine/spatial/bvh.h"
#include "engine/spatial/convex_polyhedron.h"

namespace lama::spatial {

// An exact cylinder in W: the axis through `center_W` along unit `axis_W`, spanning
// +-half_length along it.
struct CylinderShape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  double radius = 0.0;
  double half_length = 0.0;
};

// A convex positive volume.
struct Solid {
  std::string label;                      // "PISTON BODY", "HAND FINGER+", "SWEPT HAND WRIST"
  int component = -1;                     // index of the component in its part, or -1
  ConvexPolyhedron poly_W;                // conservative polyhedral model (contains the solid)
  std::optional<CylinderShape> cylinder;  // the exact shape when it is a cylinder
  std::vector<int> holes;                 // indices into the object's holes that cut this solid
  Box3 aabb_W;
  int source = -1;  // a derived volume (swept, interaction): the solid it was made from
};

// A negative volume.
struct Hole {
  std::string label;
  int component = -1;
  ConvexPolyhedron poly_W;  // inscribed polyhedral model (inside the true hole)
  std::optional<CylinderShape> cylinder;
  Box3 aabb_W;
};

enum class ObjectKind { kPart, kTable, kFixture, kViseJaw, kVisePedestal, kHand, kVolume };
std::string_view ToString(ObjectKind kind);

struct SpatialObject {
  std::string name;  // the part's name, TABLE, a fixture's name, VISE-JAW+, HAND, ...
  ObjectKind kind = ObjectKind::kVolume;
  int part = -1;  // index in the scene's parts (kPart), else -1
  std::vector<Solid> solids;
  std::vector<Hole> holes;

  // Bounding box of the solids in W.
  Box3 Bounds() const;
  // The same object moved rigidly: X_W'W (every pose premultiplied).
  SpatialObject Moved(const RigidTransform& X_new_old) const;
};

// Builders. Solids and holes get their polyhedra, boxes and hole lists filled in.
Solid MakeSolid(std::string label, int component, const Primitive& primitive,
                const RigidTransform& X_WC);
Solid MakeSolid(std::string label, ConvexPolyhedron poly_W);
Hole MakeHole(std::string label, int component, const Primitive& primitive,
              const RigidTransform& X_WC);
// A volume made from solid `index` (its label prefixed, its component and source kept); give it a
// polyhedron and its box.
Solid DerivedSolid(const Solid& from, int index, const std::string& prefix);
// Recomputes which holes cut which solids (by overlapping boxes).
void AssignHoles(SpatialObject* object);
// A part at X_WP: its positive components are solids, its holes cut them.
SpatialObject PartObject(const Part& part, const RigidTransform& X_WP, int part_index = -1);
// A cuboid (table, fixture, jaw) of `size` centered at X_WB.
SpatialObject BoxObject(std::string name, ObjectKind kind, const Eigen::Vector3d& size,
                        const RigidTransform& X_WB);
// The disembodied hand of Fig 4.7 at X_WH with the fingers `opening` apart: solids "WRIST",
// "FINGER+" (on H's +x side) and "FINGER-".
SpatialObject HandObject(const HandModel& hand, const RigidTransform& X_WH, double opening);
// One object made of both (a hand and the part it holds); b's holes cut only b's solids.
SpatialObject MergeObjects(std::string name, const SpatialObject& a, const SpatialObject& b);

// The pose of every part of a scene and of its mechanisms.
struct ScenePoses {
  std::vector<RigidTransform> X_WP;  // per scene part
  std::vector<bool> placed;          // parts without a placement are not in the world
  double vise_angle = 0.0;           // vry (rad)
  double vise_opening = 0.0;         // vg (in)
  RigidTransform X_WH;               // the hand (for parts placed in the HAND frame)
};
// The scene's nominal poses: placements in T, in the vise (at its initial angle) or in the hand
// (at the scene's hand start).
ScenePoses NominalScenePoses(const SceneModel& scene);

struct WorldOptions {
  bool table = true;
  bool vise = true;
  bool fixtures = true;
  std::vector<int> exclude_parts;  // scene part indices left out (the object being placed)
};

class SpatialWorld {
 public:
  SpatialWorld() = default;
  explicit SpatialWorld(std::vector<SpatialObject> objects);

  const std::vector<SpatialObject>& objects() const { return objects_; }
  const SpatialObject& object(int i) const { return objects_.at(static_cast<std::size_t>(i)); }
  // Index of the object named `name` (upper-case), or -1.
  int Find(std::string_view name) const;
  // Index of the object of scene part `part`, or -1.
  int FindPart(int part) const;
  // A new world with `extra` added.
  SpatialWorld With(SpatialObject extra) const;
  // Every (object, solid) whose box overlaps `box_W`; returns the tree nodes visited.
  long long Candidates(const Box3& box_W, std::vector<std::pair<int, int>>* out) const;
  const AabbTree& tree() const { return tree_; }
  std::size_t solid_count() const { return entries_.size(); }

 private:
  std::vector<SpatialObject> objects_;
  std::vector<std::pair<int, int>> entries_;  // tree item -> (object, solid)
  AabbTree tree_;
};

SpatialWorld BuildSceneWorld(const SceneModel& scene, const ScenePoses& poses,
                             const WorldOptions& options = {});

}  // namespace lama::spatial
