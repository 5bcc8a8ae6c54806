#include "planner/pickplace/prune.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/spatial/swept_volume.h"

namespace lama::pickplace {
namespace {

using spatial::AngleSet;
using spatial::Box2;
using spatial::Box3;
using spatial::BoxSet2;
using spatial::Interval;

constexpr double kPi = 3.14159265358979323846;
constexpr int kFingers = 0;  // PGSET[1]'s query solids: the fingers' disc, the wrist's

// The angles of a period-pi set as intervals within [0, pi].
std::vector<Interval> HalfTurnIntervals(const AngleSet& s) {
  std::vector<Interval> out;
  if (s.IsFull()) return {Interval(0, kPi)};
  for (const spatial::AngleInterval& a : s.Arcs()) {
    if (a.end() <= kPi + 1e-12) {
      out.emplace_back(a.start, std::min(kPi, a.end()));
    } else {
      out.emplace_back(a.start, kPi);
      out.emplace_back(0, a.end() - kPi);
    }
  }
  return out;
}

// The directions delta (relative to the wrist's x) at which a WX x WY rectangle centered on the
// axis reaches radius r0: |cos| <= a / r0 and |sin| <= b / r0 (a star-shaped region, so these
// contain the directions at which it reaches any larger radius).
AngleSet WristReach(double a, double b, double r0) {
  AngleSet c = AngleSet::Full(), s = AngleSet::Full();
  if (a < r0) {
    const double t = std::acos(a / r0);
    c = AngleSet::Arc(t, kPi - 2 * t).Union(AngleSet::Arc(kPi + t, kPi - 2 * t));
  }
  if (b < r0) {
    const double t = std::asin(b / r0);
    s = AngleSet::Arc(-t, 2 * t).Union(AngleSet::Arc(kPi - t, 2 * t));
  }
  return c.Intersect(s);
}

struct Pruner {
  const Gset& g;
  const PruneContext& ctx;
  RigidTransform X_WL;
  Eigen::Vector3d d_L;
  PrunedGset out;

  // Removes `blocked` (in gset coordinates) and records who did it: every obstacle that blocks
  // part of the full range is named, whichever removed it first.
  void Remove(const Box2& blocked, const std::string& object, const std::string& solid,
              const std::string& piece) {
    const BoxSet2 hit = g.range.Intersect(blocked);
    if (hit.Dimension() < 2) return;
    out.legal = out.legal.Subtract(blocked);
    const Box2 removed = hit.Bounds();
    for (Blocker& b : out.blocked_by) {
      if (b.object == object && b.solid == solid && b.hand_piece == piece) {
        b.removed = b.removed.Hull(removed);
        return;
      }
    }
    out.blocked_by.push_back({object, solid, piece, removed});
  }

  // Keeps the tips whose hand origin (and its end after the motion) lies within axis travel.
  void Reach(const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& origin_W, bool linear) {
    const RobotModel& robot = *ctx.robot;
    const Axis axes[3] = {Axis::kX, Axis::kY, Axis::kZ};
    // The origin is affine in the coordinates for the LGSETs, and independent of theta for
    // PGSET[1] and PGSET[3] (x, y) and linear in z: solve each travel limit on the range's bounds.
    const Box2 bounds = out.legal.Bounds();
    if (bounds.IsEmpty()) return;
    const Eigen::Vector3d d_W = X_WL.RotateVector(d_L);
    const Eigen::Vector3d o = origin_W(Eigen::Vector2d::Zero());
    const Eigen::Vector3d ex = origin_W(Eigen::Vector2d::UnitX()) - o;
    const Eigen::Vector3d ey = origin_W(Eigen::Vector2d::UnitY()) - o;
    for (int k = 0; k < 3; ++k) {
      const AxisSpec& spec = robot.axis(axes[k]);
      if (!spec.present) continue;
      for (double shift : {0.0, d_W[k]}) {
        // o_k + shift + u.x ex_k + u.y ey_k in [min, max]; PGSETs: ex = 0 (theta).
        const double ck = o[k] + shift;
        const double gx = linear ? ex[k] : 0.0, gy = ey[k];
        Box2 keep(Eigen::Vector2d(-1e6, -1e6), Eigen::Vector2d(1e6, 1e6));
        bool all_out = false;
        if (std::abs(gx) > 1e-12 && std::abs(gy) < 1e-12) {
          const double a = (spec.min - ck) / gx, b = (spec.max - ck) / gx;
          keep.SetAxis(0, Interval(std::min(a, b), std::max(a, b)));
        } else if (std::abs(gy) > 1e-12 && std::abs(gx) < 1e-12) {
          const double a = (spec.min - ck) / gy, b = (spec.max - ck) / gy;
          keep.SetAxis(1, Interval(std::min(a, b), std::max(a, b)));
        } else if (std::abs(gx) < 1e-12 && std::abs(gy) < 1e-12) {
          all_out = ck < spec.min - 1e-9 || ck > spec.max + 1e-9;
        } else {
          continue;  // an oblique frame: not accessible anyway
        }
        const BoxSet2 kept = all_out ? BoxSet2() : out.legal.Intersect(keep);
        if (kept.Volume() < out.legal.Volume() - 1e-15 || kept.size() < out.legal.size()) {
          out.blocked_by.push_back(
              {"ROBOT", fmt::format("{} travel", ToString(axes[k])), "reach", bounds});
          out.legal = kept;
        }
      }
    }
  }

  // One INTERSECTION of the hand's volumes over the gset with the world. `radii[i] > 0` makes
  // volume i the 16-gon prism about L's z containing that disc over the box's z range.
  spatial::IntersectionReport Query(const std::vector<std::string>& labels,
                                    const std::vector<Box3>& boxes_L,
                                    const std::vector<double>& radii, bool sweep,
                                    const spatial::IntersectOptions& options) {
    spatial::SpatialObject q;
    q.name = "HAND-OVER-GSET";
    q.kind = spatial::ObjectKind::kVolume;
    for (std::size_t i = 0; i < boxes_L.size(); ++i) {
      spatial::ConvexPolyhedron poly;
      if (radii.empty() || radii[i] <= 0) {
        poly = spatial::ConvexPolyhedron::FromBox(boxes_L[i], X_WL);
      } else {
        std::vector<Eigen::Vector2d> polygon;
        const double R = radii[i] / std::cos(kPi / 16);
        for (int k = 0; k < 16; ++k)
          polygon.emplace_back(R * std::cos(2 * kPi * k / 16), R * std::sin(2 * kPi * k / 16));
        poly = spatial::ConvexPolyhedron::Prism(polygon, boxes_L[i].Axis(2), X_WL);
      }
      q.solids.push_back(spatial::MakeSolid(labels[i], std::move(poly)));
    }
    const Eigen::Vector3d d_W = X_WL.RotateVector(d_L);
    if (sweep && d_W.norm() > 1e-12) q = spatial::SweepTranslation(q, d_W);
    return spatial::Intersect(*ctx.world, q, X_WL, options);
  }

  bool Moving() const { return d_L.norm() > 1e-12; }

  // The intersections to prune with. Held still: one INTERSECTION with the whole world. Moving:
  // the rest of the part moves with the hand, so it is met where the part is (one INTERSECTION
  // with the part alone), and the rest of the world along the motion (one with the hand's volumes
  // swept, the part left out); `swept` tells which volumes come from the second.
  std::vector<spatial::IntersectionVolume> Volumes(const std::vector<std::string>& labels,
                                                   const std::vector<Box3>& boxes_L,
                                                   const std::vector<double>& radii,
                                                   std::vector<bool>* swept) {
    std::vector<spatial::IntersectionVolume> volumes;
    auto add = [&](const spatial::IntersectionReport& rep, bool is_swept) {
      volumes.insert(volumes.end(), rep.volumes.begin(), rep.volumes.end());
      swept->insert(swept->end(), rep.volumes.size(), is_swept);
      out.stats += rep.stats;
    };
    if (!Moving()) {
      add(Query(labels, boxes_L, radii, false, {}), false);
      return volumes;
    }
    spatial::IntersectOptions part_only, rest;
    for (int o = 0; o < static_cast<int>(ctx.world->objects().size()); ++o)
      if (o != ctx.part_object) part_only.ignore_objects.push_back(o);
    rest.ignore_objects = {ctx.part_object};
    add(Query(labels, boxes_L, radii, false, part_only), false);
    add(Query(labels, boxes_L, radii, true, rest), true);
    return volumes;
  }

  bool GraspedSolid(const spatial::IntersectionVolume& v) const {
    if (v.world.object != ctx.part_object) return false;
    return ctx.world->object(v.world.object)
               .solids.at(static_cast<std::size_t>(v.world.solid))
               .component == g.component;
  }

  // An obstacle piece's box in L, grown by the reverse of the motion when it was met along it.
  Box3 Grown(const Box3& b, bool swept) const { return swept ? b.Hull(b.Shifted(-d_L)) : b; }

  void PruneLinear() {
    const HandModel& hand = ctx.robot->hand;
    const double FX = hand.finger_size.x(), FY = hand.finger_size.y(), FZ = hand.finger_size.z();
    const double WX = hand.wrist_size.x(), WY = hand.wrist_size.y(), WZ = hand.wrist_size.z();
    const Box2 r = out.legal.Bounds();
    const double hg = g.half_gap;
    const Box3 finger_plus(Eigen::Vector3d(r.lo.x() - FY / 2, r.lo.y(), hg),
                           Eigen::Vector3d(r.hi.x() + FY / 2, r.hi.y() + FZ, hg + FX));
    Box3 finger_minus = finger_plus;
    finger_minus.SetAxis(2, Interval(-hg - FX, -hg));
    const Box3 wrist(Eigen::Vector3d(r.lo.x() - WY / 2, r.lo.y() + FZ, -WX / 2),
                     Eigen::Vector3d(r.hi.x() + WY / 2, r.hi.y() + FZ + WZ, WX / 2));
    std::vector<bool> swept;
    const std::vector<spatial::IntersectionVolume> volumes =
        Volumes({"HAND FINGER+ OVER GSET", "HAND FINGER- OVER GSET", "HAND WRIST OVER GSET"},
                {finger_plus, finger_minus, wrist}, {}, &swept);
    for (std::size_t i = 0; i < volumes.size(); ++i) {
      const spatial::IntersectionVolume& v = volumes[i];
      const bool is_finger = v.query_solid != 2;
      if (is_finger && GraspedSolid(v)) continue;  // the fingers rest on it
      const std::string& object = ctx.world->object(v.world.object).name;
      for (const Box3& piece : v.piece_boxes_G) {
        const Box3 b = Grown(piece, swept[i]);
        if (is_finger) {
          Remove(Box2(Eigen::Vector2d(b.lo.x() - FY / 2, b.lo.y() - FZ),
                      Eigen::Vector2d(b.hi.x() + FY / 2, b.hi.y())),
                 object, v.world_label, "fingers");
        } else {
          const bool literal = ctx.options.thesis_wrist_rule;
          Remove(Box2(Eigen::Vector2d(b.lo.x() - WY / 2, literal ? -1e6 : b.lo.y() - FZ - WZ),
                      Eigen::Vector2d(b.hi.x() + WY / 2, literal ? b.hi.y() : b.hi.y() - FZ)),
                 object, v.world_label, "wrist");
        }
      }
    }
    const RigidTransform X = X_WL;
    Reach([X](const Eigen::Vector2d& u) { return X * Eigen::Vector3d(u.x(), u.y(), 0); }, true);
  }

  void RemoveAngles(const AngleSet& blocked_2pi, const Interval& z, const std::string& object,
                    const std::string& solid, const std::string& piece) {
    if (z.IsEmpty()) return;
    for (const Interval& th : HalfTurnIntervals(blocked_2pi.ModHalfTurn())) {
      Box2 b;
      b.SetAxis(0, th);
      b.SetAxis(1, z);
      Remove(b, object, solid, piece);
    }
  }

  void PrunePgset1() {
    const HandModel& hand = ctx.robot->hand;
    const double FX = hand.finger_size.x(), FY = hand.finger_size.y(), FZ = hand.finger_size.z();
    const double WX = hand.wrist_size.x(), WY = hand.wrist_size.y(), WZ = hand.wrist_size.z();
    const double R = g.half_gap;
    const Interval z = out.legal.Bounds().Axis(1);
    const double finger_outer = std::hypot(R + FX, FY / 2);
    const double wrist_outer = std::hypot(WX, WY) / 2;
    const Box3 fingers(Eigen::Vector3d(-finger_outer, -finger_outer, z.lo),
                       Eigen::Vector3d(finger_outer, finger_outer, z.hi + FZ));
    const Box3 wrist(Eigen::Vector3d(-wrist_outer, -wrist_outer, z.lo + FZ),
                     Eigen::Vector3d(wrist_outer, wrist_outer, z.hi + FZ + WZ));
    std::vector<bool> swept;
    const std::vector<spatial::IntersectionVolume> volumes =
        Volumes({"HAND FINGERS OVER GSET", "HAND WRIST OVER GSET"}, {fingers, wrist},
                {finger_outer, wrist_outer}, &swept);
    for (std::size_t i = 0; i < volumes.size(); ++i) {
      const spatial::IntersectionVolume& v = volumes[i];
      const bool is_finger = v.query_solid == kFingers;
      if (is_finger && GraspedSolid(v)) continue;
      const std::string& object = ctx.world->object(v.world.object).name;
      std::vector<spatial::AnnulusSection> sections;
      if (!swept[i]) {
        sections = spatial::CylindricalRanges(v, X_WL);
      } else {
        for (const Box3& piece : v.piece_boxes_G) {
          for (const spatial::AnnulusSection& s : spatial::SectionsOf(
                   spatial::ConvexPolyhedron::FromBox(Grown(piece, true), X_WL), X_WL))
            sections.push_back(s);
        }
      }
      for (const spatial::AnnulusSection& s : sections) {
        if (is_finger) {
          if (s.r.hi <= R) continue;  // inside the grasped cylinder's radius: between the fingers
          const double alpha = std::asin(std::min(1.0, FY / 2 / std::max(s.r.lo, R)));
          const AngleSet blocked =
              AngleSet::Arc(s.theta.start - alpha, std::min(2 * kPi, s.theta.width + 2 * alpha));
          RemoveAngles(blocked, Interval(s.z.lo - FZ, s.z.hi), object, v.world_label, "fingers");
        } else {
          const Interval zw(s.z.lo - FZ - WZ, s.z.hi - FZ);
          if (s.r.lo <= std::min(WX, WY) / 2) {
            // Within the circle every orientation of the wrist covers: raise the wrist (IV.4.2).
            RemoveAngles(AngleSet::Full(), zw, object, v.world_label, "wrist");
            continue;
          }
          // Rotate the wrist away: the orientations phi = psi - delta, psi on the section's arc,
          // delta where the rectangle reaches the section's inner radius (Fig 4.12).
          AngleSet blocked;
          for (const spatial::AngleInterval& d : WristReach(WX / 2, WY / 2, s.r.lo).Arcs()) {
            blocked = blocked.Union(
                AngleSet::Arc(s.theta.start - d.end(), std::min(2 * kPi, s.theta.width + d.width)));
          }
          RemoveAngles(blocked, zw, object, v.world_label, "wrist");
        }
      }
    }
    const RigidTransform X = X_WL;
    Reach([X](const Eigen::Vector2d& u) { return X * Eigen::Vector3d(0, 0, u.y()); }, false);
  }
};

}  // namespace

std::string_view ToString(GsetStatus status) {
  switch (status) {
    case GsetStatus::kClear:
      return "clear";
    case GsetStatus::kPartlyBlocked:
      return "partly-blocked";
    case GsetStatus::kBlocked:
      return "blocked";
    case GsetStatus::kInaccessible:
      return "inaccessible";
  }
  return "?";
}

GsetStatus PrunedGset::status() const {
  if (!accessible) return GsetStatus::kInaccessible;
  if (legal.IsEmpty() || legal.Volume() <= 1e-12) return GsetStatus::kBlocked;
  return blocked_by.empty() ? GsetStatus::kClear : GsetStatus::kPartlyBlocked;
}

PrunedGset Prune(const Gset& g, const RigidTransform& X_WP, const PruneContext& ctx,
                 const Eigen::Vector3d& d_W) {
  const RigidTransform X_WL = X_WP * g.X_PL;
  Pruner p{g, ctx, X_WL, X_WL.rotation().transpose() * d_W, {}};
  p.out.gset = g;
  p.out.legal = g.range;
  const RobotModel& robot = *ctx.robot;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double cos_tol = 1.0 - ctx.level_tolerance;
  if (IsLinear(g.kind)) {
    p.out.accessible = X_WL.rotation().col(1).dot(up) >= cos_tol;
    if (!p.out.accessible) p.out.reason = "its y axis is not the manipulator's z (IV.5)";
  } else if (g.kind == GsetKind::kPgset1) {
    p.out.accessible = X_WL.rotation().col(2).dot(up) >= cos_tol;
    if (!p.out.accessible) p.out.reason = "the cylinder's axis is not upright at this end (IV.5)";
  } else {
    p.out.accessible = false;
    const bool tilts = robot.axis(Axis::kRX).present || robot.axis(Axis::kRY).present;
    p.out.reason = tilts ? "pruning PGSET[2]/PGSET[3] for a hand that tilts is not implemented"
                         : "the hand turns only about its z: PGSET[2] and PGSET[3] need a "
                           "rotation about a horizontal axis (IV.5)";
  }
  if (p.out.accessible && Opening(g) > robot.hand.max_opening + 1e-12) {
    p.out.accessible = false;
    p.out.reason = fmt::format("the hand opens at most {:.4g} in, the gset needs {:.4g} in",
                               robot.hand.max_opening, Opening(g));
  }
  if (!p.out.accessible) {
    p.out.legal = spatial::BoxSet2();
    return p.out;
  }
  if (IsLinear(g.kind)) {
    p.PruneLinear();
  } else {
    p.PrunePgset1();
  }
  p.out.legal.Simplify();
  return p.out;
}

}  // namespace lama::pickplace
