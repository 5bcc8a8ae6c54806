#include "engine/constraints/repertoire.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/spatial/swept_volume.h"

namespace lama::constraints {
namespace {

using spatial::Box2;
using spatial::Box3;
using spatial::BoxSet3;
using spatial::Interval;
using spatial::IntervalSet;

constexpr double kBig = 1e6;
constexpr double kTol = 1e-9;

bool IsSide(const Ref& r) {
  return r.kind == Ref::Kind::kFeature && r.feature.shape == FeatureShape::kCylinderSide;
}
bool IsFace(const Ref& r) { return r.kind == Ref::Kind::kFeature && r.feature.is_face(); }

const Primitive& PrimitiveOf(const ConstraintScene& cs, const Ref& r) {
  return ComponentOf(cs, r, r.component).primitive;
}

// +1 for a solid's face, -1 for a hole's (the material around a hole faces the other way).
double MaterialSign(const ConstraintScene& cs, const Ref& r) {
  return r.kind == Ref::Kind::kFeature && PrimitiveOf(cs, r).is_hole() ? -1.0 : 1.0;
}

// The feature's orientation vector (a face's normal, a cylinder's axis, a cuboid's z) in the
// object's frame (for the object) or in W. With `material`, a hole's face gives the normal of the
// material around it, which faces the other way: what touches in AGAINST.
Eigen::Vector3d OrientationVector(const ConstraintScene& cs, const Ref& r, bool material = false) {
  if (r.kind == Ref::Kind::kDirection) return r.direction_W;
  const RigidTransform X = FeatureFrame(cs, r);
  const double sign = material && r.feature.is_face() ? MaterialSign(cs, r) : 1.0;
  return sign * X.rotation().col(2);
}

// The cylinder axis of a SIDE or of a cylindrical component.
Eigen::Vector3d AxisOf(const ConstraintScene& cs, const Ref& r) {
  return ComponentOf(cs, r, r.component).X_C.rotation().col(2);
}

Box3 Unbounded() { return Box3::Unbounded(); }

// Position sets of a point p of the object turned into sets of the reference point q = p - R d.
void FromPointSets(const BoxSet3& all_p, const BoxSet3& some_p, const Box3& D_F, AtomSets* out) {
  out->all_F = all_p.ErodedEach(D_F);
  out->some_F = some_p.Plus(Box3(-D_F.hi, -D_F.lo));
}

// Boxes in a face's plane (x, y of its frame) where the related footprint's center may be so that
// it overlaps the base face: sound for every in-plane turn unless `M` (the related face's axes in
// the base frame's xy) is given.
struct Overlap {
  std::vector<Box2> all;
  Box2 some;
  std::string note;
};

Overlap FaceOverlap(const Feature& base, const Feature& rel,
                    const std::optional<Eigen::Matrix2d>& M,
                    const std::optional<Eigen::Vector2d>& segment_dir) {
  Overlap o;
  const bool base_disc = base.shape == FeatureShape::kDisc;
  // The base as a rectangle: its own for a rectangle; a disc's inscribed square for `all`.
  const Eigen::Vector2d hb_all =
      base_disc ? Eigen::Vector2d::Constant(base.radius / std::sqrt(2.0)) : base.half_extents;
  const Eigen::Vector2d hb_some =
      base_disc ? Eigen::Vector2d::Constant(base.radius) : base.half_extents;
  auto rounded = [&](double r) {
    // Points within r of the base rectangle: the rectangle grown along x, along y, and at 45 deg.
    o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(), hb_all + Eigen::Vector2d(r, 0)));
    o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(), hb_all + Eigen::Vector2d(0, r)));
    o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(),
                                 hb_all + Eigen::Vector2d::Constant(r / std::sqrt(2.0))));
  };
  if (rel.shape == FeatureShape::kCylinderSide) {
    const double l = rel.length / 2;
    if (segment_dir && (std::abs(segment_dir->x()) < kTol || std::abs(segment_dir->y()) < kTol) &&
        !base_disc) {
      const Eigen::Vector2d h = hb_all + l * segment_dir->cwiseAbs();
      o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(), h));
      o.some = o.all.back();
    } else {
      o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(), hb_all));
      o.some = Box2::Around(Eigen::Vector2d::Zero(), hb_some + Eigen::Vector2d::Constant(l));
      o.note = "the contact line of a turned cylinder: its center within the face";
    }
    return o;
  }
  if (rel.shape == FeatureShape::kDisc) {
    rounded(rel.radius);
    o.some = Box2::Around(Eigen::Vector2d::Zero(), hb_some + Eigen::Vector2d::Constant(rel.radius));
    return o;
  }
  const Eigen::Vector2d& hr = rel.half_extents;
  if (M && !base_disc && (M->cwiseAbs().array() < kTol || M->cwiseAbs().array() > 1 - kTol).all()) {
    // Aligned rectangles: the exact overlap region.
    const Eigen::Vector2d h = hb_all + M->cwiseAbs() * hr;
    o.all.push_back(Box2::Around(Eigen::Vector2d::Zero(), h));
    o.some = o.all.back();
    return o;
  }
  rounded(hr.minCoeff());
  o.some = Box2::Around(Eigen::Vector2d::Zero(), hb_some + Eigen::Vector2d::Constant(hr.norm()));
  o.note =
      "overlap of faces that may turn: the related face's inscribed circle must reach the base "
      "face";
  return o;
}

BoxSet3 Lift(const std::vector<Box2>& xy, const Interval& z) {
  std::vector<Box3> boxes;
  for (const Box2& b : xy)
    boxes.push_back(Box3({b.lo.x(), b.lo.y(), z.lo}, {b.hi.x(), b.hi.y(), z.hi}));
  return BoxSet3::FromBoxes(boxes);
}

// The related face's axes (x, y) in the base frame's xy plane, when the orientation is fixed.
std::optional<Eigen::Matrix2d> InPlaneAxes(const ConstraintScene& cs, const Ref& rel,
                                           const OrientationRange& omega,
                                           const RigidTransform& X_WF) {
  if (!omega.IsFixed()) return std::nullopt;
  const Eigen::Matrix3d R_F_rel =
      X_WF.rotation().transpose() * omega.Representative() * FeatureFrame(cs, rel).rotation();
  return R_F_rel.block<2, 2>(0, 0);
}

std::optional<Eigen::Vector2d> SegmentDirection(const ConstraintScene& cs, const Ref& rel,
                                                const OrientationRange& omega,
                                                const RigidTransform& X_WF) {
  const DirectionSet d = DirectionsOf(omega, AxisOf(cs, rel));
  if (d.kind != DirectionSet::Kind::kFixed) return std::nullopt;
  const Eigen::Vector3d v = X_WF.rotation().transpose() * d.dir_W;
  return Eigen::Vector2d(v.x(), v.y());
}

// Extents of the object (or a component, or a point) relative to the reference point over an
// orientation range, in W's axes: `outer` contains it in every orientation; for every orientation
// its maximum along k is at least guaranteed_hi[k] and its minimum at most guaranteed_lo[k].
struct Extents {
  Box3 outer;
  Eigen::Vector3d guaranteed_hi = Eigen::Vector3d::Constant(-kBig);
  Eigen::Vector3d guaranteed_lo = Eigen::Vector3d::Constant(kBig);
};

Extents ObjectExtents(const ConstraintScene& cs, const Ref& r, const OrientationRange& omega,
                      const Eigen::Vector3d& q_O) {
  Extents e;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  auto add_point = [&](const Eigen::Vector3d& v, bool outer, bool inner) {
    const Box3 b = DisplacementBox(omega, v - q_O, I);
    if (outer) e.outer = e.outer.Hull(b);
    if (inner) {
      e.guaranteed_hi = e.guaranteed_hi.cwiseMax(b.lo);
      e.guaranteed_lo = e.guaranteed_lo.cwiseMin(b.hi);
    }
  };
  if (r.kind == Ref::Kind::kFeature) {
    add_point(FeatureFrame(cs, r).translation(), true, true);
    return e;
  }
  for (std::size_t c = 0; c < cs.object.components.size(); ++c) {
    if (r.component >= 0 && static_cast<int>(c) != r.component) continue;
    const NamedComponent& nc = cs.object.components[c];
    if (nc.primitive.is_hole()) continue;
    if (nc.primitive.is_cylindrical()) {
      const DirectionSet axis = DirectionsOf(omega, nc.X_C.rotation().col(2));
      if (axis.kind == DirectionSet::Kind::kFixed) {
        // A cylinder whose axis the range does not turn: its exact extents about its center.
        const Box3 center = DisplacementBox(omega, nc.X_C.translation() - q_O, I);
        Eigen::Vector3d h;
        for (int k = 0; k < 3; ++k) {
          const double a = std::abs(axis.dir_W[k]);
          h[k] = nc.primitive.length / 2 * a +
                 nc.primitive.radius * std::sqrt(std::max(0.0, 1 - a * a));
        }
        e.outer = e.outer.Hull(center.Dilated(h));
        e.guaranteed_hi = e.guaranteed_hi.cwiseMax(center.lo + h);
        e.guaranteed_lo = e.guaranteed_lo.cwiseMin(center.hi - h);
        continue;
      }
    }
    // The circumscribed polyhedron contains it; the inscribed one lies inside it.
    for (spatial::PolygonFit fit : {spatial::PolygonFit::kOuter, spatial::PolygonFit::kInner}) {
      const spatial::ConvexPolyhedron poly =
          spatial::ConvexPolyhedron::FromPrimitive(nc.primitive, nc.X_C, fit);
      for (const Eigen::Vector3d& v : poly.vertices()) {
        add_point(v, fit == spatial::PolygonFit::kOuter, fit == spatial::PolygonFit::kInner);
      }
    }
  }
  return e;
}

// The comparison of a spatial relation: the object's extreme along `axis` (its max or its min)
// `greater` or less than the other's (max or min) - III.4 (10), (11).
struct Comparison {
  int axis = 0;
  bool object_max = false;
  bool greater = false;
  bool other_max = false;
};

Comparison ComparisonOf(const Atom& atom) {
  Comparison c;
  switch (atom.relation) {
    case Relation::kLeftOf:
      c = {1, false, true, true};
      break;
    case Relation::kRightOf:
      c = {1, true, false, false};
      break;
    case Relation::kAbove:
      c = {2, false, true, true};
      break;
    case Relation::kBelow:
      c = {2, true, false, false};
      break;
    case Relation::kInFrontOf:
      c = {0, false, true, true};
      break;
    case Relation::kBehind:
      c = {0, true, false, false};
      break;
    case Relation::kWeakLeftOf:
      c = {1, true, true, true};
      break;
    case Relation::kWeakRightOf:
      c = {1, false, false, false};
      break;
    case Relation::kWeakAbove:
      c = {2, true, true, true};
      break;
    case Relation::kWeakBelow:
      c = {2, false, false, false};
      break;
    case Relation::kWeakInFrontOf:
      c = {0, true, true, true};
      break;
    case Relation::kWeakBehind:
      c = {0, false, false, false};
      break;
    default:
      LAMA_CHECK_MSG(false, "not a spatial relation");
  }
  if (atom.object_second) {
    // "other op object" read from the object's side.
    std::swap(c.object_max, c.other_max);
    c.greater = !c.greater;
  }
  return c;
}

}  // namespace

spatial::Box3 TrueExtent(const ConstraintScene& cs, const Ref& r) {
  if (r.kind == Ref::Kind::kFeature) return Box3::Point(FeatureFrame(cs, r).translation());
  const NamedThing& t = cs.things.at(static_cast<std::size_t>(r.thing));
  Box3 box;
  for (std::size_t c = 0; c < t.components.size(); ++c) {
    if (r.component >= 0 && static_cast<int>(c) != r.component) continue;
    const NamedComponent& nc = t.components[c];
    if (nc.primitive.is_hole()) continue;
    const Eigen::Matrix3d& R = nc.X_C.rotation();
    Eigen::Vector3d h;
    if (nc.primitive.is_cylindrical()) {
      for (int k = 0; k < 3; ++k) {
        const double a = std::abs(R(k, 2));
        h[k] =
            nc.primitive.length / 2 * a + nc.primitive.radius * std::sqrt(std::max(0.0, 1 - a * a));
      }
    } else {
      h = R.cwiseAbs() * (nc.primitive.size / 2);
    }
    box = box.Hull(Box3::Around(nc.X_C.translation(), h));
  }
  return box;
}

std::vector<AxisCondition> AxisConditions(const Atom& atom, const ConstraintScene& cs) {
  std::vector<AxisCondition> out;
  if (atom.args.empty()) return out;
  const Ref& a = atom.args[0];
  auto equal = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v, double tol) {
    out.push_back({AxisCondition::Kind::kEqual, u, v, tol, a.component});
  };
  auto perp = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    out.push_back({AxisCondition::Kind::kPerpendicular, u, v, 0.0, a.component});
  };
  switch (atom.relation) {
    case Relation::kAgainst: {
      const Ref& b = atom.args[1];
      if (IsFace(a) && IsFace(b))
        equal(OrientationVector(cs, a, true), -OrientationVector(cs, b, true), 0.0);
      if (IsSide(a) && IsFace(b)) perp(AxisOf(cs, a), OrientationVector(cs, b));
      if (IsFace(a) && IsSide(b)) perp(OrientationVector(cs, a), AxisOf(cs, b));
      break;
    }
    case Relation::kAlignedPlus:
    case Relation::kAlignedMinus: {
      const double s = atom.relation == Relation::kAlignedPlus ? 1.0 : -1.0;
      equal(OrientationVector(cs, a), s * OrientationVector(cs, atom.args[1]), atom.almost_angle);
      break;
    }
    case Relation::kAlignedCentered:
      equal(OrientationVector(cs, a), -OrientationVector(cs, atom.args[1]), 0.0);
      break;
    case Relation::kFacingPlus:
    case Relation::kFacingMinus: {
      const double s = atom.relation == Relation::kFacingPlus ? 1.0 : -1.0;
      equal(OrientationVector(cs, a), s * OrientationVector(cs, atom.args[1]), atom.almost_angle);
      break;
    }
    case Relation::kFitsIn:
      equal(AxisOf(cs, a), atom.fit_sign * AxisOf(cs, atom.args[1]), 0.0);
      break;
    default:
      break;
  }
  return out;
}

Holds Evaluate(const AxisCondition& c, const OrientationRange& omega) {
  const Interval range = AngleTo(DirectionsOf(omega, c.u_O), c.v_W);
  const double t = c.tolerance + kTol;
  Holds h;
  if (c.kind == AxisCondition::Kind::kEqual) {
    h.all = range.hi <= t;
    h.some = range.lo <= t;
  } else {
    h.all = std::abs(range.lo - kPi / 2) <= t && std::abs(range.hi - kPi / 2) <= t;
    h.some = range.lo <= kPi / 2 + t && range.hi >= kPi / 2 - t;
  }
  return h;
}

std::pair<RigidTransform, std::string> BaseFrameOf(const Atom& atom, const ConstraintScene& cs) {
  switch (atom.relation) {
    case Relation::kAgainst:
    case Relation::kAlignedPlus:
    case Relation::kAlignedMinus:
    case Relation::kAlignedCentered:
    case Relation::kFacingPlus:
    case Relation::kFacingMinus:
    case Relation::kOverlaps:
    case Relation::kFitsIn: {
      const Ref& b = atom.args[1];
      if (b.kind == Ref::Kind::kDirection) return {RigidTransform(), "T"};
      const NamedThing& t = cs.things.at(static_cast<std::size_t>(b.thing));
      if (t.name == "TABLE") return {RigidTransform(), "T"};
      const NamedComponent& c = ComponentOf(cs, b, b.component);
      return {c.X_C, t.components.size() > 1 ? t.name + " " + c.name : t.name};
    }
    default:
      return {RigidTransform(), "T"};
  }
}

AtomSets EvaluateAtom(const Atom& atom, const ConstraintScene& cs, const OrientationRange& omega,
                      const Eigen::Vector3d& q_O) {
  AtomSets out;
  out.X_WF = RigidTransform();
  out.frame = "T";
  out.all_F = BoxSet3(Unbounded());
  out.some_F = BoxSet3(Unbounded());
  // Orientation requirements.
  bool all_orientations = true;
  for (const AxisCondition& c : AxisConditions(atom, cs)) {
    const Holds h = Evaluate(c, omega);
    if (!h.some) {
      out.all_F = out.some_F = {};
      out.why = atom.text + " cannot hold in the orientations the other constraints allow";
      return out;
    }
    all_orientations = all_orientations && h.all;
  }
  const Ref& a = atom.args[0];
  // d: from the reference point to the related point, in O.
  auto related_point = [&](const Ref& r) { return FeatureFrame(cs, r).translation(); };
  auto finish_point = [&](const Ref& rel, const BoxSet3& all_p, const BoxSet3& some_p) {
    const Box3 D =
        DisplacementBox(omega, related_point(rel) - q_O, out.X_WF.rotation().transpose());
    FromPointSets(all_p, some_p, D, &out);
    if (!all_orientations) out.all_F = {};
  };
  auto plane = [&](const Eigen::Vector3d& n_W, double c_p, const Ref& rel) {
    // n . p = c_p with p = q + R d: n . q = c_p - n . R d, the same for every R of the range when
    // the constraint holds for all of them.
    if (!all_orientations) return;
    const Eigen::Vector3d Rd = omega.Representative() * (related_point(rel) - q_O);
    out.planes_W.push_back({n_W, c_p - n_W.dot(Rd)});
  };

  switch (atom.relation) {
    case Relation::kAgainst: {
      const Ref& b = atom.args[1];
      if (IsFace(b)) {
        // The base face's frame: z its feature normal; the material is on the -sigma z side.
        out.X_WF = FeatureFrame(cs, b);
        const auto& bc = ComponentOf(cs, b, b.component);
        const std::string& thing = cs.things[static_cast<std::size_t>(b.thing)].name;
        out.frame = thing + (bc.name == thing ? "" : " " + bc.name) + " " +
                    std::string(ToString(b.feature.kind));
        const double sigma = MaterialSign(cs, b);
        const double gap = atom.almost_distance;
        // The related feature's point: a face's center lies on the plane, a cylinder's center a
        // radius out.
        const double offset = IsSide(a) ? PrimitiveOf(cs, a).radius : 0.0;
        const Interval z =
            sigma > 0 ? Interval(offset, offset + gap) : Interval(-offset - gap, -offset);
        const Overlap ov = FaceOverlap(
            b.feature, a.feature, IsFace(a) ? InPlaneAxes(cs, a, omega, out.X_WF) : std::nullopt,
            IsSide(a) ? SegmentDirection(cs, a, omega, out.X_WF) : std::nullopt);
        if (!ov.note.empty()) out.notes.push_back(ov.note);
        finish_point(a, Lift(ov.all, z), Lift({ov.some}, z));
        if (gap == 0) {
          const Eigen::Vector3d n = out.X_WF.rotation().col(2);
          plane(n, n.dot(out.X_WF.translation()) + z.lo, a);
        }
        return out;
      }
      // A face against a cylinder's side: the face's plane is tangent to the cylinder.
      const DirectionSet normal = DirectionsOf(omega, OrientationVector(cs, a, true));
      if (normal.kind != DirectionSet::Kind::kFixed) {
        out.unsupported = true;
        out.why = atom.text +
                  ": a face AGAINST a cylinder's SIDE leaves the object rolling about the "
                  "cylinder's axis, which box ranges cannot represent; fix its orientation with "
                  "another constraint, or make the cylinder the constrained object";
        return out;
      }
      const NamedComponent& cyl = ComponentOf(cs, b, b.component);
      const Eigen::Vector3d m =
          normal.dir_W.normalized();  // the face's outward normal, towards the axis
      const Eigen::Vector3d axis = cyl.X_C.rotation().col(2);
      const Eigen::Vector3d touch = cyl.X_C.translation() - cyl.primitive.radius * m;
      Eigen::Matrix3d R;
      R.col(2) = -m;
      R.col(0) = axis;
      R.col(1) = R.col(2).cross(R.col(0));
      out.X_WF = RigidTransform::FromNearlyOrthonormal(R, touch);
      out.frame = "tangent plane of " + b.label;
      const double l = cyl.primitive.length / 2;
      const Feature& face = a.feature;
      const double r_in =
          face.shape == FeatureShape::kDisc ? face.radius : face.half_extents.minCoeff();
      const double r_out =
          face.shape == FeatureShape::kDisc ? face.radius : face.half_extents.norm();
      const Interval z(0.0, atom.almost_distance);
      finish_point(a, BoxSet3(Box3({-l, -r_in, z.lo}, {l, r_in, z.hi})),
                   BoxSet3(Box3({-l - r_out, -r_out, z.lo}, {l + r_out, r_out, z.hi})));
      out.notes.push_back(
          "a face on a cylinder: its inscribed circle must reach the line of contact");
      if (atom.almost_distance == 0) plane(-m, -m.dot(touch), a);
      return out;
    }
    case Relation::kAlignedPlus:
    case Relation::kAlignedMinus:
    case Relation::kAlignedCentered: {
      const Ref& b = atom.args[1];
      if (IsFace(a)) {
        out.X_WF = FeatureFrame(cs, b);
        out.frame = b.label;
        const bool centered = atom.relation == Relation::kAlignedCentered;
        const Box3 p = centered ? Box3::Point(Eigen::Vector3d::Zero())
                                : Box3({-kBig, -kBig, 0}, {kBig, kBig, 0});
        finish_point(a, BoxSet3(p), BoxSet3(p));
        const Eigen::Matrix3d& R = out.X_WF.rotation();
        const Eigen::Vector3d o = out.X_WF.translation();
        plane(R.col(2), R.col(2).dot(o), a);
        if (centered) {
          plane(R.col(0), R.col(0).dot(o), a);
          plane(R.col(1), R.col(1).dot(o), a);
        }
        return out;
      }
      // Two cylinders: coaxial (III.4 (1): "the vector between their centers aligned with the z
      // axes").
      out.X_WF = ComponentOf(cs, b, b.component).X_C;
      out.frame = b.label;
      const Box3 line({0, 0, -kBig}, {0, 0, kBig});
      finish_point(a, BoxSet3(line), BoxSet3(line));
      const Eigen::Matrix3d& R = out.X_WF.rotation();
      const Eigen::Vector3d o = out.X_WF.translation();
      plane(R.col(0), R.col(0).dot(o), a);
      plane(R.col(1), R.col(1).dot(o), a);
      return out;
    }
    case Relation::kFacingPlus:
    case Relation::kFacingMinus:
      if (!all_orientations) out.all_F = {};
      return out;
    case Relation::kOverlaps: {
      const Ref& b = atom.args[1];
      out.X_WF = FeatureFrame(cs, b);
      out.frame = b.label;
      // With the faces parallel in every orientation the footprint is the face itself; otherwise
      // the projection of the face contains its center.
      const DirectionSet n = DirectionsOf(omega, OrientationVector(cs, a));
      const bool parallel = n.kind == DirectionSet::Kind::kFixed &&
                            std::abs(std::abs(n.dir_W.dot(out.X_WF.rotation().col(2))) - 1) < kTol;
      Overlap ov;
      if (parallel) {
        ov = FaceOverlap(b.feature, a.feature, InPlaneAxes(cs, a, omega, out.X_WF), std::nullopt);
      } else {
        Feature point = a.feature;
        point.shape = FeatureShape::kDisc;
        point.radius = 0;
        ov = FaceOverlap(b.feature, point, std::nullopt, std::nullopt);
        const double r_out = a.feature.shape == FeatureShape::kDisc ? a.feature.radius
                                                                    : a.feature.half_extents.norm();
        ov.some = ov.some.Dilated(r_out);
        out.notes.push_back(
            "OVERLAPS of faces that may tilt: the related face's center projects into the base "
            "face");
      }
      const double d = atom.almost_distance;
      for (Box2& bx : ov.all) bx = bx.Dilated(d);
      ov.some = ov.some.Dilated(d);
      finish_point(a, Lift(ov.all, {-kBig, kBig}), Lift({ov.some}, {-kBig, kBig}));
      return out;
    }
    case Relation::kFitsIn: {
      const Ref& b = atom.args[1];
      const NamedComponent& rel = ComponentOf(cs, a, a.component);
      const NamedComponent& base = ComponentOf(cs, b, b.component);
      out.X_WF = base.X_C;
      out.frame = b.label;
      const bool rel_is_hole = rel.primitive.is_hole();
      const double r_peg = rel_is_hole ? base.primitive.radius : rel.primitive.radius;
      const double r_hole = rel_is_hole ? rel.primitive.radius : base.primitive.radius;
      const double delta = r_hole - r_peg;
      if (delta <= 0) {
        out.all_F = out.some_F = {};
        out.why = atom.text + ": the peg (radius " + std::to_string(r_peg) +
                  ") is not smaller than the hole (radius " + std::to_string(r_hole) + ")";
        return out;
      }
      // Axially: the shorter within the longer (FITS-IN), or an overlap in the depth range
      // (PARTLY).
      const double lr = rel.primitive.length, lb = base.primitive.length;
      const double m = std::min(lr, lb), s = (lr + lb) / 2;
      IntervalSet z;
      if (!atom.partly) {
        const double h = std::abs(lb - lr) / 2;
        z = IntervalSet(Interval(-h, h));
      } else if (atom.depth.lo <= m + kTol) {
        const double outer = s - atom.depth.lo;
        z = IntervalSet(Interval(-outer, outer));
        if (atom.depth.hi < m) {
          const double inner = s - atom.depth.hi;
          z = z.Subtract(IntervalSet(Interval(-inner, inner)));
        }
      }
      if (z.IsEmpty()) {
        out.all_F = out.some_F = {};
        out.why = atom.text + ": the depth asked for is more than the shorter of the two lengths";
        return out;
      }
      // Radially within the clearance: the disc's inscribed square for `all`, its square for
      // `some`.
      std::vector<Box3> all_p, some_p;
      for (const Interval& zi : z.intervals()) {
        const double ha = delta / std::sqrt(2.0);
        all_p.push_back(Box3({-ha, -ha, zi.lo}, {ha, ha, zi.hi}));
        some_p.push_back(Box3({-delta, -delta, zi.lo}, {delta, delta, zi.hi}));
      }
      out.notes.push_back("FITS-IN: the radial clearance disc as its inscribed square");
      finish_point(a, BoxSet3::FromBoxes(all_p), BoxSet3::FromBoxes(some_p));
      return out;
    }
    case Relation::kBetween: {
      const Eigen::Vector3d p2 = TrueExtent(cs, atom.args[1]).Center();
      const Eigen::Vector3d p3 = TrueExtent(cs, atom.args[2]).Center();
      const double len = (p3 - p2).norm();
      if (len < kTol) {
        out.all_F = out.some_F = {};
        out.why = atom.text + ": the two end positions coincide";
        return out;
      }
      out.X_WF = spatial::PathFrame(p2, p3 - p2);
      out.frame = "the line from " + atom.args[1].label + " to " + atom.args[2].label;
      const Box3 slab({-kBig, -kBig, 0}, {kBig, kBig, len});
      finish_point(a, BoxSet3(slab), BoxSet3(slab));
      return out;
    }
    case Relation::kFreeToMove:
    case Relation::kFreeToRotate:
      return out;  // applied with "no shared volume"
    default:
      break;
  }
  // Spatial relations in T's axes.
  const Comparison c = ComparisonOf(atom);
  const Box3 other = TrueExtent(cs, atom.args[1]);
  const double x_e = c.other_max ? other.hi[c.axis] : other.lo[c.axis];
  const Extents ext = ObjectExtents(cs, a, omega, q_O);
  const Box3& outer_box = ext.outer;
  const double guaranteed_hi = ext.guaranteed_hi[c.axis];
  const double guaranteed_lo = ext.guaranteed_lo[c.axis];
  // all: the object's extreme for its worst orientation; some: for its best.
  double all_bound, some_bound;
  if (c.greater) {  // q + e_O >= x_e
    all_bound = x_e - (c.object_max ? guaranteed_hi : outer_box.lo[c.axis]);
    some_bound = x_e - (c.object_max ? outer_box.hi[c.axis] : guaranteed_lo);
  } else {  // q + e_O <= x_e
    all_bound = x_e - (c.object_max ? outer_box.hi[c.axis] : guaranteed_lo);
    some_bound = x_e - (c.object_max ? guaranteed_hi : outer_box.lo[c.axis]);
  }
  Box3 all = Unbounded(), some = Unbounded();
  if (c.greater) {
    all.lo[c.axis] = all_bound;
    some.lo[c.axis] = some_bound;
  } else {
    all.hi[c.axis] = all_bound;
    some.hi[c.axis] = some_bound;
  }
  out.all_F = BoxSet3(all);
  out.some_F = BoxSet3(some);
  return out;
}

}  // namespace lama::constraints
