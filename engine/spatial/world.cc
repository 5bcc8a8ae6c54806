#include "engine/spatial/world.h"

#include "engine/common/error.h"

namespace lama::spatial {
namespace {

CylinderShape CylinderOf(const Primitive& p, const RigidTransform& X_WC) {
  CylinderShape c;
  c.center_W = X_WC.translation();
  c.axis_W = X_WC.rotation().col(2);
  c.radius = p.radius;
  c.half_length = p.length / 2;
  return c;
}

}  // namespace

std::string_view ToString(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kPart:
      return "part";
    case ObjectKind::kTable:
      return "table";
    case ObjectKind::kFixture:
      return "fixture";
    case ObjectKind::kViseJaw:
      return "vise jaw";
    case ObjectKind::kVisePedestal:
      return "vise pedestal";
    case ObjectKind::kHand:
      return "hand";
    case ObjectKind::kVolume:
      return "volume";
  }
  return "?";
}

Box3 SpatialObject::Bounds() const {
  Box3 b;
  for (const Solid& s : solids) b = b.Hull(s.aabb_W);
  return b;
}

SpatialObject SpatialObject::Moved(const RigidTransform& X) const {
  SpatialObject out = *this;
  auto move_cyl = [&](std::optional<CylinderShape>& c) {
    if (!c) return;
    c->center_W = X * c->center_W;
    c->axis_W = X.RotateVector(c->axis_W);
  };
  for (Solid& s : out.solids) {
    s.poly_W = s.poly_W.Transformed(X);
    s.aabb_W = s.poly_W.BoundingBox();
    move_cyl(s.cylinder);
  }
  for (Hole& h : out.holes) {
    h.poly_W = h.poly_W.Transformed(X);
    h.aabb_W = h.poly_W.BoundingBox();
    move_cyl(h.cylinder);
  }
  return out;
}

Solid MakeSolid(std::string label, int component, const Primitive& primitive,
                const RigidTransform& X_WC) {
  LAMA_CHECK(!primitive.is_hole());
  Solid s;
  s.label = std::move(label);
  s.component = component;
  s.poly_W = ConvexPolyhedron::FromPrimitive(primitive, X_WC, PolygonFit::kOuter);
  if (primitive.is_cylindrical()) s.cylinder = CylinderOf(primitive, X_WC);
  s.aabb_W = s.poly_W.BoundingBox();
  return s;
}

Solid MakeSolid(std::string label, ConvexPolyhedron poly_W) {
  Solid s;
  s.label = std::move(label);
  s.poly_W = std::move(poly_W);
  s.aabb_W = s.poly_W.BoundingBox();
  return s;
}

Hole MakeHole(std::string label, int component, const Primitive& primitive,
              const RigidTransform& X_WC) {
  LAMA_CHECK(primitive.is_hole());
  Hole h;
  h.label = std::move(label);
  h.component = component;
  h.poly_W = ConvexPolyhedron::FromPrimitive(primitive, X_WC, PolygonFit::kInner);
  if (primitive.is_cylindrical()) h.cylinder = CylinderOf(primitive, X_WC);
  h.aabb_W = h.poly_W.BoundingBox();
  return h;
}

Solid DerivedSolid(const Solid& from, int index, const std::string& prefix) {
  Solid s;
  s.label = prefix + from.label;
  s.component = from.component;
  s.source = index;
  return s;
}

void AssignHoles(SpatialObject* object) {
  for (Solid& s : object->solids) {
    s.holes.clear();
    for (std::size_t h = 0; h < object->holes.size(); ++h) {
      if (s.aabb_W.OverlapsInterior(object->holes[h].aabb_W))
        s.holes.push_back(static_cast<int>(h));
    }
  }
}

SpatialObject PartObject(const Part& part, const RigidTransform& X_WP, int part_index) {
  SpatialObject obj;
  obj.name = part.name;
  obj.kind = ObjectKind::kPart;
  obj.part = part_index;
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    const Component& c = part.components[i];
    const RigidTransform X_WC = X_WP * c.X_PC;
    const std::string label = part.name + " " + c.name;
    if (c.primitive.is_hole()) {
      obj.holes.push_back(MakeHole(label, static_cast<int>(i), c.primitive, X_WC));
    } else {
      obj.solids.push_back(MakeSolid(label, static_cast<int>(i), c.primitive, X_WC));
    }
  }
  AssignHoles(&obj);
  return obj;
}

SpatialObject BoxObject(std::string name, ObjectKind kind, const Eigen::Vector3d& size,
                        const RigidTransform& X_WB) {
  SpatialObject obj;
  obj.name = std::move(name);
  obj.kind = kind;
  obj.solids.push_back(
      MakeSolid(obj.name, -1, Primitive::Cuboid(size.x(), size.y(), size.z()), X_WB));
  return obj;
}

SpatialObject HandObject(const HandModel& hand, const RigidTransform& X_WH, double opening) {
  SpatialObject obj;
  obj.name = "HAND";
  obj.kind = ObjectKind::kHand;
  const Eigen::Vector3d& w = hand.wrist_size;
  const Eigen::Vector3d& f = hand.finger_size;
  obj.solids.push_back(
      MakeSolid("HAND WRIST", -1, Primitive::Cuboid(w.x(), w.y(), w.z()), X_WH * hand.X_H_wrist()));
  obj.solids.push_back(MakeSolid("HAND FINGER+", -1, Primitive::Cuboid(f.x(), f.y(), f.z()),
                                 X_WH * hand.X_H_finger(+1, opening)));
  obj.solids.push_back(MakeSolid("HAND FINGER-", -1, Primitive::Cuboid(f.x(), f.y(), f.z()),
                                 X_WH * hand.X_H_finger(-1, opening)));
  return obj;
}

SpatialObject MergeObjects(std::string name, const SpatialObject& a, const SpatialObject& b) {
  SpatialObject out = a;
  out.name = std::move(name);
  out.kind = ObjectKind::kVolume;
  out.part = -1;
  const int offset = static_cast<int>(a.holes.size());
  for (Solid s : b.solids) {
    for (int& h : s.holes) h += offset;
    out.solids.push_back(std::move(s));
  }
  out.holes.insert(out.holes.end(), b.holes.begin(), b.holes.end());
  return out;
}

ScenePoses NominalScenePoses(const SceneModel& scene) {
  ScenePoses poses;
  poses.X_WP.assign(scene.parts.size(), RigidTransform());
  poses.placed.assign(scene.parts.size(), false);
  if (scene.vise) {
    poses.vise_angle = scene.vise->angle;
    poses.vise_opening = scene.vise->opening;
  }
  poses.X_WH = RigidTransform(RotationZ(scene.hand.angle), scene.hand.position_T);
  for (const Placement& pl : scene.placements) {
    RigidTransform X_WF;
    if (pl.frame == PlacementFrame::kVise && scene.vise) X_WF = scene.vise->X_TV(poses.vise_angle);
    if (pl.frame == PlacementFrame::kHand) X_WF = poses.X_WH;
    poses.X_WP[static_cast<std::size_t>(pl.part)] = X_WF * pl.X_FP;
    poses.placed[static_cast<std::size_t>(pl.part)] = true;
  }
  return poses;
}

SpatialWorld::SpatialWorld(std::vector<SpatialObject> objects) : objects_(std::move(objects)) {
  std::vector<Box3> boxes;
  for (std::size_t o = 0; o < objects_.size(); ++o) {
    for (std::size_t s = 0; s < objects_[o].solids.size(); ++s) {
      entries_.emplace_back(static_cast<int>(o), static_cast<int>(s));
      boxes.push_back(objects_[o].solids[s].aabb_W);
    }
  }
  tree_ = AabbTree(boxes);
}

int SpatialWorld::Find(std::string_view name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int SpatialWorld::FindPart(int part) const {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].kind == ObjectKind::kPart && objects_[i].part == part)
      return static_cast<int>(i);
  }
  return -1;
}

SpatialWorld SpatialWorld::With(SpatialObject extra) const {
  std::vector<SpatialObject> objects = objects_;
  objects.push_back(std::move(extra));
  return SpatialWorld(std::move(objects));
}

long long SpatialWorld::Candidates(const Box3& box_W, std::vector<std::pair<int, int>>* out) const {
  return tree_.Query(box_W,
                     [&](int item) { out->push_back(entries_[static_cast<std::size_t>(item)]); });
}

SpatialWorld BuildSceneWorld(const SceneModel& scene, const ScenePoses& poses,
                             const WorldOptions& options) {
  std::vector<SpatialObject> objects;
  if (options.table) {
    objects.push_back(
        BoxObject("TABLE", ObjectKind::kTable, scene.table.size, scene.table.X_T_box()));
  }
  if (options.vise && scene.vise) {
    const Vise& v = *scene.vise;
    const RigidTransform X_TV = v.X_TV(poses.vise_angle);
    objects.push_back(BoxObject("VISE-JAW+", ObjectKind::kViseJaw, v.jaw_size,
                                X_TV * v.X_V_jaw(+1, poses.vise_opening)));
    objects.push_back(BoxObject("VISE-JAW-", ObjectKind::kViseJaw, v.jaw_size,
                                X_TV * v.X_V_jaw(-1, poses.vise_opening)));
    objects.push_back(BoxObject("VISE-PEDESTAL", ObjectKind::kVisePedestal, v.pedestal_size,
                                RigidTransform(v.pedestal_center_T)));
  }
  if (options.fixtures) {
    for (const Fixture& f : scene.fixtures) {
      objects.push_back(BoxObject(f.name, ObjectKind::kFixture, f.size, f.X_TF));
    }
  }
  for (std::size_t p = 0; p < scene.parts.size(); ++p) {
    if (p >= poses.placed.size() || !poses.placed[p]) continue;
    bool excluded = false;
    for (int e : options.exclude_parts) excluded = excluded || e == static_cast<int>(p);
    if (excluded) continue;
    objects.push_back(PartObject(scene.parts[p], poses.X_WP[p], static_cast<int>(p)));
  }
  return SpatialWorld(std::move(objects));
}

}  // namespace lama::spatial
