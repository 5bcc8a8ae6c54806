#include "engine/constraints/constraint_expr.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"

namespace lama::constraints {
namespace {

bool NameIs(const std::string& name, const std::vector<std::string>& aliases, std::string_view u) {
  if (name == u) return true;
  return std::find(aliases.begin(), aliases.end(), u) != aliases.end();
}

NamedThing BoxThing(std::string name, const Eigen::Vector3d& size, const RigidTransform& X_WC,
                    const RigidTransform& X_W_base) {
  NamedThing t;
  t.name = name;
  t.X_W_base = X_W_base;
  t.components.push_back(
      {std::move(name), {}, Primitive::Cuboid(size.x(), size.y(), size.z()), X_WC});
  return t;
}

NamedThing PartThing(const Part& part, int index, const RigidTransform& X_WP) {
  NamedThing t;
  t.name = part.name;
  t.aliases = part.aliases;
  t.part = index;
  t.X_W_base = X_WP;
  for (const Component& c : part.components) {
    t.components.push_back({c.name, c.aliases, c.primitive, X_WP * c.X_PC});
  }
  return t;
}

// The parser: every reference resolves against the constraint scene.
class Parser {
 public:
  explicit Parser(const ConstraintScene& cs) : cs_(cs) {}

  Expr ParseExpr(const sexpr::Node& form) {
    if (!form.IsList() || form.bracket || form.size() == 0 || !form[0].IsSymbol()) {
      throw InputError(form.loc,
                       "expected a constraint such as (AGAINST ([PART] BOTTOM) (TABLE TOP))");
    }
    const std::string head(form.Head());
    Expr e;
    e.text = form.ToString();
    e.loc = form.loc;
    if (head == "AND" || head == "OR") {
      if (form.size() < 2) throw InputError(form.loc, head + " needs at least one constraint");
      e.op = head == "AND" ? Expr::Op::kAnd : Expr::Op::kOr;
      for (std::size_t i = 1; i < form.size(); ++i) e.children.push_back(ParseExpr(form[i]));
      return e;
    }
    if (head == "NOT") {
      if (form.size() != 2)
        throw InputError(form.loc, "NOT takes one constraint: (NOT (LEFT-OF [A] [B]))");
      e.op = Expr::Op::kNot;
      e.children.push_back(ParseExpr(form[1]));
      return e;
    }
    if (head == "ALMOST") return ParseAlmost(form);
    if (head == "PARTLY") return ParsePartly(form);
    return ParseRelation(form, form);
  }

 private:
  [[noreturn]] void Fail(const sexpr::Node& at, const std::string& msg) const {
    throw InputError(at.loc, msg);
  }

  // A length (inches) or an angle (radians): a number or (INCH x), (MM x), (DEGREE x), (RADIAN x).
  double Quantity(const sexpr::Node& n, bool angle, const std::string& what) const {
    if (n.IsNumber()) return n.number;
    if (n.IsList() && !n.bracket && n.size() == 2 && n[0].IsSymbol() && n[1].IsNumber()) {
      const std::string unit = n[0].text;
      if (!angle && (unit == "INCH" || unit == "INCHES")) return n[1].number;
      if (!angle && unit == "MM") return Millimeters(n[1].number);
      if (angle && (unit == "DEGREE" || unit == "DEGREES")) return Degrees(n[1].number);
      if (angle && (unit == "RADIAN" || unit == "RADIANS")) return n[1].number;
      Fail(n[0], "expected " + std::string(angle ? "DEGREE or RADIAN" : "INCH or MM") + " for " +
                     what + ", got " + unit);
    }
    Fail(n, "expected " + what + (angle ? " (radians, or (DEGREE x))" : " (inches, or (MM x))"));
  }

  Expr ParseAlmost(const sexpr::Node& form) {
    if (form.size() != 3) {
      Fail(form, "ALMOST takes a constraint and a tolerance: (ALMOST (ALIGNED+ a b) (DEGREE 2))");
    }
    const std::string inner(form[1].Head());
    const bool angular = inner == "ALIGNED" || inner == "ALIGNED+" || inner == "ALIGNED-" ||
                         inner == "FACING" || inner == "FACING+" || inner == "FACING-";
    const bool distance = inner == "AGAINST" || inner == "CONTACT" || inner == "OVERLAPS";
    if (!angular && !distance) {
      Fail(form[1],
           "ALMOST applies to ALIGNED+, ALIGNED-, FACING+, FACING-, OVERLAPS, AGAINST and "
           "CONTACT (thesis III.5), not to " +
               (inner.empty() ? form[1].ToString() : inner));
    }
    const double tol =
        Quantity(form[2], angular, angular ? "an angle tolerance" : "a distance tolerance");
    if (!(tol >= 0) || !std::isfinite(tol))
      Fail(form[2], "the tolerance must be a non-negative number");
    Expr e = ParseRelation(form[1], form);
    SetAlmost(&e, angular, tol, form.ToString());
    return e;
  }

  static void SetAlmost(Expr* e, bool angular, double tol, const std::string& text) {
    if (e->op == Expr::Op::kAtom) {
      (angular ? e->atom.almost_angle : e->atom.almost_distance) = tol;
      e->text = e->atom.text = fmt::format("(ALMOST {} {:g})", e->atom.text, tol);
    } else {
      e->text = text;
    }
    for (Expr& c : e->children) SetAlmost(&c, angular, tol, text);
  }

  Expr ParsePartly(const sexpr::Node& form) {
    if (form.size() < 2 || form.size() > 4 || form[1].Head() != "FITS-IN") {
      Fail(form,
           "PARTLY applies to FITS-IN: (PARTLY (FITS-IN [PEG] [PART HOLE]) [MIN-DEPTH "
           "[MAX-DEPTH]])");
    }
    Expr e = ParseRelation(form[1], form);
    spatial::Interval depth(1e-9, 1e6);
    if (form.size() >= 3) depth.lo = Quantity(form[2], false, "a depth");
    if (form.size() == 4) depth.hi = Quantity(form[3], false, "a depth");
    if (!(depth.lo >= 0) || depth.hi < depth.lo)
      Fail(form, "PARTLY: the depths must be 0 <= min <= max");
    for (Expr& c : e.children) {
      c.atom.partly = true;
      c.atom.depth = depth;
      c.text = c.atom.text = form.ToString();
    }
    e.text = form.ToString();
    return e;
  }

  Expr Leaf(Atom atom, const sexpr::Node& at) {
    Expr e;
    e.op = Expr::Op::kAtom;
    e.text = at.ToString();
    e.loc = at.loc;
    atom.text = e.text;
    atom.loc = at.loc;
    e.atom = std::move(atom);
    return e;
  }

  Expr ParseRelation(const sexpr::Node& form, const sexpr::Node& outer) {
    if (!form.IsList() || form.bracket || form.size() == 0 || !form[0].IsSymbol()) {
      Fail(form, "expected a constraint such as (AGAINST ([PART] BOTTOM) (TABLE TOP))");
    }
    const std::string head = form[0].text;
    auto two = [&](const char* example) {
      if (form.size() != 3) Fail(form, head + " takes two arguments, e.g. " + example);
    };
    Atom atom;
    if (head == "AGAINST" || head == "ALIGNED" || head == "ALIGNED+" || head == "ALIGNED-" ||
        head == "ALIGNED&CENTERED" || head == "FACING" || head == "FACING+" || head == "FACING-" ||
        head == "OVERLAPS") {
      two("(AGAINST ([A] BOTTOM) (TABLE TOP))");
      const bool facing =
          head == "ALIGNED" || head == "FACING" || head == "FACING+" || head == "FACING-";
      atom.relation = head == "AGAINST"            ? Relation::kAgainst
                      : head == "ALIGNED+"         ? Relation::kAlignedPlus
                      : head == "ALIGNED-"         ? Relation::kAlignedMinus
                      : head == "ALIGNED&CENTERED" ? Relation::kAlignedCentered
                      : head == "FACING-"          ? Relation::kFacingMinus
                      : head == "OVERLAPS"         ? Relation::kOverlaps
                                                   : Relation::kFacingPlus;
      Ref a = ParseRef(form[1], true, facing);
      Ref b = ParseRef(form[2], true, facing);
      Order(form, &a, &b);
      atom.args = {a, b};
      if (head == "ALIGNED+" || head == "ALIGNED-") {
        const bool cyl_a = IsAxial(a), cyl_b = IsAxial(b);
        if (cyl_a != cyl_b || (!cyl_a && (!a.feature.is_face() || !b.feature.is_face()))) {
          Fail(form, head + " relates two faces, or two cylinders (their SIDE or CENTER)");
        }
      }
      if ((head == "ALIGNED&CENTERED" || head == "OVERLAPS") &&
          (!a.feature.is_face() || !b.feature.is_face())) {
        Fail(form, head + " relates two faces");
      }
      if (head == "AGAINST") CheckAgainst(form, a, b);
      return Leaf(atom, form);
    }
    if (head == "CONTACT") {
      two("(CONTACT [A] [B])");
      Ref a = ParseRef(form[1], false, false);
      Ref b = ParseRef(form[2], false, false);
      Order(form, &a, &b);
      return Contact(form, a, b);
    }
    if (head == "FITS-IN") {
      two("(FITS-IN [PIN] [PISTON PIN-HOLE])");
      Ref peg = ParseRef(form[1], false, false);
      Ref hole = ParseRef(form[2], false, false);
      if (peg.kind == Ref::Kind::kDirection || hole.kind == Ref::Kind::kDirection) {
        Fail(form, "FITS-IN relates a cylinder and a cylinder-hole");
      }
      peg.component = FitComponent(form[1], peg, false);
      hole.component = FitComponent(form[2], hole, true);
      Order(form, &peg, &hole);
      atom.relation = Relation::kFitsIn;
      atom.args = {peg, hole};
      Expr e;
      e.op = Expr::Op::kOr;
      e.text = outer.ToString();
      e.loc = outer.loc;
      for (int sign : {+1, -1}) {
        atom.fit_sign = sign;
        e.children.push_back(Leaf(atom, form));
      }
      return e;
    }
    if (head == "BETWEEN") {
      if (form.size() != 4)
        Fail(form,
             "BETWEEN takes three positions: (BETWEEN ([A] CENTER) ([B] CENTER) ([C] CENTER))");
      atom.relation = Relation::kBetween;
      for (std::size_t i = 1; i <= 3; ++i) atom.args.push_back(ParseRef(form[i], false, false));
      if (!atom.args[0].on_object || atom.args[1].on_object || atom.args[2].on_object) {
        Fail(form, "BETWEEN: the first position must be the object's (" + cs_.object.name +
                       ") and the other two must not be");
      }
      return Leaf(atom, form);
    }
    if (head == "FREE-TO-MOVE" || head == "FREE-TO-ROTATE") {
      if (form.size() != 3 && form.size() != 5) {
        Fail(form, head +
                       " takes the object, an axis (X, Y, Z, UP or DOWN) and an optional range: (" +
                       head + " [A] Z 0 0.5)");
      }
      const bool rotate = head == "FREE-TO-ROTATE";
      atom.relation = rotate ? Relation::kFreeToRotate : Relation::kFreeToMove;
      Ref obj = ParseRef(form[1], false, false);
      if (!obj.on_object)
        Fail(form[1], head + " must name the object being placed, " + cs_.object.name);
      atom.args = {obj};
      if (!form[2].IsSymbol()) Fail(form[2], "expected an axis: X, Y, Z, UP or DOWN (the table's)");
      const std::string ax = form[2].text;
      if (ax == "X")
        atom.axis_W = Eigen::Vector3d::UnitX();
      else if (ax == "Y")
        atom.axis_W = Eigen::Vector3d::UnitY();
      else if (ax == "Z" || ax == "UP")
        atom.axis_W = Eigen::Vector3d::UnitZ();
      else if (ax == "DOWN")
        atom.axis_W = -Eigen::Vector3d::UnitZ();
      else
        Fail(form[2], "expected an axis: X, Y, Z, UP or DOWN (the table's), got " + ax);
      if (form.size() == 5) {
        atom.motion = {Quantity(form[3], rotate, "the range's start"),
                       Quantity(form[4], rotate, "the range's end")};
        if (atom.motion.IsEmpty()) Fail(form, head + ": the range must run from low to high");
      } else {
        atom.motion = rotate ? spatial::Interval(0.0, 2 * kPi)
                             : spatial::Interval(0.0, -1.0);  // set by the solver
      }
      return Leaf(atom, form);
    }
    // Spatial relations between objects (III.4 (10), (11)).
    static const std::vector<std::pair<std::string, Relation>> relations = {
        {"LEFT-OF", Relation::kLeftOf},
        {"RIGHT-OF", Relation::kRightOf},
        {"ABOVE", Relation::kAbove},
        {"BELOW", Relation::kBelow},
        {"IN-FRONT-OF", Relation::kInFrontOf},
        {"BEHIND", Relation::kBehind},
        {"WEAK-LEFT-OF", Relation::kWeakLeftOf},
        {"WEAK-RIGHT-OF", Relation::kWeakRightOf},
        {"WEAK-ABOVE", Relation::kWeakAbove},
        {"WEAK-BELOW", Relation::kWeakBelow},
        {"WEAK-IN-FRONT-OF", Relation::kWeakInFrontOf},
        {"WEAK-BEHIND", Relation::kWeakBehind}};
    for (const auto& [name, rel] : relations) {
      if (head != name) continue;
      two("(LEFT-OF [A] [B])");
      Ref a = ParseRef(form[1], false, false);
      Ref b = ParseRef(form[2], false, false);
      atom.relation = rel;
      if (!a.on_object && b.on_object) {
        std::swap(a, b);
        atom.object_second = true;
      }
      Order(form, &a, &b);
      atom.args = {a, b};
      return Leaf(atom, form);
    }
    Fail(form[0],
         "unknown constraint " + head +
             " (known: AGAINST ALIGNED ALIGNED+ ALIGNED- ALIGNED&CENTERED FACING+ FACING- "
             "OVERLAPS CONTACT FITS-IN LEFT-OF RIGHT-OF ABOVE BELOW IN-FRONT-OF BEHIND, "
             "their WEAK- forms, BETWEEN FREE-TO-MOVE FREE-TO-ROTATE, AND OR NOT PARTLY ALMOST)");
  }

  static bool IsAxial(const Ref& r) {
    return r.kind == Ref::Kind::kFeature &&
           (r.feature.shape == FeatureShape::kCylinderSide ||
            (r.feature.kind == FeatureKind::kCenter && r.feature.radius > 0));
  }

  void CheckAgainst(const sexpr::Node& form, const Ref& a, const Ref& b) const {
    const bool side_a = a.feature.shape == FeatureShape::kCylinderSide;
    const bool side_b = b.feature.shape == FeatureShape::kCylinderSide;
    if ((!a.feature.is_face() && !side_a) || (!b.feature.is_face() && !side_b) ||
        (side_a && side_b)) {
      Fail(form, "AGAINST needs two faces, or a cylinder's SIDE and a face (thesis III.4 (7))");
    }
  }

  // Puts the object's argument first; exactly one argument must be the object's.
  void Order(const sexpr::Node& form, Ref* a, Ref* b) const {
    if (a->on_object == b->on_object) {
      Fail(form, a->on_object ? "both arguments belong to " + cs_.object.name +
                                    "; one must be something else"
                              : "this constraint does not involve " + cs_.object.name +
                                    ", the object being placed");
    }
    if (!a->on_object) std::swap(*a, *b);
  }

  // CONTACT (III.4 (8)): between features, AGAINST; between objects, any of their faces AGAINST.
  Expr Contact(const sexpr::Node& form, const Ref& a, const Ref& b) {
    Expr e;
    e.op = Expr::Op::kOr;
    e.text = form.ToString();
    e.loc = form.loc;
    auto features = [&](const Ref& r) {
      std::vector<Ref> out;
      if (r.kind == Ref::Kind::kFeature) return std::vector<Ref>{r};
      if (r.kind == Ref::Kind::kDirection) Fail(form, "CONTACT relates objects or surfaces");
      const NamedThing& t =
          r.on_object ? cs_.object : cs_.things[static_cast<std::size_t>(r.thing)];
      for (std::size_t c = 0; c < t.components.size(); ++c) {
        if (r.component >= 0 && static_cast<int>(c) != r.component) continue;
        const Primitive& p = t.components[c].primitive;
        if (p.is_hole()) continue;
        for (FeatureKind k : FeatureKindsOf(p.type)) {
          if (k == FeatureKind::kCenter) continue;
          Ref f = r;
          f.kind = Ref::Kind::kFeature;
          f.component = static_cast<int>(c);
          f.feature = *GetFeature(p, k);
          f.label =
              "(" + t.name + " " + t.components[c].name + " " + std::string(ToString(k)) + ")";
          out.push_back(f);
        }
      }
      return out;
    };
    for (const Ref& fa : features(a)) {
      for (const Ref& fb : features(b)) {
        const bool side_a = fa.feature.shape == FeatureShape::kCylinderSide;
        const bool side_b = fb.feature.shape == FeatureShape::kCylinderSide;
        if (side_a && side_b) continue;
        Atom atom;
        atom.relation = Relation::kAgainst;
        atom.args = {fa, fb};
        Expr leaf = Leaf(atom, form);
        leaf.text = "(AGAINST " + fa.label + " " + fb.label + ")";
        leaf.atom.text = leaf.text;
        e.children.push_back(std::move(leaf));
      }
    }
    if (e.children.empty()) Fail(form, "CONTACT: no pair of surfaces can touch");
    if (e.children.size() == 1) return e.children[0];
    return e;
  }

  // The cylinder (or cylinder-hole) of a FITS-IN argument: the named component, or the first
  // such component of the part, or the hole linked to the named solid ([ROD SMALL-END]).
  int FitComponent(const sexpr::Node& at, const Ref& r, bool want_hole) const {
    const NamedThing& t = r.on_object ? cs_.object : cs_.things[static_cast<std::size_t>(r.thing)];
    auto matches = [&](int c) {
      const Primitive& p = t.components[static_cast<std::size_t>(c)].primitive;
      return p.is_cylindrical() && p.is_hole() == want_hole;
    };
    const int named = r.component >= 0 ? r.component : 0;
    if (matches(named)) return named;
    const Part* part = t.part >= 0 ? &cs_.scene->part(t.part) : nullptr;
    if (r.on_object) part = &cs_.scene->part(cs_.object_part);
    for (std::size_t c = 0; c < t.components.size(); ++c) {
      if (!matches(static_cast<int>(c))) continue;
      const bool linked = part != nullptr && part->component(static_cast<int>(c)).parent == named;
      if (r.component < 0 || linked) return static_cast<int>(c);
    }
    Fail(at, "FITS-IN needs a cylinder and a cylinder-hole; " + r.label + " has no " +
                 (want_hole ? "cylinder-hole" : "cylinder"));
  }

  // A named thing: the object itself, or index into things.
  bool FindThing(std::string_view name, bool* on_object, int* thing) const {
    if (cs_.object.HasName(name)) {
      *on_object = true;
      return true;
    }
    const int t = cs_.Find(name);
    if (t >= 0) {
      *on_object = false;
      *thing = t;
      return true;
    }
    return false;
  }

  std::string Known() const {
    std::string known = cs_.object.name;
    for (const NamedThing& t : cs_.things) known += ", " + t.name;
    return known;
  }

  // [X], [X C], or the symbol X: an object or a component.
  Ref ParseObject(const sexpr::Node& n) const {
    Ref r;
    r.kind = Ref::Kind::kObject;
    r.loc = n.loc;
    r.label = n.ToString();
    const sexpr::Node& first = n.IsSymbol() ? n : n[0];
    if (!first.IsSymbol()) Fail(first, "expected an object name");
    if (first.text == "OBJ1" || first.text == "OBJ2" || first.text == "OBJ") {
      Fail(first,
           first.text +
               " names an argument of an assembly operation; write the object, e.g. [PISTON-PIN]");
    }
    if (!FindThing(first.text, &r.on_object, &r.thing)) {
      // A component named on its own, unique among everything.
      int found = 0;
      auto look = [&](const NamedThing& t, bool on_object, int index) {
        const int c = t.FindComponent(first.text);
        if (c >= 0) {
          ++found;
          r.on_object = on_object;
          r.thing = index;
          r.component = c;
        }
      };
      look(cs_.object, true, -1);
      for (std::size_t i = 0; i < cs_.things.size(); ++i)
        look(cs_.things[i], false, static_cast<int>(i));
      if (found == 1 && (n.IsSymbol() || n.size() == 1)) return r;
      if (found > 1) Fail(first, "ambiguous name " + first.text + ": write [PART COMPONENT]");
      Fail(first, "unknown object " + first.text + " (the scene has " + Known() + ")");
    }
    if (n.IsList() && n.size() == 2) {
      const NamedThing& t =
          r.on_object ? cs_.object : cs_.things[static_cast<std::size_t>(r.thing)];
      if (!n[1].IsSymbol() || (r.component = t.FindComponent(n[1].text)) < 0) {
        std::string have;
        for (const NamedComponent& c : t.components) have += (have.empty() ? "" : ", ") + c.name;
        Fail(n[1],
             "unknown component " + n[1].ToString() + " of " + t.name + " (it has " + have + ")");
      }
    } else if (n.IsList() && n.size() != 1) {
      Fail(n, "expected [PART] or [PART COMPONENT]");
    }
    return r;
  }

  Ref WithFeature(Ref r, const sexpr::Node& feature_node) const {
    if (!feature_node.IsSymbol())
      Fail(feature_node,
           "expected a feature name (TOP, BOTTOM, FRONT, BACK, LEFT, RIGHT, SIDE, CENTER)");
    const NamedThing& t = r.on_object ? cs_.object : cs_.things[static_cast<std::size_t>(r.thing)];
    if (r.component < 0) r.component = 0;
    const Primitive& p = t.components[static_cast<std::size_t>(r.component)].primitive;
    std::optional<FeatureKind> kind = FeatureKindFromString(feature_node.text);
    std::optional<Feature> f = kind ? GetFeature(p, *kind) : std::nullopt;
    if (!f) {
      std::string have;
      for (FeatureKind k : FeatureKindsOf(p.type))
        have += (have.empty() ? "" : ", ") + std::string(ToString(k));
      Fail(feature_node, "unknown feature " + feature_node.text + " of " + t.name + " " +
                             t.components[static_cast<std::size_t>(r.component)].name + " (a " +
                             std::string(ToString(p.type)) + " has " + have + ")");
    }
    r.kind = Ref::Kind::kFeature;
    r.feature = *f;
    if (r.feature.kind == FeatureKind::kCenter && p.is_cylindrical()) r.feature.radius = p.radius;
    return r;
  }

  Ref ParseRef(const sexpr::Node& n, bool want_feature, bool allow_direction) const {
    Ref r;
    if (n.IsSymbol() && (n.text == "UP" || n.text == "DOWN")) {
      if (!allow_direction)
        Fail(n, n.text + " is a direction; here an object or feature is needed");
      r.kind = Ref::Kind::kDirection;
      r.direction_W = Eigen::Vector3d(0, 0, n.text == "UP" ? 1.0 : -1.0);
      r.label = n.text;
      r.loc = n.loc;
      return r;
    }
    if (n.IsSymbol() || (n.IsList() && n.bracket)) {
      if (n.IsList() && (n.size() == 0 || n.size() > 2))
        Fail(n, "expected [PART] or [PART COMPONENT]");
      r = ParseObject(n);
    } else if (n.IsList() && n.size() >= 2 && n[0].IsList() && n[0].bracket) {
      // ([PART] FEATURE), ([PART COMPONENT] FEATURE)
      if (n.size() != 2) Fail(n, "expected ([PART] FEATURE) or ([PART COMPONENT] FEATURE)");
      r = WithFeature(ParseObject(n[0]), n[1]);
    } else if (n.IsList() && (n.size() == 2 || n.size() == 3) && n[0].IsSymbol()) {
      // (PART FEATURE), (PART COMPONENT FEATURE), (TABLE TOP)
      sexpr::Node object = sexpr::List({n[0]});
      object.bracket = true;
      object.loc = n.loc;
      if (n.size() == 3) object.items.push_back(n[1]);
      r = WithFeature(ParseObject(object), n[n.size() - 1]);
    } else {
      Fail(n, "expected an object [PART] or a feature ([PART] FEATURE)");
    }
    r.loc = n.loc;
    r.label = n.ToString();
    if (want_feature && r.kind != Ref::Kind::kFeature) {
      Fail(n, "expected a feature such as ([PART] BOTTOM), (TABLE TOP) or ([PART COMPONENT] SIDE)");
    }
    return r;
  }

  const ConstraintScene& cs_;
};

}  // namespace

std::string_view ToString(Relation r) {
  switch (r) {
    case Relation::kAgainst:
      return "AGAINST";
    case Relation::kAlignedPlus:
      return "ALIGNED+";
    case Relation::kAlignedMinus:
      return "ALIGNED-";
    case Relation::kAlignedCentered:
      return "ALIGNED&CENTERED";
    case Relation::kFacingPlus:
      return "FACING+";
    case Relation::kFacingMinus:
      return "FACING-";
    case Relation::kOverlaps:
      return "OVERLAPS";
    case Relation::kContact:
      return "CONTACT";
    case Relation::kFitsIn:
      return "FITS-IN";
    case Relation::kLeftOf:
      return "LEFT-OF";
    case Relation::kRightOf:
      return "RIGHT-OF";
    case Relation::kAbove:
      return "ABOVE";
    case Relation::kBelow:
      return "BELOW";
    case Relation::kInFrontOf:
      return "IN-FRONT-OF";
    case Relation::kBehind:
      return "BEHIND";
    case Relation::kWeakLeftOf:
      return "WEAK-LEFT-OF";
    case Relation::kWeakRightOf:
      return "WEAK-RIGHT-OF";
    case Relation::kWeakAbove:
      return "WEAK-ABOVE";
    case Relation::kWeakBelow:
      return "WEAK-BELOW";
    case Relation::kWeakInFrontOf:
      return "WEAK-IN-FRONT-OF";
    case Relation::kWeakBehind:
      return "WEAK-BEHIND";
    case Relation::kBetween:
      return "BETWEEN";
    case Relation::kFreeToMove:
      return "FREE-TO-MOVE";
    case Relation::kFreeToRotate:
      return "FREE-TO-ROTATE";
  }
  return "?";
}

bool NamedThing::HasName(std::string_view upper) const { return NameIs(name, aliases, upper); }

int NamedThing::FindComponent(std::string_view upper) const {
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (NameIs(components[i].name, components[i].aliases, upper)) return static_cast<int>(i);
  }
  return -1;
}

int ConstraintScene::Find(std::string_view upper) const {
  for (std::size_t i = 0; i < things.size(); ++i) {
    if (things[i].HasName(upper)) return static_cast<int>(i);
  }
  return -1;
}

ConstraintScene MakeConstraintScene(const SceneModel& scene, const spatial::ScenePoses& poses,
                                    int object_part) {
  LAMA_CHECK(object_part >= 0 && object_part < static_cast<int>(scene.parts.size()));
  ConstraintScene cs;
  cs.scene = &scene;
  cs.poses = poses;
  cs.object_part = object_part;
  cs.object = PartThing(scene.part(object_part), object_part, RigidTransform());
  cs.X_WO_hint = poses.X_WP[static_cast<std::size_t>(object_part)];
  cs.things.push_back(BoxThing("TABLE", scene.table.size, scene.table.X_T_box(), RigidTransform()));
  if (scene.vise) {
    const Vise& v = *scene.vise;
    const RigidTransform X_TV = v.X_TV(poses.vise_angle);
    for (int side : {+1, -1}) {
      const RigidTransform X = X_TV * v.X_V_jaw(side, poses.vise_opening);
      cs.things.push_back(BoxThing(side > 0 ? "VISE-JAW+" : "VISE-JAW-", v.jaw_size, X, X));
    }
    const RigidTransform X_ped(v.pedestal_center_T);
    cs.things.push_back(BoxThing("VISE-PEDESTAL", v.pedestal_size, X_ped, X_ped));
  }
  for (const Fixture& f : scene.fixtures)
    cs.things.push_back(BoxThing(f.name, f.size, f.X_TF, f.X_TF));
  for (std::size_t p = 0; p < scene.parts.size(); ++p) {
    if (static_cast<int>(p) == object_part || !poses.placed[p]) continue;
    cs.things.push_back(PartThing(scene.parts[p], static_cast<int>(p), poses.X_WP[p]));
  }
  return cs;
}

Expr ParseConstraint(const sexpr::Node& form, const ConstraintScene& cs) {
  return Parser(cs).ParseExpr(form);
}

const NamedComponent& ComponentOf(const ConstraintScene& cs, const Ref& ref, int component) {
  const NamedThing& t =
      ref.on_object ? cs.object : cs.things.at(static_cast<std::size_t>(ref.thing));
  return t.components.at(static_cast<std::size_t>(component < 0 ? 0 : component));
}

RigidTransform FeatureFrame(const ConstraintScene& cs, const Ref& ref) {
  return ComponentOf(cs, ref, ref.component).X_C * ref.feature.X_CF;
}

}  // namespace lama::constraints
