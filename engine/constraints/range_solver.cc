#include "engine/constraints/range_solver.h"

#include <fmt/format.h>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/constraints/repertoire.h"
#include "engine/spatial/findspace.h"
#include "engine/spatial/interaction_volume.h"

namespace lama::constraints {
namespace {

using spatial::AngleSet;
using spatial::Box3;
using spatial::BoxSet3;
using spatial::ConvexPolyhedron;
using spatial::Interval;

constexpr double kTol = 1e-9;

// --- 1. Disjunctive form ---

struct Alternative {
  std::vector<const Expr*> atoms;  // constraints that must hold
  std::vector<const Expr*> nots;   // NOT subexpressions (evaluated in the alternative's frame)
  std::string text;
};

bool Expand(const Expr& e, std::size_t limit, std::vector<Alternative>* out) {
  out->clear();
  switch (e.op) {
    case Expr::Op::kAtom:
      out->push_back({{&e}, {}, e.text});
      return true;
    case Expr::Op::kNot:
      out->push_back({{}, {&e}, e.text});
      return true;
    case Expr::Op::kOr:
      for (const Expr& c : e.children) {
        std::vector<Alternative> sub;
        if (!Expand(c, limit, &sub)) return false;
        out->insert(out->end(), sub.begin(), sub.end());
        if (out->size() > limit) return false;
      }
      return true;
    case Expr::Op::kAnd: {
      out->push_back({{}, {}, ""});
      for (const Expr& c : e.children) {
        std::vector<Alternative> sub;
        if (!Expand(c, limit, &sub)) return false;
        std::vector<Alternative> product;
        for (const Alternative& a : *out) {
          for (const Alternative& b : sub) {
            Alternative ab = a;
            ab.atoms.insert(ab.atoms.end(), b.atoms.begin(), b.atoms.end());
            ab.nots.insert(ab.nots.end(), b.nots.begin(), b.nots.end());
            ab.text = a.text.empty() ? b.text : a.text + " " + b.text;
            product.push_back(std::move(ab));
            if (product.size() > limit) return false;
          }
        }
        *out = std::move(product);
      }
      for (Alternative& a : *out) a.text = "(AND " + a.text + ")";
      return true;
    }
  }
  return true;
}

// --- 2. Orientation ---

struct Choice {
  OrientationRange omega;
  Eigen::Vector3d q_O = Eigen::Vector3d::Zero();
  bool q_set = false;
  std::string reference = "the origin of its frame";
  bool dead = false;  // conflicting requirements
  bool unsupported = false;
  std::string why;
  SourceLocation where;
};

double SignedAngle(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                   const Eigen::Vector3d& axis) {
  return std::atan2(axis.dot(from.cross(to)), from.dot(to));
}

Eigen::Vector3d Perp(const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
  return v - a * a.dot(v);
}

bool Parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::abs(a.normalized().dot(b.normalized())) > 1 - 1e-12;
}

void SetReference(const ConstraintScene& cs, int component, Choice* c) {
  if (c->q_set || component < 0) return;
  c->q_O = cs.object.components.at(static_cast<std::size_t>(component)).X_C.translation();
  c->q_set = true;
  const std::string& comp = cs.object.components[static_cast<std::size_t>(component)].name;
  c->reference = "the center of " + cs.object.name + (comp == cs.object.name ? "" : " " + comp);
}

void Kill(Choice* c, const Expr& at, const std::string& why) {
  c->dead = true;
  c->why = why;
  c->where = at.loc;
}

// A turn and spin whose turn is fixed at `theta`: what is left is the spin, a turn about the
// cylinder's axis where it now lies.
OrientationRange SpinBecomesTurn(const OrientationRange& o, double theta, double tilt) {
  const Eigen::Matrix3d R0 = RotationAbout(o.axis_W.normalized(), theta) * o.R_WO0;
  OrientationRange n;
  n.kind = OrientationRange::Kind::kAxis;
  n.R_WO0 = R0;
  n.axis_W = R0 * o.spin_O.normalized();
  n.theta = o.psi;
  n.tilt = tilt;
  return n;
}

// Applies one orientation requirement; may fork (a perpendicularity has up to two solutions).
std::vector<Choice> Apply(const Choice& in, const AxisCondition& cond, const Expr& at,
                          const ConstraintScene& cs) {
  using K = OrientationRange::Kind;
  Choice c = in;
  if (c.dead || c.unsupported) return {c};
  OrientationRange& o = c.omega;
  const Eigen::Vector3d v = cond.v_W.normalized();
  const double t = cond.tolerance;
  auto conflict = [&](const std::string& what) {
    Kill(&c, at,
         at.text + " conflicts with the orientation the other constraints give (" + what + ")");
    return std::vector<Choice>{c};
  };
  if (o.kind != K::kAny && o.IsFixed()) {
    const Holds h = Evaluate(cond, o);
    if (!h.some) return conflict("the orientation is already fixed");
    return {c};
  }
  if (cond.kind == AxisCondition::Kind::kEqual) {
    switch (o.kind) {
      case K::kAny: {
        const Eigen::Vector3d w = o.R_WO0 * cond.u_O;
        o.R_WO0 = MinimalRotation(w, v) * o.R_WO0;
        o.kind = K::kAxis;
        o.axis_W = v;
        o.theta = AngleSet::Full();
        o.tilt = t;
        SetReference(cs, cond.component, &c);
        return {c};
      }
      case K::kAxis: {
        const Eigen::Vector3d a = o.axis_W.normalized();
        const Eigen::Vector3d w = o.R_WO0 * cond.u_O;
        if (Parallel(w, a)) {
          if (w.dot(v) < std::cos(t + o.tilt) - kTol)
            return conflict("the axes point different ways");
          o.tilt = std::min(o.tilt, t);
          return {c};
        }
        const double alpha = std::acos(std::clamp(a.dot(w), -1.0, 1.0));
        const double beta = std::acos(std::clamp(a.dot(v), -1.0, 1.0));
        if (std::abs(alpha - beta) > t + 1e-7)
          return conflict(
              "the angle between the constrained axes differs from that between the base axes");
        const double theta = SignedAngle(Perp(w, a), Perp(v, a), a);
        double half = 0;
        if (t > 0) {
          const double s2 = std::sin(alpha) * std::sin(alpha);
          const double cosd =
              s2 > 1e-12 ? (std::cos(t) - std::cos(alpha) * std::cos(beta)) / s2 : 1.0;
          half = std::acos(std::clamp(cosd, -1.0, 1.0));
        }
        // Turn the nominal orientation onto the requirement; the turn left is within +-half of it.
        const AngleSet allowed = o.theta.Shifted(-theta).Intersect(AngleSet::Arc(-half, 2 * half));
        if (allowed.IsEmpty()) return conflict("outside the turn the other constraints allow");
        o.R_WO0 = RotationAbout(a, theta) * o.R_WO0;
        o.theta = allowed;
        return {c};
      }
      case K::kAxisSpin: {
        const double along = cond.u_O.normalized().dot(o.spin_O.normalized());
        if (std::abs(std::abs(along) - 1) > 1e-12) {
          c.unsupported = true;
          c.why =
              at.text +
              ": an axis requirement on an axis other than the cylinder's, together with its SIDE "
              "against a face, is not supported";
          c.where = at.loc;
          return {c};
        }
        const Eigen::Vector3d a = o.axis_W.normalized();
        if (std::abs(a.dot(v)) > std::sin(t) + 1e-9)
          return conflict("the cylinder's axis must lie in the face's plane");
        const Eigen::Vector3d w = o.R_WO0 * (along * o.spin_O.normalized());
        const double theta = SignedAngle(Perp(w, a), Perp(v, a), a);
        if (!o.theta.Contains(theta, 1e-12))
          return conflict("outside the turn the other constraints allow");
        o = SpinBecomesTurn(o, theta, t);
        return {c};
      }
    }
  }
  // Perpendicularity: R u . v = 0.
  switch (o.kind) {
    case K::kAny: {
      const Eigen::Vector3d w = o.R_WO0 * cond.u_O;
      Eigen::Vector3d target = w - v * v.dot(w);
      if (target.norm() < 1e-9) target = AnyPerpendicular(v);
      o.R_WO0 = MinimalRotation(w, target.normalized()) * o.R_WO0;
      o.kind = K::kAxisSpin;
      o.axis_W = v;
      o.spin_O = cond.u_O.normalized();
      o.theta = AngleSet::Full();
      o.psi = AngleSet::Full();
      SetReference(cs, cond.component, &c);
      return {c};
    }
    case K::kAxis: {
      const Eigen::Vector3d a = o.axis_W.normalized();
      const Eigen::Vector3d w = o.R_WO0 * cond.u_O.normalized();
      const double base = a.dot(w) * a.dot(v);
      const Eigen::Vector3d wp = Perp(w, a), vp = Perp(v, a);
      const double amp = wp.norm() * vp.norm();
      if (amp < 1e-12) {
        if (std::abs(base) < 1e-9) return {c};  // holds for every turn
        return conflict("the axis cannot be made perpendicular");
      }
      const double phi = SignedAngle(wp, vp, a);
      const double ratio = -base / amp;
      if (std::abs(ratio) > 1 + 1e-12) return conflict("the axis cannot be made perpendicular");
      const double delta = std::acos(std::clamp(ratio, -1.0, 1.0));
      std::vector<Choice> out;
      for (double theta : {phi + delta, phi - delta}) {
        if (!o.theta.Contains(theta, 1e-12)) continue;
        Choice f = c;
        f.omega.R_WO0 = RotationAbout(a, theta) * o.R_WO0;
        f.omega.theta = AngleSet::Point(0);
        bool dup = false;
        for (const Choice& e : out) dup = dup || (e.omega.R_WO0 - f.omega.R_WO0).norm() < 1e-9;
        if (!dup) out.push_back(f);
      }
      if (out.empty()) return conflict("outside the turn the other constraints allow");
      return out;
    }
    case K::kAxisSpin: {
      const double along = cond.u_O.normalized().dot(o.spin_O.normalized());
      if (std::abs(std::abs(along) - 1) > 1e-12) {
        c.unsupported = true;
        c.why = at.text +
                ": perpendicularity of an axis other than the cylinder's, together with its SIDE "
                "against a face, is not supported";
        c.where = at.loc;
        return {c};
      }
      const Eigen::Vector3d a = o.axis_W.normalized();
      if (Parallel(a, v)) return {c};  // the same requirement again
      // Perpendicular to both normals: along their cross product (Fig 3.3's non-perpendicular
      // constraint planes meet in a line along it).
      const Eigen::Vector3d line = a.cross(v).normalized();
      const Eigen::Vector3d w = o.R_WO0 * o.spin_O.normalized();
      std::vector<Choice> out;
      for (double sign : {1.0, -1.0}) {
        const double theta = SignedAngle(Perp(w, a), sign * line, a);
        if (!o.theta.Contains(theta, 1e-12)) continue;
        Choice f = c;
        f.omega = SpinBecomesTurn(o, theta, 0.0);
        out.push_back(f);
      }
      if (out.empty()) return conflict("outside the turn the other constraints allow");
      return out;
    }
  }
  return {c};
}

std::vector<Choice> ChooseOrientations(const Alternative& alt, const ConstraintScene& cs) {
  Choice start;
  start.omega.R_WO0 = cs.X_WO_hint.rotation();
  std::vector<Choice> choices{start};
  // Axis equalities first, then perpendicularities (III.2.3).
  for (AxisCondition::Kind kind :
       {AxisCondition::Kind::kEqual, AxisCondition::Kind::kPerpendicular}) {
    for (const Expr* e : alt.atoms) {
      for (const AxisCondition& cond : AxisConditions(e->atom, cs)) {
        if (cond.kind != kind) continue;
        std::vector<Choice> next;
        for (const Choice& c : choices) {
          for (Choice& n : Apply(c, cond, *e, cs)) next.push_back(std::move(n));
        }
        choices = std::move(next);
      }
    }
  }
  // Axes printed pointing the positive way of their largest component (the turn mirrored).
  for (Choice& c : choices) {
    Eigen::Index k = 0;
    c.omega.axis_W.cwiseAbs().maxCoeff(&k);
    if (c.omega.kind != OrientationRange::Kind::kAny && c.omega.axis_W[k] < 0) {
      c.omega.axis_W = -c.omega.axis_W;
      c.omega.theta = c.omega.theta.Mirrored();
    }
  }
  // Constraints with no orientation requirement refer to a component: use its center.
  for (Choice& c : choices) {
    for (const Expr* e : alt.atoms) {
      if (!e->atom.args.empty() && e->atom.args[0].component >= 0)
        SetReference(cs, e->atom.args[0].component, &c);
    }
  }
  return choices;
}

// --- 3. Positions ---

// The subspace of the exact constraint planes: a point and the free directions.
struct Subspace {
  bool consistent = true;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> free;  // 0 to 3 orthonormal directions
  std::vector<Eigen::Vector3d> normals;
};

Subspace SolvePlanes(const std::vector<std::pair<Eigen::Vector3d, double>>& planes,
                     const Eigen::Vector3d& hint) {
  Subspace s;
  if (planes.empty()) {
    s.point = hint;
    s.free = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
    return s;
  }
  Eigen::MatrixXd A(static_cast<Eigen::Index>(planes.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(planes.size()));
  for (std::size_t i = 0; i < planes.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) = planes[i].first.normalized().transpose();
    b(static_cast<Eigen::Index>(i)) = planes[i].second / planes[i].first.norm();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-9);
  s.point = hint + svd.solve(b - A * hint);
  s.consistent = (A * s.point - b).cwiseAbs().maxCoeff() < 1e-7;
  const Eigen::Index rank = svd.rank();
  for (Eigen::Index k = 0; k < 3; ++k) {
    (k < rank ? s.normals : s.free).push_back(svd.matrixV().col(k));
  }
  return s;
}

// Whether direction d is along an axis of R (returns the axis or -1).
int AlongAxis(const Eigen::Matrix3d& R, const Eigen::Vector3d& d) {
  for (int k = 0; k < 3; ++k) {
    if (Parallel(R.col(k), d)) return k;
  }
  return -1;
}

// A frame lined up with the subspace: the preferred frame if it already is, else one turned so.
RigidTransform LineUp(const RigidTransform& preferred, const Subspace& s) {
  const Eigen::Matrix3d& R = preferred.rotation();
  Eigen::Vector3d z;
  if (s.free.size() == 1) {
    if (AlongAxis(R, s.free[0]) >= 0) return preferred;
    z = s.free[0];
  } else if (s.free.size() == 2) {
    if (AlongAxis(R, s.normals[0]) >= 0) return preferred;
    z = s.normals[0];
  } else {
    return preferred;
  }
  // Keep the preferred x as far as possible.
  Eigen::Vector3d x = Perp(R.col(0), z);
  if (x.norm() < 1e-6) x = Perp(R.col(1), z);
  x.normalize();
  Eigen::Matrix3d N;
  N.col(0) = x;
  N.col(1) = z.cross(x);
  N.col(2) = z;
  return RigidTransform(N, preferred.translation());
}

// The subspace as a (flat) box in B, which is lined up with it.
Box3 SubspaceBox(const Subspace& s, const RigidTransform& X_WB) {
  Box3 box = Box3::Unbounded();
  const Eigen::Vector3d p_B = X_WB.inverse() * s.point;
  // B's axes across every free direction are fixed.
  for (int k = 0; k < 3; ++k) {
    bool across = true;
    for (const Eigen::Vector3d& f : s.free)
      across = across && std::abs(X_WB.rotation().col(k).dot(f)) < 1e-9;
    if (across) box.SetAxis(k, Interval::Point(p_B[k]));
  }
  return box;
}

// The part of a box on the subspace (a flat box of B, fixed along its constrained axes), within
// rounding: a box that reaches a fixed coordinate is snapped onto it, so that the same plane
// computed two ways stays the same plane.
Box3 OnSubspace(const Box3& b, const Box3& sub_B) {
  if (b.IsEmpty()) return b;
  constexpr double kSnap = 1e-9;
  Box3 out = b.Intersect(sub_B);
  for (int k = 0; k < 3; ++k) {
    if (sub_B.lo[k] != sub_B.hi[k]) continue;
    const double c = sub_B.lo[k];
    if (c < b.lo[k] - kSnap || c > b.hi[k] + kSnap) return Box3::Empty();
    out.lo[k] = out.hi[k] = c;
  }
  return out.IsEmpty() ? Box3::Empty() : out;
}

BoxSet3 OnSubspace(const BoxSet3& set, const Box3& sub_B) {
  return set.Map([&](const Box3& b) { return OnSubspace(b, sub_B); });
}

// Sets given in F expressed in B, on the subspace, within the universe.
struct InB {
  BoxSet3 all, some;
  bool approximated = false;
};

InB ToBase(const AtomSets& a, const RigidTransform& X_WB, const Subspace& s, const Box3& universe_W,
           const spatial::CoverOptions& cover) {
  InB out;
  const RigidTransform X_BF = X_WB.inverse() * a.X_WF;
  const Box3 universe_B = spatial::BoundingBoxInFrame(universe_W, X_WB.inverse());
  const Box3 sub_B = SubspaceBox(s, X_WB).Intersect(universe_B);
  if (spatial::AxesAligned(X_BF.rotation())) {
    auto map = [&](const BoxSet3& set) {
      return set.Map(
          [&](const Box3& b) { return OnSubspace(spatial::BoundingBoxInFrame(b, X_BF), sub_B); });
    };
    out.all = map(a.all_F);
    out.some = map(a.some_F);
    return out;
  }
  out.approximated = true;
  const RigidTransform X_FB = X_BF.inverse();
  const Eigen::Vector3d p_B = X_WB.inverse() * s.point;
  if (s.free.empty()) {
    // A single point: in or out.
    const Eigen::Vector3d p_F = X_FB * p_B;
    out.all = a.all_F.Contains(p_F, 1e-9) ? BoxSet3(Box3::Point(p_B)) : BoxSet3();
    out.some = a.some_F.Contains(p_F, 1e-9) ? BoxSet3(Box3::Point(p_B)) : BoxSet3();
    return out;
  }
  if (s.free.size() == 1) {
    // A line along B's axis k: clip it to each box of F exactly.
    const int k = AlongAxis(X_WB.rotation(), s.free[0]);
    Eigen::Vector3d e_B = Eigen::Vector3d::Zero();
    e_B[k] = 1;
    const Eigen::Vector3d o_F = X_FB * p_B;
    const Eigen::Vector3d e_F = X_FB.RotateVector(e_B);
    auto clip = [&](const BoxSet3& set) {
      std::vector<Box3> boxes;
      for (const Box3& b : set.boxes()) {
        Interval t = Interval::Unbounded();
        for (int j = 0; j < 3; ++j) {
          if (std::abs(e_F[j]) < 1e-12) {
            if (o_F[j] < b.lo[j] - 1e-9 || o_F[j] > b.hi[j] + 1e-9) t = Interval::Empty();
            continue;
          }
          const double t0 = (b.lo[j] - o_F[j]) / e_F[j], t1 = (b.hi[j] - o_F[j]) / e_F[j];
          t = t.Intersect({std::min(t0, t1), std::max(t0, t1)});
        }
        if (t.IsEmpty()) continue;
        Box3 line = Box3::Point(p_B);
        line.lo[k] = p_B[k] + t.lo;
        line.hi[k] = p_B[k] + t.hi;
        boxes.push_back(line.Intersect(universe_B));
      }
      return BoxSet3::FromBoxes(boxes);
    };
    out.all = clip(a.all_F);
    out.some = clip(a.some_F);
    return out;
  }
  // A plane or all of space: covers of each box (thickened a hair when flat), from inside for
  // `all` and from outside for `some`.
  const Box3 universe_F = spatial::BoundingBoxInFrame(universe_W, a.X_WF.inverse());
  auto cover_set = [&](const BoxSet3& set, bool inner) {
    BoxSet3 result;
    for (const Box3& b : set.boxes()) {
      Box3 clipped = b.Intersect(universe_F);
      if (clipped.IsEmpty()) continue;
      for (int j = 0; j < 3; ++j) {
        if (clipped.hi[j] - clipped.lo[j] < 1e-6) {
          clipped.lo[j] -= 1e-6;
          clipped.hi[j] += 1e-6;
        }
      }
      const ConvexPolyhedron poly = ConvexPolyhedron::FromBox(clipped, a.X_WF);
      const BoxSet3 c =
          inner ? spatial::InnerCover(poly, X_WB, cover) : spatial::OuterCover(poly, X_WB, cover);
      result = result.Union(c);
    }
    return OnSubspace(result, sub_B);
  };
  out.all = cover_set(a.all_F, true);
  out.some = cover_set(a.some_F, false);
  return out;
}

// --- 4. No shared volume ---

struct Motion {
  bool rotate = false;
  Eigen::Vector3d axis_W;
  Interval range;
};

// The object's volume over a box b of reference-point positions (in B) and the orientation range,
// with the motions it must be free to make; `with_translation` false leaves out b (the rotation
// volume about the box's center).
spatial::SpatialObject VolumeOver(const ConstraintScene& cs, const OrientationRange& omega,
                                  const Eigen::Vector3d& q_O, const RigidTransform& X_WB,
                                  const Box3& b, const std::vector<Motion>& motions,
                                  bool with_translation) {
  using spatial::PoseUncertainty;
  const Eigen::Vector3d pivot_W = X_WB * b.Center();
  const Eigen::Matrix3d& R0 = omega.R_WO0;
  const SceneModel& scene = *cs.scene;
  spatial::SpatialObject obj = spatial::PartObject(
      scene.part(cs.object_part), RigidTransform(R0, pivot_W - R0 * q_O), cs.object_part);
  auto frame_along = [&](const Eigen::Vector3d& z) {
    return RigidTransform(MinimalRotation(Eigen::Vector3d::UnitZ(), z.normalized()), pivot_W);
  };
  auto hull = [](const AngleSet& s) {
    if (s.IsFull()) return Interval(0.0, 2 * kPi);
    if (auto p = s.SinglePoint()) return Interval::Point(*p);
    Interval h;
    for (const spatial::AngleInterval& a : s.Arcs()) h = h.Hull({a.start, a.end()});
    return h.Length() > 2 * kPi ? Interval(0.0, 2 * kPi) : h;
  };
  auto turn = [&](const Eigen::Vector3d& axis, const Interval& range) {
    if (range.IsPoint()) {
      if (range.lo != 0)
        obj = obj.Moved(RigidTransform(RotationAbout(axis, range.lo),
                                       pivot_W - RotationAbout(axis, range.lo) * pivot_W));
      return;
    }
    PoseUncertainty u;
    u.rot_z = range;
    obj = spatial::InteractionVolumeObject(obj, frame_along(axis), pivot_W, u);
  };
  using K = OrientationRange::Kind;
  if (omega.kind == K::kAny) {
    // Any orientation: turning about x, z and x again reaches every rotation (Euler angles).
    turn(Eigen::Vector3d::UnitX(), {0.0, 2 * kPi});
    turn(Eigen::Vector3d::UnitZ(), {0.0, 2 * kPi});
    turn(Eigen::Vector3d::UnitX(), {0.0, 2 * kPi});
  } else {
    if (omega.kind == K::kAxisSpin) turn(R0 * omega.spin_O, hull(omega.psi));
    turn(omega.axis_W, hull(omega.theta));
  }
  for (const Motion& m : motions) {
    if (m.rotate) turn(m.axis_W, m.range);
  }
  PoseUncertainty u;
  if (with_translation) u.translation = Box3(b.lo - b.Center(), b.hi - b.Center());
  for (const Motion& m : motions) {
    if (m.rotate) continue;
    const Eigen::Vector3d e_B = X_WB.inverse().RotateVector(m.axis_W);
    u.translation =
        u.translation.Plus(Box3(e_B * m.range.lo, e_B * m.range.lo).Hull(e_B * m.range.hi));
  }
  if (!u.IsZero()) obj = spatial::InteractionVolumeObject(obj, X_WB, pivot_W, u);
  return obj;
}

struct Blocked {
  BoxSet3 free_B;
  std::vector<std::string> by;
};

Blocked RemoveCollisions(const ConstraintScene& cs, const spatial::SpatialWorld& world,
                         const OrientationRange& omega, const Eigen::Vector3d& q_O,
                         const RigidTransform& X_WB, const BoxSet3& positions,
                         const std::vector<Motion>& motions, const SolveOptions& options,
                         spatial::IntersectionStats* stats) {
  Blocked out;
  std::vector<Box3> boxes = positions.boxes();
  if (static_cast<int>(boxes.size()) > options.max_collision_boxes) {
    // Too many to test one by one: test their hull (conservative, one intersection).
    boxes = {positions.Bounds()};
  }
  // The rotation volume's boxes relative to the reference point (the same for every position).
  const Box3 origin = Box3::Point(Eigen::Vector3d::Zero());
  const spatial::SpatialObject rot = VolumeOver(cs, omega, q_O, X_WB, origin, motions, false);
  std::vector<Box3> targets;
  for (const spatial::Solid& s : rot.solids) {
    targets.push_back(s.poly_W.BoundingBoxIn(X_WB.inverse()).Shifted(-origin.Center()));
  }
  for (const Box3& b : boxes) {
    const spatial::SpatialObject iv = VolumeOver(cs, omega, q_O, X_WB, b, motions, true);
    const spatial::IntersectionReport report = spatial::Intersect(world, iv, X_WB);
    *stats += report.stats;
    BoxSet3 candidates = positions.Intersect(b);
    if (report.empty()) {
      out.free_B = out.free_B.Union(candidates);
      continue;
    }
    std::vector<Box3> obstacles;
    for (const spatial::IntersectionVolume& v : report.volumes) {
      if (std::find(out.by.begin(), out.by.end(), v.world_label) == out.by.end())
        out.by.push_back(v.world_label);
      for (const ConvexPolyhedron& piece : v.pieces_W) {
        const BoxSet3 c = spatial::OuterCover(piece, X_WB, options.collision_cover);
        obstacles.insert(obstacles.end(), c.boxes().begin(), c.boxes().end());
      }
    }
    out.free_B = out.free_B.Union(spatial::CollisionFreeCenters(candidates, obstacles, targets));
  }
  return out;
}

// --- Evaluation in a frame (for NOT) ---

struct Sets {
  BoxSet3 all, some;
  bool unsupported = false;
  std::string why;
  SourceLocation where;
};

Sets EvaluateInFrame(const Expr& e, const ConstraintScene& cs, const OrientationRange& omega,
                     const Eigen::Vector3d& q_O, const RigidTransform& X_WB, const Box3& universe_W,
                     const SolveOptions& options) {
  Subspace all_space = SolvePlanes({}, Eigen::Vector3d::Zero());
  const Box3 universe_B = spatial::BoundingBoxInFrame(universe_W, X_WB.inverse());
  Sets out;
  switch (e.op) {
    case Expr::Op::kAtom: {
      if (e.atom.relation == Relation::kFreeToMove || e.atom.relation == Relation::kFreeToRotate) {
        out.unsupported = true;
        out.why = e.text +
                  ": FREE-TO-MOVE and FREE-TO-ROTATE are supported only as constraints that must "
                  "hold, not under NOT";
        out.where = e.loc;
        return out;
      }
      const AtomSets a = EvaluateAtom(e.atom, cs, omega, q_O);
      if (a.unsupported) {
        out.unsupported = true;
        out.why = a.why;
        out.where = e.loc;
        return out;
      }
      const InB b = ToBase(a, X_WB, all_space, universe_W, options.cover);
      out.all = b.all;
      out.some = b.some;
      return out;
    }
    case Expr::Op::kAnd:
    case Expr::Op::kOr: {
      const bool is_and = e.op == Expr::Op::kAnd;
      bool first = true;
      for (const Expr& c : e.children) {
        Sets s = EvaluateInFrame(c, cs, omega, q_O, X_WB, universe_W, options);
        if (s.unsupported) return s;
        if (first) {
          out = s;
          first = false;
        } else if (is_and) {
          out.all = out.all.Intersect(s.all);
          out.some = out.some.Intersect(s.some);
        } else {
          out.all = out.all.Union(s.all);
          out.some = out.some.Union(s.some);
        }
      }
      return out;
    }
    case Expr::Op::kNot: {
      Sets s = EvaluateInFrame(e.children[0], cs, omega, q_O, X_WB, universe_W, options);
      if (s.unsupported) return s;
      // Sound complements: nowhere valid for some orientation is invalid for all of them.
      out.all = s.some.Complement(universe_B);
      out.some = s.all.Complement(universe_B);
      return out;
    }
  }
  return out;
}

std::string MotionNote(const Atom& a) {
  return fmt::format("{}: {}", ToString(a.relation), a.text);
}

}  // namespace

spatial::Box3 DefaultUniverse(const SceneModel& scene) {
  const Eigen::Vector3d s = scene.table.size;
  return Box3({-s.x() / 2, -s.y() / 2, -s.z()}, {s.x() / 2, s.y() / 2, std::max(s.x(), s.y())});
}

RangeSet SolveRanges(const Expr& constraint, const ConstraintScene& cs,
                     const SolveOptions& options) {
  RangeSet result;
  const Box3 universe_W = options.universe_W.value_or(DefaultUniverse(*cs.scene));
  std::vector<Alternative> alternatives;
  if (!Expand(constraint, static_cast<std::size_t>(options.max_alternatives), &alternatives)) {
    result.status = RangeStatus::kTooComplex;
    result.message =
        fmt::format("the ORs of this constraint multiply into more than {} alternatives",
                    options.max_alternatives);
    result.where = constraint.loc;
    return result;
  }
  spatial::WorldOptions wo;
  wo.exclude_parts = {cs.object_part};
  const spatial::SpatialWorld world = spatial::BuildSceneWorld(*cs.scene, cs.poses, wo);
  std::string first_empty, first_unsupported;
  SourceLocation empty_at, unsupported_at;
  bool any_ok = false;
  for (const Alternative& alt : alternatives) {
    for (const Choice& choice : ChooseOrientations(alt, cs)) {
      PoseRange range;
      range.constraints = alt.text;
      range.orientation = choice.omega;
      range.p_O_ref = choice.q_O;
      range.reference = choice.reference;
      auto give_up = [&](bool unsupported, const std::string& why, const SourceLocation& where) {
        if (unsupported && first_unsupported.empty()) {
          first_unsupported = why;
          unsupported_at = where;
        }
        if (!unsupported && first_empty.empty()) {
          first_empty = why;
          empty_at = where;
        }
        range.notes.push_back(why);
        result.ranges.push_back(range);
      };
      if (choice.unsupported) {
        give_up(true, choice.why, choice.where);
        continue;
      }
      if (choice.dead) {
        give_up(false, choice.why, choice.where);
        continue;
      }
      // Positions are computed for the exact constraints (ALMOST's angle only widens the
      // orientation range).
      const OrientationRange omega = choice.omega.WithoutTilt();
      std::vector<AtomSets> sets;
      std::vector<std::pair<Eigen::Vector3d, double>> planes;
      std::vector<Motion> motions;
      bool stop = false;
      for (const Expr* e : alt.atoms) {
        AtomSets a = EvaluateAtom(e->atom, cs, omega, choice.q_O);
        if (a.unsupported) {
          give_up(true, a.why, e->loc);
          stop = true;
          break;
        }
        if (a.all_F.IsEmpty() && a.some_F.IsEmpty()) {
          give_up(false, a.why.empty() ? e->text + " allows no position" : a.why, e->loc);
          stop = true;
          break;
        }
        if (e->atom.relation == Relation::kFreeToMove ||
            e->atom.relation == Relation::kFreeToRotate) {
          Motion m{e->atom.relation == Relation::kFreeToRotate, e->atom.axis_W, e->atom.motion};
          if (!m.rotate && m.range.IsEmpty()) {
            // No range given: free to move by its own size along the axis.
            const spatial::SpatialObject o =
                spatial::PartObject(cs.scene->part(cs.object_part), {}, cs.object_part);
            const Box3 bb = o.Bounds();
            m.range = {0.0, std::abs(m.axis_W.dot(bb.Size()))};
          }
          motions.push_back(m);
          range.notes.push_back(MotionNote(e->atom));
        }
        planes.insert(planes.end(), a.planes_W.begin(), a.planes_W.end());
        range.notes.insert(range.notes.end(), a.notes.begin(), a.notes.end());
        sets.push_back(std::move(a));
      }
      if (stop) continue;
      const Eigen::Vector3d hint_q = cs.X_WO_hint * choice.q_O;
      const Subspace s = SolvePlanes(planes, hint_q);
      if (!s.consistent) {
        give_up(false,
                "the constraint planes of " + alt.text + " are parallel at different distances",
                constraint.loc);
        continue;
      }
      // The base frame: the first constraint's base, lined up with the subspace (III.2.5).
      RigidTransform preferred;
      std::string base = "T";
      if (!alt.atoms.empty()) std::tie(preferred, base) = BaseFrameOf(alt.atoms[0]->atom, cs);
      range.X_WB = LineUp(preferred, s);
      range.base = range.X_WB.rotation().isApprox(preferred.rotation(), 1e-12)
                       ? base
                       : base + " (turned to the constraint line)";
      if (range.base != base)
        range.notes.push_back(
            "the constraint planes are not perpendicular (Fig 3.3): the base frame is turned so "
            "that their line is one of its axes");
      const Box3 universe_B = spatial::BoundingBoxInFrame(universe_W, range.X_WB.inverse());
      const Box3 sub_B = SubspaceBox(s, range.X_WB);
      range.all_B = BoxSet3(OnSubspace(universe_B, sub_B));
      range.some_B = range.all_B;
      for (const AtomSets& a : sets) {
        const InB b = ToBase(a, range.X_WB, s, universe_W, options.cover);
        if (b.approximated)
          range.notes.push_back("the ranges of " + a.frame +
                                " are not aligned with the base frame: covered by aligned boxes");
        range.all_B = range.all_B.Intersect(b.all);
        range.some_B = range.some_B.Intersect(b.some);
      }
      bool unsupported = false;
      for (const Expr* n : alt.nots) {
        Sets ns = EvaluateInFrame(*n, cs, omega, choice.q_O, range.X_WB, universe_W, options);
        if (ns.unsupported) {
          give_up(true, ns.why, ns.where);
          unsupported = true;
          break;
        }
        range.all_B = range.all_B.Intersect(ns.all);
        range.some_B = range.some_B.Intersect(ns.some);
      }
      if (unsupported) continue;
      if (options.avoid_collisions && !range.all_B.IsEmpty()) {
        const Blocked blocked = RemoveCollisions(cs, world, omega, choice.q_O, range.X_WB,
                                                 range.all_B, motions, options, &result.stats);
        range.all_B = blocked.free_B;
        if (!blocked.by.empty()) {
          std::string by;
          for (const std::string& b : blocked.by) by += (by.empty() ? "" : ", ") + b;
          range.notes.push_back("no shared volume: positions where it would meet " + by +
                                " removed");
        }
      } else if (!motions.empty() && !options.avoid_collisions) {
        range.notes.push_back(
            "FREE-TO-MOVE / FREE-TO-ROTATE need the collision check, which was turned off");
      }
      // Lines and points left between obstacles that fit the object exactly are kept only when
      // nothing larger is free (they are usually the seams of the obstacles' box covers).
      const int dim = static_cast<int>(s.free.size());
      auto thick = [](const Box3& b) {
        return static_cast<int>((b.Size().array() > 1e-6).count());
      };
      std::vector<Box3> kept;
      for (const Box3& b : range.all_B.boxes()) {
        if (thick(b) == dim) kept.push_back(b);
      }
      if (dim > 0 && !kept.empty() && kept.size() < range.all_B.size())
        range.all_B = BoxSet3::FromBoxes(kept);
      if (range.all_B.IsEmpty()) {
        std::string why =
            "no position satisfies " + alt.text + " for every orientation of its range" +
            (options.avoid_collisions ? " without sharing volume with the scene" : "");
        if (!omega.IsFixed() && !range.some_B.IsEmpty()) {
          why += "; its orientation is not fixed (" +
                 omega.ToString(range.X_WB.rotation().transpose(), range.base) +
                 "): add a constraint that fixes it, e.g. FACING+ or ALIGNED";
        }
        give_up(false, why, constraint.loc);
        continue;
      }
      any_ok = true;
      result.ranges.push_back(std::move(range));
    }
  }
  if (any_ok) {
    result.status = RangeStatus::kOk;
    if (!first_unsupported.empty())
      result.message = "some alternatives are not supported: " + first_unsupported;
    // Keep only the ranges found.
    std::erase_if(result.ranges, [](const PoseRange& r) { return r.all_B.IsEmpty(); });
    return result;
  }
  if (!first_unsupported.empty()) {
    result.status = RangeStatus::kUnsupported;
    result.message = first_unsupported;
    result.where = unsupported_at;
  } else {
    result.status = RangeStatus::kEmpty;
    result.message = first_empty.empty() ? "no position satisfies the constraints" : first_empty;
    result.where = empty_at;
  }
  return result;
}

RangeSet SolveRanges(const std::vector<sexpr::Node>& forms, const ConstraintScene& cs,
                     const SolveOptions& options) {
  Expr all;
  all.op = Expr::Op::kAnd;
  for (const sexpr::Node& f : forms) {
    all.children.push_back(ParseConstraint(f, cs));
    all.text += (all.text.empty() ? "" : " ") + all.children.back().text;
  }
  if (!forms.empty()) all.loc = forms[0].loc;
  if (all.children.size() == 1) return SolveRanges(all.children[0], cs, options);
  return SolveRanges(all, cs, options);
}

std::string_view ToString(RangeStatus s) {
  switch (s) {
    case RangeStatus::kOk:
      return "ok";
    case RangeStatus::kEmpty:
      return "empty";
    case RangeStatus::kUnsupported:
      return "unsupported";
    case RangeStatus::kTooComplex:
      return "too-complex";
  }
  return "?";
}

RigidTransform PoseRange::Pose(const Eigen::Vector3d& p_B, double theta, double psi) const {
  const Eigen::Matrix3d R = orientation.Rotation(theta, psi);
  const Eigen::Vector3d p_W = X_WB * p_B;
  return RigidTransform::FromNearlyOrthonormal(R, p_W - R * p_O_ref);
}

std::optional<RigidTransform> PoseRange::SomePose() const {
  if (all_B.IsEmpty()) return std::nullopt;
  double theta = 0, psi = 0;
  if (!orientation.theta.Arcs().empty()) theta = orientation.theta.Arcs()[0].start;
  if (!orientation.psi.Arcs().empty()) psi = orientation.psi.Arcs()[0].start;
  return Pose(all_B.boxes()[0].Center(), theta, psi);
}

}  // namespace lama::constraints
