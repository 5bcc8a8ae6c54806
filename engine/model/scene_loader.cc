// Scene files: parts, materials, workcell, placements (docs/scenes.md).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "engine/common/text.h"
#include "engine/common/units.h"
#include "engine/constraints/placement.h"
#include "engine/model/loader.h"

namespace lama {
namespace {

using yaml::Document;

std::vector<std::string> GetNameList(const Document& doc, const YAML::Node& node,
                                     std::string_view what) {
  std::vector<std::string> out;
  if (!node.IsDefined()) return out;
  if (!node.IsSequence()) doc.Fail(node, std::string(what) + ": expected a list of names");
  for (const auto& item : node) out.push_back(yaml::GetName(doc, item, what));
  return out;
}

std::string FeatureList(PrimitiveType type) {
  std::string out;
  for (FeatureKind k : FeatureKindsOf(type)) {
    if (!out.empty()) out += ", ";
    out += ToString(k);
  }
  return out;
}

// Resolves a feature name for a primitive, with a located error naming what it has.
Feature ResolveFeature(const sexpr::Node& feature_node, const Primitive& prim,
                       const std::string& owner) {
  if (!feature_node.IsSymbol()) {
    throw InputError(feature_node.loc, "expected a feature name after " + owner);
  }
  std::optional<FeatureKind> kind = FeatureKindFromString(feature_node.text);
  std::optional<Feature> f;
  if (kind) f = GetFeature(prim, *kind);
  if (!f) {
    throw InputError(feature_node.loc, "unknown feature " + feature_node.text + " of " + owner +
                                           " (a " + std::string(ToString(prim.type)) + " has " +
                                           FeatureList(prim.type) + ")");
  }
  return *f;
}

// The feature of a component with its frame expressed in the part frame P.
Feature FeatureInPart(const sexpr::Node& feature_node, const Component& c) {
  Feature f = ResolveFeature(feature_node, c.primitive, c.name);
  f.X_CF = c.X_PC * f.X_CF;
  return f;
}

// Builds placement constraints from S-expressions. `resolve` maps a feature reference (a list)
// to (feature in the related/base frame, is_related).
struct ResolvedRef {
  Feature feature;  // X_CF is the feature frame in the frame of the object it belongs to
  bool related = false;
  int base_component = -1;  // for component placement: which component the base feature is on
};

template <typename Resolve>
std::vector<PlacementConstraint> ParseConstraints(const Document& doc, const YAML::Node& list,
                                                  Resolve resolve, int* first_base) {
  std::vector<PlacementConstraint> out;
  if (!list.IsSequence() || list.size() == 0) {
    doc.Fail(list,
             "constraints: expected a list of constraints such as "
             "\"(AGAINST (A BOTTOM) (B TOP))\"");
  }
  for (const auto& item : list) {
    sexpr::Node form = yaml::ReadSexpr(doc, item);
    if (!form.IsList() || form.size() == 0 || !form[0].IsSymbol()) {
      throw InputError(form.loc, "expected a constraint such as (AGAINST (A BOTTOM) (B TOP))");
    }
    PlacementConstraint c;
    if (!PlacementRelationFromString(form[0].text, &c.relation)) {
      throw InputError(form[0].loc,
                       "unknown constraint " + form[0].text +
                           " for placing (known here: AGAINST, ALIGNED, ALIGNED+, ALIGNED-, "
                           "FACING+, FACING-)");
    }
    if (form.size() != 3) {
      throw InputError(form.loc, form[0].text + " takes two features, e.g. (" + form[0].text +
                                     " (A BOTTOM) (B TOP))");
    }
    ResolvedRef a = resolve(form[1]);
    ResolvedRef b = resolve(form[2]);
    if (a.related == b.related) {
      throw InputError(form.loc, a.related
                                     ? "both features belong to the object being placed; one must "
                                       "be on something already placed"
                                     : "neither feature belongs to the object being placed");
    }
    if (!a.related) std::swap(a, b);
    c.related = a.feature;
    c.base = b.feature;
    if (*first_base < 0) *first_base = b.base_component;
    c.loc = form.loc;
    c.text = form.ToString();
    out.push_back(std::move(c));
  }
  return out;
}

// The base feature's frame expressed in the frame of `base_component`'s reference: callers
// pass features already expressed in the solving frame.

std::string G(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v + 0.0);
  return buf;
}

void CheckHoleFitsHost(const Document& doc, const YAML::Node& where, const Component& hole,
                       const Component& host) {
  if (const std::string bad = HoleOutsideHost(hole, host); !bad.empty()) doc.Fail(where, bad);
}

// A chamfer's length (a cylinder's or a hole mouth's): 0 or more and less than the radius.
double GetChamfer(const Document& doc, const YAML::Node& node, const std::string& what,
                  double radius) {
  const double c = yaml::GetLength(doc, node, what);
  if (!(c >= 0)) doc.Fail(node, what + ": expected a length of 0 or more, got " + G(c));
  if (c >= radius)
    doc.Fail(node, what + ": expected less than the radius " + G(radius) + ", got " + G(c));
  return c;
}

Component ParseComponentShape(const Document& doc, const YAML::Node& node) {
  yaml::CheckKeys(doc, node, "component",
                  {"name", "aliases", "type", "size", "radius", "length", "sides", "chamfer",
                   "mouth_chamfer", "material", "link", "constraints", "note"});
  Component c;
  c.loc = doc.Where(node);
  c.name = yaml::GetName(doc, yaml::Required(doc, node, "name", "component"), "component name");
  c.aliases = GetNameList(doc, yaml::Optional(node, "aliases"), "component aliases");
  const YAML::Node type_node = yaml::Required(doc, node, "type", "component " + c.name);
  const std::string type_name = ToLower(yaml::GetString(doc, type_node, "type"));
  std::optional<PrimitiveType> type = PrimitiveTypeFromString(type_name);
  if (!type) {
    doc.Fail(type_node, "unknown primitive type '" + type_node.Scalar() + "' for component " +
                            c.name + " (expected cuboid, cylinder, cuboid-hole or cylinder-hole)");
  }
  c.primitive.type = *type;
  if (c.primitive.is_cylindrical()) {
    for (const char* bad : {"size"}) {
      if (node[bad])
        doc.Fail(node[bad],
                 std::string(bad) + " is for cuboids; a " + type_name + " takes radius and length");
    }
    const YAML::Node r = yaml::Required(doc, node, "radius", "component " + c.name);
    const YAML::Node l = yaml::Required(doc, node, "length", "component " + c.name);
    c.primitive.radius = yaml::GetPositiveLength(doc, r, "radius of " + c.name);
    c.primitive.length = yaml::GetPositiveLength(doc, l, "length of " + c.name);
    c.primitive.size = {2 * c.primitive.radius, 2 * c.primitive.radius, c.primitive.length};
    if (YAML::Node s = node["sides"]) {
      c.primitive.sides = yaml::GetInt(doc, s, "sides of " + c.name, 3, 4096);
    }
    if (YAML::Node ch = node["chamfer"]) {
      if (c.primitive.type != PrimitiveType::kCylinder)
        doc.Fail(ch, "chamfer is for solid cylinders; " + c.name + " is a " + type_name);
      c.primitive.chamfer = GetChamfer(doc, ch, "chamfer of " + c.name, c.primitive.radius);
      if (2 * c.primitive.chamfer >= c.primitive.length)
        doc.Fail(ch, "chamfer of " + c.name + ": expected less than half the length " +
                         G(c.primitive.length / 2) + ", got " + G(c.primitive.chamfer));
    }
    if (YAML::Node mc = node["mouth_chamfer"]) {
      if (c.primitive.type != PrimitiveType::kCylinderHole)
        doc.Fail(mc, "mouth_chamfer is for cylinder-holes; " + c.name + " is a " + type_name +
                         (c.primitive.type == PrimitiveType::kCylinder
                              ? " (a solid cylinder takes chamfer)"
                              : ""));
      // {size: C, at: [z, ...]} or C. (Assigning to a YAML::Node would overwrite what it refers
      // to, so the size's node is chosen once.)
      if (mc.IsMap()) yaml::CheckKeys(doc, mc, "mouth_chamfer of " + c.name, {"size", "at"});
      const YAML::Node size =
          mc.IsMap() ? yaml::Required(doc, mc, "size", "mouth_chamfer of " + c.name) : mc;
      if (mc.IsMap()) {
        const YAML::Node at = yaml::Required(doc, mc, "at", "mouth_chamfer of " + c.name);
        if (!at.IsSequence() || at.size() == 0)
          doc.Fail(at, "mouth_chamfer of " + c.name +
                           ": at: expected a list of places along the hole's axis, e.g. [-0.2345]");
        for (const YAML::Node& z : at)
          c.primitive.mouth_chamfer_at.push_back(
              yaml::GetLength(doc, z, "place of a chamfered mouth of " + c.name));
      }
      c.primitive.mouth_chamfer =
          GetChamfer(doc, size, "mouth_chamfer of " + c.name, c.primitive.radius);
    }
  } else {
    for (const char* bad : {"radius", "length", "sides", "chamfer", "mouth_chamfer"}) {
      if (node[bad])
        doc.Fail(node[bad],
                 std::string(bad) + " is for cylinders; a " + type_name + " takes size: [x, y, z]");
    }
    const YAML::Node s = yaml::Required(doc, node, "size", "component " + c.name);
    if (!s.IsSequence() || s.size() != 3) {
      doc.Fail(s, "size of " + c.name + ": expected a list of three lengths [x, y, z]");
    }
    const char* axes[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
      c.primitive.size[static_cast<Eigen::Index>(i)] =
          yaml::GetPositiveLength(doc, s[i], std::string("size ") + axes[i] + " of " + c.name);
    }
  }
  if (YAML::Node m = node["material"]) {
    c.material = yaml::GetMaterial(doc, m, "material");
    c.material_loc = doc.Where(m);
  }
  return c;
}

Part ParsePart(const Document& doc, const YAML::Node& node) {
  yaml::CheckKeys(doc, node, "part", {"name", "aliases", "material", "components", "note"});
  Part part;
  part.loc = doc.Where(node);
  part.name = yaml::GetName(doc, yaml::Required(doc, node, "name", "part"), "part name");
  part.aliases = GetNameList(doc, yaml::Optional(node, "aliases"), "part aliases");
  if (YAML::Node m = node["material"]) {
    part.material = yaml::GetMaterial(doc, m, "material");
    part.material_loc = doc.Where(m);
  }
  const YAML::Node comps = yaml::Required(doc, node, "components", "part " + part.name);
  if (!comps.IsSequence() || comps.size() == 0) {
    doc.Fail(comps, "components of " + part.name + ": expected a non-empty list");
  }
  std::vector<YAML::Node> comp_nodes;
  for (const auto& cn : comps) comp_nodes.push_back(cn);

  // Names first, so that a link to a component defined later gets a precise message.
  std::map<std::string, std::size_t> all_names;
  for (std::size_t i = 0; i < comp_nodes.size(); ++i) {
    if (!comp_nodes[i].IsMap()) doc.Fail(comp_nodes[i], "component: expected a mapping");
    YAML::Node nn = comp_nodes[i]["name"];
    if (!nn) continue;
    const std::string n = yaml::GetName(doc, nn, "component name");
    std::vector<std::string> names = {n};
    for (const std::string& a : GetNameList(doc, comp_nodes[i]["aliases"], "component aliases")) {
      names.push_back(a);
    }
    for (const std::string& name : names) {
      auto [it, inserted] = all_names.emplace(name, i);
      if (!inserted) {
        doc.Fail(nn, "duplicate component name " + name + " in part " + part.name +
                         " (also defined at " + doc.Where(comp_nodes[it->second]).ToString() + ")");
      }
    }
  }

  for (std::size_t i = 0; i < comp_nodes.size(); ++i) {
    const YAML::Node& cn = comp_nodes[i];
    Component c = ParseComponentShape(doc, cn);
    const YAML::Node link = cn["link"];
    const YAML::Node cons = cn["constraints"];
    if (link && cons)
      doc.Fail(cons, "component " + c.name + ": give link or constraints, not both");
    if (i == 0) {
      if (link || cons) {
        doc.Fail(link ? link : cons,
                 "component " + c.name +
                     " is the part's root (its frame is the part frame); "
                     "it cannot be placed relative to another component - list that one first");
      }
      if (c.primitive.is_hole()) {
        doc.Fail(cn, "the first component of " + part.name +
                         " is a hole; a part must start "
                         "with a solid component that holes are cut from");
      }
      part.components.push_back(std::move(c));
      part.UpdatePoses();
      continue;
    }
    if (!link && !cons) {
      doc.Fail(cn, "component " + c.name +
                       " is not placed: give link: {to: COMPONENT, offset: "
                       "[x, y, z], angles: [a, b, c]} or constraints: [...]");
    }
    auto find_placed = [&](const sexpr::Node* sym, const YAML::Node& ynode,
                           const std::string& target) -> int {
      const int idx = part.FindComponent(target);
      if (idx >= 0) return idx;
      std::string msg;
      auto later = all_names.find(target);
      if (target == c.name || (later != all_names.end() && later->second == i)) {
        msg = "component " + c.name + " cannot be placed relative to itself";
      } else if (later != all_names.end()) {
        msg = "component " + target + " is defined later in " + part.name + "; list it before " +
              c.name + ", which is placed relative to it";
      } else {
        std::string known;
        for (const Component& k : part.components) known += (known.empty() ? "" : ", ") + k.name;
        msg = "link to a component that does not exist: " + target + " (part " + part.name +
              " has " + known + " so far)";
      }
      if (sym != nullptr) throw InputError(sym->loc, msg);
      doc.Fail(ynode, msg);
    };
    if (link) {
      yaml::CheckKeys(doc, link, "link", {"to", "offset", "angles"});
      const YAML::Node to = yaml::Required(doc, link, "to", "link of " + c.name);
      const std::string target = yaml::GetName(doc, to, "link target");
      c.parent = find_placed(nullptr, to, target);
      Eigen::Vector3d offset = Eigen::Vector3d::Zero();
      Eigen::Vector3d angles = Eigen::Vector3d::Zero();
      if (YAML::Node o = link["offset"]) offset = yaml::GetLengthVector(doc, o, "offset");
      if (YAML::Node a = link["angles"]) angles = yaml::GetAngleVector(doc, a, "angles");
      c.X_parent_C = RigidTransform::FromAnglesOffset(angles, offset);
    } else {
      // Constraints between this component's features and those already placed, solved in P.
      const Primitive& prim = c.primitive;
      auto resolve = [&](const sexpr::Node& ref) -> ResolvedRef {
        if (!ref.IsList() || ref.size() != 2 || !ref[0].IsSymbol()) {
          throw InputError(ref.loc,
                           "expected a feature reference (COMPONENT FEATURE), e.g. "
                           "(BAR TOP)");
        }
        ResolvedRef out;
        if (c.HasName(ref[0].text)) {
          out.related = true;
          out.feature = ResolveFeature(ref[1], prim, c.name);
          return out;
        }
        const int idx = find_placed(&ref[0], cons, ref[0].text);
        out.feature = FeatureInPart(ref[1], part.component(idx));
        out.base_component = idx;
        return out;
      };
      int first_base = -1;
      std::vector<PlacementConstraint> pcs = ParseConstraints(doc, cons, resolve, &first_base);
      c.parent = first_base;
      const RigidTransform X_P_parent = part.component(c.parent).X_PC;
      // Free degrees of freedom are completed towards the parent's frame (III.2.5).
      PlacementResult r = SolvePlacement(pcs, X_P_parent);
      if (!r.ok) throw InputError(r.where, "cannot place " + c.name + ": " + r.message);
      c.X_parent_C = X_P_parent.inverse() * r.X_BO;
    }
    part.components.push_back(std::move(c));
    part.UpdatePoses();
    const Component& added = part.components.back();
    if (added.primitive.is_hole()) {
      CheckHoleFitsHost(doc, cn, added, part.component(added.parent));
    }
  }
  // A mouth chamfer needs the host's other holes, which may come later in the list.
  for (std::size_t i = 0; i < comp_nodes.size(); ++i) {
    const Component& c = part.components[i];
    const double mc = c.primitive.mouth_chamfer;
    if (mc <= 0) continue;
    const YAML::Node where = comp_nodes[i]["mouth_chamfer"];
    const std::vector<HoleMouth> all = InnerMouths(part, static_cast<int>(i));
    if (all.empty()) {
      doc.Fail(where, "mouth_chamfer of " + c.name +
                          ": the hole opens into no other hole of its host (a mouth chamfer is "
                          "for a bore that opens into a cavity; the hole's own ends stay sharp)");
    }
    std::string places;
    for (const HoleMouth& m : all) places += (places.empty() ? "" : ", ") + G(m.z);
    for (std::size_t k = 0; k < c.primitive.mouth_chamfer_at.size(); ++k) {
      const double z = c.primitive.mouth_chamfer_at[k];
      bool found = false;
      for (const HoleMouth& m : all) found = found || std::abs(m.z - z) <= kMouthMatch;
      if (!found)
        doc.Fail(where["at"][k], "mouth_chamfer of " + c.name + ": no mouth at z " + G(z) +
                                     " of the hole (its mouths are at " + places + ")");
    }
    for (const HoleMouth& m : ChamferedMouths(part, static_cast<int>(i))) {
      if (mc >= m.bore)
        doc.Fail(where, "mouth_chamfer of " + c.name + ": expected less than the bore it opens " +
                            G(m.bore) + " long (at z " + G(m.z) + " of the hole), got " + G(mc));
    }
  }
  return part;
}

struct SceneBuilder {
  SceneModel scene;
  bool table_given = false;
  bool friction_default_given = false;
  std::set<std::string> visiting;  // include cycle detection (canonical paths)
  std::set<std::string> loaded;    // files already included: a second include is a no-op
  int depth = 0;
};

void ParseMaterials(const Document& doc, const YAML::Node& node, SceneBuilder* b) {
  if (!node.IsMap()) doc.Fail(node, "materials: expected a mapping from names to {density: ...}");
  for (const auto& kv : node) {
    Material m;
    m.name = yaml::GetMaterial(doc, kv.first, "material name");
    m.loc = doc.Where(kv.first);
    yaml::CheckKeys(doc, kv.second, "material " + m.name, {"density", "note"});
    const YAML::Node d = yaml::Required(doc, kv.second, "density", "material " + m.name);
    m.density_g_cm3 = yaml::GetNumber(doc, d, "density (g/cm^3)");
    if (!(m.density_g_cm3 > 0)) doc.Fail(d, "density of " + m.name + " must be positive (g/cm^3)");
    if (const Material* prev = b->scene.FindMaterial(m.name)) {
      doc.Fail(kv.first,
               "duplicate material " + m.name + " (also defined at " + prev->loc.ToString() + ")");
    }
    b->scene.materials.push_back(m);
  }
}

void ParseFriction(const Document& doc, const YAML::Node& node, SceneBuilder* b) {
  yaml::CheckKeys(doc, node, "friction", {"default", "pairs"});
  if (YAML::Node d = node["default"]) {
    b->scene.default_friction = yaml::GetNonNegative(doc, d, "default friction");
    b->friction_default_given = true;
  }
  if (YAML::Node pairs = node["pairs"]) {
    if (!pairs.IsSequence()) doc.Fail(pairs, "friction pairs: expected a list of [a, b, mu]");
    for (const auto& p : pairs) {
      if (!p.IsSequence() || p.size() != 3) {
        doc.Fail(p, "friction pair: expected [material, material, coefficient]");
      }
      FrictionPair f;
      f.a = yaml::GetMaterial(doc, p[0], "material");
      f.b = yaml::GetMaterial(doc, p[1], "material");
      f.mu = yaml::GetNonNegative(doc, p[2], "friction coefficient");
      f.loc = doc.Where(p);
      b->scene.friction.push_back(f);
    }
  }
}

RigidTransform ParsePose(const Document& doc, const YAML::Node& node) {
  yaml::CheckKeys(doc, node, "pose", {"position", "angles"});
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (YAML::Node pn = node["position"]) p = yaml::GetLengthVector(doc, pn, "position");
  if (YAML::Node an = node["angles"]) a = yaml::GetAngleVector(doc, an, "angles");
  return RigidTransform::FromAnglesOffset(a, p);
}

void ParseWorkcell(const Document& doc, const YAML::Node& node, SceneBuilder* b) {
  yaml::CheckKeys(doc, node, "workcell", {"table", "vise", "fixtures", "hand", "note"});
  if (YAML::Node t = node["table"]) {
    yaml::CheckKeys(doc, t, "table", {"size", "material", "note"});
    b->scene.table.size =
        yaml::GetPositiveSize(doc, yaml::Required(doc, t, "size", "table"), "table size");
    if (YAML::Node m = t["material"])
      b->scene.table.material = yaml::GetMaterial(doc, m, "material");
    b->table_given = true;
  }
  if (YAML::Node v = node["vise"]) {
    yaml::CheckKeys(doc, v, "vise",
                    {"pivot", "angle", "opening", "jaw", "pedestal", "material", "note"});
    Vise vise;
    vise.loc = doc.Where(v);
    vise.pivot_T =
        yaml::GetLengthVector(doc, yaml::Required(doc, v, "pivot", "vise"), "vise pivot");
    if (YAML::Node a = v["angle"]) {
      vise.angle = yaml::GetAngle(doc, a, "vise angle");
      vise.angle_loc = doc.Where(a);
    }
    if (YAML::Node o = v["opening"]) {
      vise.opening = yaml::GetLength(doc, o, "vise opening");
      vise.opening_loc = doc.Where(o);
      if (vise.opening < 0) doc.Fail(o, "vise opening must not be negative");
    }
    // The jaws are placed by the vise's angle and opening; only the pedestal has a center.
    const YAML::Node jaw = yaml::Required(doc, v, "jaw", "vise");
    yaml::CheckKeys(doc, jaw, "vise jaw", {"size", "note"});
    vise.jaw_size =
        yaml::GetPositiveSize(doc, yaml::Required(doc, jaw, "size", "vise jaw"), "vise jaw size");
    const YAML::Node ped = yaml::Required(doc, v, "pedestal", "vise");
    yaml::CheckKeys(doc, ped, "vise pedestal", {"size", "center", "note"});
    vise.pedestal_size = yaml::GetPositiveSize(
        doc, yaml::Required(doc, ped, "size", "vise pedestal"), "vise pedestal size");
    vise.pedestal_center_T =
        yaml::GetLengthVector(doc, yaml::Required(doc, ped, "center", "vise pedestal"), "center");
    if (YAML::Node m = v["material"]) vise.material = yaml::GetMaterial(doc, m, "material");
    b->scene.vise = vise;
  }
  if (YAML::Node fx = node["fixtures"]) {
    if (!fx.IsSequence()) doc.Fail(fx, "fixtures: expected a list of blocks");
    for (const auto& f : fx) {
      yaml::CheckKeys(doc, f, "fixture", {"name", "size", "pose", "material", "note"});
      Fixture fixture;
      fixture.loc = doc.Where(f);
      fixture.name = yaml::GetName(doc, yaml::Required(doc, f, "name", "fixture"), "fixture name");
      for (const Fixture& other : b->scene.fixtures) {
        if (other.name == fixture.name) {
          doc.Fail(f["name"], "duplicate fixture name " + fixture.name + " (also defined at " +
                                  other.loc.ToString() + ")");
        }
      }
      fixture.size = yaml::GetPositiveSize(
          doc, yaml::Required(doc, f, "size", "fixture " + fixture.name), "fixture size");
      fixture.X_TF = ParsePose(doc, yaml::Required(doc, f, "pose", "fixture " + fixture.name));
      if (YAML::Node m = f["material"]) fixture.material = yaml::GetMaterial(doc, m, "material");
      b->scene.fixtures.push_back(fixture);
    }
  }
  if (YAML::Node h = node["hand"]) {
    yaml::CheckKeys(doc, h, "hand", {"position", "angle", "opening", "note"});
    const YAML::Node position = yaml::Required(doc, h, "position", "hand");
    b->scene.hand.position_T = yaml::GetLengthVector(doc, position, "hand position");
    b->scene.hand.position_loc = doc.Where(position);
    if (YAML::Node a = h["angle"]) {
      b->scene.hand.angle = yaml::GetAngle(doc, a, "hand angle");
      b->scene.hand.angle_loc = doc.Where(a);
    }
    if (YAML::Node o = h["opening"]) {
      b->scene.hand.opening = yaml::GetNonNegative(doc, o, "hand opening");
      b->scene.hand.opening_loc = doc.Where(o);
    }
    b->scene.hand.given = true;
  }
}

void ParsePlacements(const Document& doc, const YAML::Node& node, SceneBuilder* b) {
  if (!node.IsSequence()) doc.Fail(node, "placements: expected a list");
  for (const auto& pn : node) {
    yaml::CheckKeys(
        doc, pn, "placement",
        {"part", "frame", "pose", "constraints", "near", "angles", "uncertainty", "note"});
    Placement pl;
    pl.loc = doc.Where(pn);
    const YAML::Node part_node = yaml::Required(doc, pn, "part", "placement");
    const std::string part_name = yaml::GetName(doc, part_node, "part");
    pl.part = b->scene.FindPart(part_name);
    if (pl.part < 0) {
      std::string known;
      for (const Part& p : b->scene.parts) known += (known.empty() ? "" : ", ") + p.name;
      doc.Fail(part_node, "placement of unknown part " + part_name + " (the scene has " +
                              (known.empty() ? std::string("no parts") : known) + ")");
    }
    if (const Placement* prev = b->scene.PlacementOf(pl.part)) {
      doc.Fail(part_node,
               "part " + part_name + " is placed twice (also at " + prev->loc.ToString() + ")");
    }
    if (YAML::Node f = pn["frame"]) {
      const std::string frame = yaml::GetName(doc, f, "frame");
      if (frame == "TABLE")
        pl.frame = PlacementFrame::kTable;
      else if (frame == "VISE")
        pl.frame = PlacementFrame::kVise;
      else if (frame == "HAND")
        pl.frame = PlacementFrame::kHand;
      else
        doc.Fail(f, "frame: expected TABLE, VISE or HAND, got " + frame);
    }
    const YAML::Node pose = pn["pose"];
    const YAML::Node cons = pn["constraints"];
    if (pose && cons) doc.Fail(cons, "placement: give pose or constraints, not both");
    if (!pose && !cons) doc.Fail(pn, "placement of " + part_name + ": give pose or constraints");
    const Part& part = b->scene.part(pl.part);
    if (pose) {
      pl.X_FP = ParsePose(doc, pose);
    } else {
      if (pl.frame != PlacementFrame::kTable) {
        doc.Fail(cons,
                 "placement by constraints is supported in the TABLE frame; give a pose "
                 "in the " +
                     std::string(ToString(pl.frame)) + " frame");
      }
      Primitive table_box = Primitive::Cuboid(b->scene.table.size.x(), b->scene.table.size.y(),
                                              b->scene.table.size.z());
      auto resolve = [&](const sexpr::Node& ref) -> ResolvedRef {
        if (!ref.IsList() || (ref.size() != 2 && ref.size() != 3) || !ref[0].IsSymbol()) {
          throw InputError(ref.loc,
                           "expected a feature reference (PART FEATURE), (PART "
                           "COMPONENT FEATURE) or (TABLE TOP)");
        }
        ResolvedRef out;
        if (ref[0].text == "TABLE") {
          if (ref.size() != 2) throw InputError(ref.loc, "expected (TABLE FEATURE)");
          Feature f = ResolveFeature(ref[1], table_box, "TABLE");
          f.X_CF = b->scene.table.X_T_box() * f.X_CF;
          out.feature = f;
          out.base_component = 0;
          return out;
        }
        if (!part.HasName(ref[0].text)) {
          throw InputError(ref[0].loc, "unknown object " + ref[0].text + " (expected " + part.name +
                                           " or TABLE)");
        }
        int comp = 0;
        const sexpr::Node* feature = &ref[1];
        if (ref.size() == 3) {
          if (!ref[1].IsSymbol() || (comp = part.FindComponent(ref[1].text)) < 0) {
            throw InputError(ref[1].loc,
                             "unknown component " + ref[1].ToString() + " of " + part.name);
          }
          feature = &ref[2];
        }
        out.feature = FeatureInPart(*feature, part.component(comp));
        out.related = true;
        return out;
      };
      int first_base = -1;
      std::vector<PlacementConstraint> pcs = ParseConstraints(doc, cons, resolve, &first_base);
      Eigen::Vector3d near = Eigen::Vector3d::Zero();
      Eigen::Vector3d angles = Eigen::Vector3d::Zero();
      if (YAML::Node n = pn["near"]) near = yaml::GetLengthVector(doc, n, "near");
      if (YAML::Node a = pn["angles"]) angles = yaml::GetAngleVector(doc, a, "angles");
      PlacementResult r = SolvePlacement(pcs, RigidTransform::FromAnglesOffset(angles, near));
      if (!r.ok) throw InputError(r.where, "cannot place " + part.name + ": " + r.message);
      pl.X_FP = r.X_BO;
      for (const PlacementConstraint& c : pcs) pl.constraints.push_back(c.text);
    }
    if (YAML::Node u = pn["uncertainty"]) {
      yaml::CheckKeys(doc, u, "uncertainty", {"position", "z", "angle"});
      if (YAML::Node p = u["position"]) {
        pl.uncertainty.position_radius = yaml::GetLength(doc, p, "position uncertainty");
        if (pl.uncertainty.position_radius < 0)
          doc.Fail(p, "position uncertainty must not be negative");
      }
      if (YAML::Node z = u["z"]) {
        pl.uncertainty.z = yaml::GetLength(doc, z, "z uncertainty");
        if (pl.uncertainty.z < 0) doc.Fail(z, "z uncertainty must not be negative");
      }
      if (YAML::Node a = u["angle"]) {
        pl.uncertainty.angle = yaml::GetAngle(doc, a, "angle uncertainty");
        if (pl.uncertainty.angle < 0 || pl.uncertainty.angle > kPi) {
          doc.Fail(a, "angle uncertainty must be between 0 and pi");
        }
      }
    }
    b->scene.placements.push_back(pl);
  }
}

void LoadSceneInto(const Document& doc, SceneBuilder* b);

void LoadIncludes(const Document& doc, const YAML::Node& node, SceneBuilder* b) {
  std::vector<YAML::Node> items;
  if (node.IsScalar()) {
    items.push_back(node);
  } else if (node.IsSequence()) {
    for (const auto& i : node) items.push_back(i);
  } else {
    doc.Fail(node, "include: expected a file name or a list of file names");
  }
  for (const YAML::Node& item : items) {
    const std::string rel = yaml::GetString(doc, item, "include");
    const std::filesystem::path path = doc.Resolve(rel);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      doc.Fail(item, "included file does not exist: " + path.string());
    }
    if (std::filesystem::is_directory(path, ec)) {
      doc.Fail(item, "include: " + path.string() + " is a directory, expected a YAML file");
    }
    const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
    if (b->visiting.count(canonical) != 0) {
      doc.Fail(item, "include cycle: " + doc.path + " includes " + path.string() +
                         ", which is already being read (it includes this file, directly or "
                         "through others)");
    }
    if (b->depth > 16) doc.Fail(item, "includes nested more than 16 deep");
    if (!b->loaded.insert(canonical).second) continue;  // included already (like #pragma once)
    Document sub = yaml::LoadFile(path.string());
    b->visiting.insert(canonical);
    ++b->depth;
    LoadSceneInto(sub, b);
    --b->depth;
    b->visiting.erase(canonical);
  }
}

void CheckMaterial(const Document& doc, const SceneModel& scene, const std::string& name,
                   const SourceLocation& where, const std::string& owner) {
  if (name.empty()) return;
  if (scene.FindMaterial(name) == nullptr) {
    std::string known;
    for (const Material& m : scene.materials) known += (known.empty() ? "" : ", ") + m.name;
    (void)doc;
    throw InputError(where, "unknown material '" + name + "' for " + owner +
                                " (known: " + (known.empty() ? std::string("none") : known) + ")");
  }
}

void LoadSceneInto(const Document& doc, SceneBuilder* b) {
  yaml::CheckKeys(doc, doc.root, "scene",
                  {"lama", "units", "name", "note", "include", "materials", "friction", "parts",
                   "workcell", "placements"});
  if (YAML::Node inc = doc.root["include"]) LoadIncludes(doc, inc, b);
  if (YAML::Node m = doc.root["materials"]) ParseMaterials(doc, m, b);
  if (YAML::Node f = doc.root["friction"]) ParseFriction(doc, f, b);
  if (YAML::Node parts = doc.root["parts"]) {
    if (!parts.IsSequence()) doc.Fail(parts, "parts: expected a list of parts");
    for (const auto& pn : parts) {
      Part part = ParsePart(doc, pn);
      for (const std::string& n : [&] {
             std::vector<std::string> all = {part.name};
             all.insert(all.end(), part.aliases.begin(), part.aliases.end());
             return all;
           }()) {
        const int prev = b->scene.FindPart(n);
        if (prev >= 0) {
          doc.Fail(pn["name"], "duplicate part name " + n + " (also defined at " +
                                   b->scene.part(prev).loc.ToString() + ")");
        }
      }
      b->scene.parts.push_back(std::move(part));
    }
  }
  if (YAML::Node w = doc.root["workcell"]) ParseWorkcell(doc, w, b);
  if (YAML::Node p = doc.root["placements"]) ParsePlacements(doc, p, b);
}

void FinishScene(SceneBuilder* b) {
  SceneModel& s = b->scene;
  for (const Part& p : s.parts) {
    if (p.material.empty()) {
      for (const Component& c : p.components) {
        if (c.material.empty()) {
          throw InputError(c.loc, "component " + c.name + " of " + p.name +
                                      " has no material (give the part or the component one)");
        }
      }
    }
    CheckMaterial({}, s, p.material, p.material_loc.line > 0 ? p.material_loc : p.loc,
                  "part " + p.name);
    for (const Component& c : p.components) {
      CheckMaterial({}, s, c.material, c.material_loc.line > 0 ? c.material_loc : c.loc,
                    "component " + c.name);
    }
  }
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const Part& p = s.parts[i];
    const MassProperties m = s.PartMass(static_cast<int>(i));
    double solids_kg = 0.0;  // without the holes
    for (const Component& c : p.components) {
      if (!c.primitive.is_hole())
        solids_kg += PrimitiveMass(c.primitive, s.Density(p.MaterialOf(c))).mass_kg;
    }
    // Overlapping holes are integrated on a grid (HoleOverlapCorrection: the piston to 0.1 %, but
    // a cell's width at each edge where holes meet): a part left with less than 1 % of its solids'
    // mass is taken to have none (a real part that thin is a sheet, not a solid with holes).
    if (!(m.mass_kg > 1e-2 * solids_kg) || !std::isfinite(m.mass_kg) ||
        !m.inertia_com_P.allFinite()) {
      throw InputError(p.loc, fmt::format("part {} has no material left: its holes remove all "
                                          "but {:.3g} g of its components' {:.3g} g; make the "
                                          "holes smaller or fewer",
                                          p.name, 1000 * m.mass_kg, 1000 * solids_kg));
    }
  }
  CheckMaterial({}, s, s.table.material, SourceLocation{s.file, 0, 0}, "the table");
  if (s.vise) CheckMaterial({}, s, s.vise->material, s.vise->loc, "the vise");
  for (const Fixture& f : s.fixtures) CheckMaterial({}, s, f.material, f.loc, "fixture " + f.name);
  for (const FrictionPair& f : s.friction) {
    CheckMaterial({}, s, f.a, f.loc, "a friction pair");
    CheckMaterial({}, s, f.b, f.loc, "a friction pair");
  }
  for (const Placement& pl : s.placements) {
    if (pl.frame == PlacementFrame::kVise && !s.vise) {
      throw InputError(pl.loc, "part placed in the VISE frame, but the scene has no vise");
    }
  }
}

}  // namespace

SceneModel LoadScene(const std::string& path) {
  yaml::Document doc = yaml::LoadFile(path);
  SceneBuilder b;
  b.scene.file = path;
  std::error_code ec;
  b.visiting.insert(std::filesystem::weakly_canonical(path, ec).string());
  LoadSceneInto(doc, &b);
  FinishScene(&b);
  return b.scene;
}

SceneModel LoadSceneText(const std::string& text, const std::string& name, const std::string& dir) {
  yaml::Document doc = yaml::LoadText(text, name, dir);
  SceneBuilder b;
  b.scene.file = name;
  LoadSceneInto(doc, &b);
  FinishScene(&b);
  return b.scene;
}

namespace scene_detail {
// Exposed for the scenario loader: loads a scene from an already-parsed document.
SceneModel LoadSceneDocument(const yaml::Document& doc) {
  SceneBuilder b;
  b.scene.file = doc.path;
  LoadSceneInto(doc, &b);
  FinishScene(&b);
  return b.scene;
}
}  // namespace scene_detail

}  // namespace lama
