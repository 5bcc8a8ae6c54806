#include "engine/spatial/contacts.h"

#include <algorithm>
#include <cmath>

#include "engine/common/units.h"
#include "engine/spatial/interaction_volume.h"
#include "engine/spatial/swept_volume.h"

namespace lama::spatial {
namespace {

bool Touches(const ConvexPolyhedron& moving, const Eigen::Vector3d& shift,
             const ConvexPolyhedron& piece, double inflate) {
  return !moving.Transformed(RigidTransform(shift)).Intersect(piece, inflate).IsEmpty();
}

// The displacements s in [0, len] along u at which `m` meets the convex `piece` (which lies in the
// volume m sweeps), to `tol`, rounded outwards.
Interval ExactTravel(const ConvexPolyhedron& m, const Eigen::Vector3d& u, double len,
                     const ConvexPolyhedron& piece, double inflate, double tol) {
  // A displacement known to touch: the piece's centroid x is in the swept volume, so x - s u lies
  // in m for s in an interval.
  const Eigen::Vector3d x = piece.Centroid();
  Interval s_in{0.0, len};
  for (const PolyFace& f : m.faces()) {
    // n . (x - s u) <= d  <=>  -(n . u) s <= d - n . x
    const double a = -f.plane.normal.dot(u);
    const double b = f.plane.offset - f.plane.normal.dot(x);
    if (std::abs(a) < 1e-15) {
      if (b < -1e-9) s_in = Interval::Empty();
      continue;
    }
    if (a > 0) {
      s_in.hi = std::min(s_in.hi, b / a);
    } else {
      s_in.lo = std::max(s_in.lo, b / a);
    }
  }
  if (s_in.IsEmpty()) return {0.0, len};  // numerically lost: the whole motion, conservatively
  const double mid = s_in.Center();
  if (!Touches(m, mid * u, piece, inflate)) return {0.0, len};
  auto bisect = [&](double touching, double apart) {
    // `touching` meets the piece, `apart` may not; narrow down to the boundary.
    for (int i = 0; i < 60 && std::abs(touching - apart) > tol / 4; ++i) {
      const double s = 0.5 * (touching + apart);
      (Touches(m, s * u, piece, inflate) ? touching : apart) = s;
    }
    return touching;
  };
  const double lo = Touches(m, Eigen::Vector3d::Zero(), piece, inflate) ? 0.0 : bisect(mid, 0.0);
  const double hi = Touches(m, len * u, piece, inflate) ? len : bisect(mid, len);
  return {std::max(0.0, lo - tol), std::min(len, hi + tol)};
}

// The angles in [a, b] at which `solid` (turning about A's z) may meet world solid `w`: the
// volume it sweeps over [a, b] (the hull of its vertices' arcs) is tested, and split in two while
// it touches and is wider than `tol`. Each test is conservative, so no touching angle is lost.
void RefineTurn(const ConvexPolyhedron& solid_A, const RigidTransform& X_WA, double a, double b,
                const SpatialWorld& world, SolidRef w, double inflate, double tol,
                IntersectionStats* stats, std::vector<Interval>* out) {
  PoseUncertainty turn;
  turn.rot_z = {a, b};
  SpatialObject piece;
  piece.solids.push_back(MakeSolid(
      "TURN", InteractionVolume(solid_A, Eigen::Vector3d::Zero(), turn).Transformed(X_WA)));
  ++stats->pair_tests;
  if (IntersectSolids(piece, 0, world.object(w.object), w.solid, inflate).empty()) return;
  if (b - a <= tol) {
    out->push_back({a, b});
    return;
  }
  const double mid = 0.5 * (a + b);
  RefineTurn(solid_A, X_WA, a, mid, world, w, inflate, tol, stats, out);
  RefineTurn(solid_A, X_WA, mid, b, world, w, inflate, tol, stats, out);
}

void MarkAmbiguous(std::vector<PotentialContact>* contacts) {
  for (std::size_t i = 0; i < contacts->size(); ++i) {
    for (std::size_t j = 0; j < contacts->size(); ++j) {
      PotentialContact& a = (*contacts)[i];
      const PotentialContact& b = (*contacts)[j];
      if (i == j || a.world.object == b.world.object) continue;
      if (!a.travel.Intersect(b.travel).IsEmpty()) a.ambiguous = true;
    }
  }
  std::stable_sort(contacts->begin(), contacts->end(),
                   [](const PotentialContact& a, const PotentialContact& b) {
                     return a.travel.Hull().lo < b.travel.Hull().lo;
                   });
}

}  // namespace

std::optional<double> ContactHistory::FirstContact() const {
  std::optional<double> first;
  for (const PotentialContact& c : contacts) {
    if (c.travel.IsEmpty()) continue;
    const double lo = c.travel.Hull().lo;
    if (!first || lo < *first) first = lo;
  }
  return first;
}

ContactHistory TranslationContacts(const SpatialWorld& world, const SpatialObject& moving,
                                   const Eigen::Vector3d& d, const IntersectOptions& options,
                                   double tolerance) {
  ContactHistory history;
  const double len = d.norm();
  std::vector<Eigen::Vector3d> vertices;
  for (const Solid& s : moving.solids) {
    vertices.insert(vertices.end(), s.poly_W.vertices().begin(), s.poly_W.vertices().end());
  }
  const Eigen::Vector3d origin = BoundingBox(vertices).Center();
  history.X_WP = len > 0 ? PathFrame(origin, d) : RigidTransform(origin);
  const Eigen::Vector3d u = len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();

  // Stage 1: one cuboid around the whole motion.
  SpatialObject envelope;
  envelope.name = "PATH BOX";
  if (len > 0) {
    envelope.solids.push_back(MakeSolid("PATH BOX", PathBox(vertices, origin, d).Polyhedron()));
  } else {
    envelope.solids.push_back(
        MakeSolid("PATH BOX", ConvexPolyhedron::FromBox(BoundingBox(vertices))));
  }
  IntersectOptions quick = options;
  quick.stop_at_first = true;
  const IntersectionReport first = Intersect(world, envelope, history.X_WP, quick);
  history.stats += first.stats;
  if (first.empty()) {
    history.clear = true;
    return history;
  }
  // Stage 2: every solid's exact swept volume.
  const SpatialObject swept = SweepTranslation(moving, d);
  const IntersectionReport report = Intersect(world, swept, history.X_WP, options);
  history.stats += report.stats;
  // Stage 3: travel ranges.
  for (const IntersectionVolume& v : report.volumes) {
    PotentialContact c;
    c.moving_solid = swept.solids[static_cast<std::size_t>(v.query_solid)].source;
    c.world = v.world;
    c.moving_label = moving.solids[static_cast<std::size_t>(c.moving_solid)].label;
    c.world_label = v.world_label;
    c.box_P = v.box_G;
    const ConvexPolyhedron& m = moving.solids[static_cast<std::size_t>(c.moving_solid)].poly_W;
    std::vector<Interval> travel;
    for (const ConvexPolyhedron& piece : v.pieces_W) {
      travel.push_back(ExactTravel(m, u, len, piece, options.inflate, tolerance));
    }
    c.travel = IntervalSet(travel);
    history.contacts.push_back(std::move(c));
  }
  MarkAmbiguous(&history.contacts);
  return history;
}

ContactHistory RotationContacts(const SpatialWorld& world, const SpatialObject& moving,
                                const RigidTransform& X_WA, double angle,
                                const IntersectOptions& options, double angle_tolerance) {
  ContactHistory history;
  history.X_WP = X_WA;
  const SpatialObject swept = SweepRotation(moving, X_WA, angle);
  const IntersectionReport report = Intersect(world, swept, X_WA, options);
  history.stats += report.stats;
  history.clear = report.empty();
  // Contacts of the same pair of solids are merged (a sweep is cut into several prisms).
  for (const IntersectionVolume& v : report.volumes) {
    const int source = swept.solids[static_cast<std::size_t>(v.query_solid)].source;
    PotentialContact* c = nullptr;
    for (PotentialContact& existing : history.contacts) {
      if (existing.moving_solid == source && existing.world == v.world) c = &existing;
    }
    if (c == nullptr) {
      history.contacts.emplace_back();
      c = &history.contacts.back();
      c->moving_solid = source;
      c->world = v.world;
      c->moving_label = moving.solids[static_cast<std::size_t>(source)].label;
      c->world_label = v.world_label;
    }
    // The solid's theta at the start against the piece's: turning by alpha in the motion's
    // direction moves the solid's arc by alpha; they can meet only where the arcs overlap.
    const std::vector<AnnulusSection> start =
        SectionsOf(moving.solids[static_cast<std::size_t>(source)].poly_W, X_WA);
    const double sign = angle >= 0 ? 1.0 : -1.0;
    AngleSet possible;
    for (const ConvexPolyhedron& piece : v.pieces_W) {
      for (const AnnulusSection& p : SectionsOf(piece, X_WA)) {
        c->sections_A.push_back(p);
        for (const AnnulusSection& s : start) {
          // sign * alpha in [p.start - s.end, p.end - s.start]
          const double lo =
              sign > 0 ? p.theta.start - s.theta.end() : s.theta.start - p.theta.end();
          possible = possible.Union(AngleSet::Arc(lo, p.theta.width + s.theta.width));
        }
      }
    }
    const AngleSet within = possible.Intersect(AngleSet::Arc(0.0, std::abs(angle)));
    std::vector<Interval> travel;
    for (const AngleInterval& a : within.Arcs()) {
      if (a.end() > 2 * kPi) {
        travel.push_back({a.start, 2 * kPi});
        travel.push_back({0.0, a.end() - 2 * kPi});
      } else {
        travel.push_back({a.start, a.end()});
      }
    }
    c->travel = c->travel.Union(IntervalSet(travel));
  }
  // Refinement: the annulus sections are coarse when the axis passes through a solid.
  const double sign = angle >= 0 ? 1.0 : -1.0;
  for (PotentialContact& c : history.contacts) {
    // Turning by -alpha is turning a mirrored frame (z reversed) by +alpha.
    const RigidTransform X_WA_dir(
        sign > 0 ? X_WA.rotation() : Eigen::Matrix3d(X_WA.rotation() * RotationX(kPi)),
        X_WA.translation());
    const ConvexPolyhedron solid_A =
        moving.solids[static_cast<std::size_t>(c.moving_solid)].poly_W.Transformed(
            X_WA_dir.inverse());
    std::vector<Interval> refined;
    for (const Interval& range : c.travel.intervals()) {
      RefineTurn(solid_A, X_WA_dir, range.lo, range.hi, world, c.world, options.inflate,
                 angle_tolerance, &history.stats, &refined);
    }
    c.travel = IntervalSet(refined);
  }
  std::erase_if(history.contacts, [](const PotentialContact& c) { return c.travel.IsEmpty(); });
  history.clear = history.contacts.empty();
  MarkAmbiguous(&history.contacts);
  return history;
}

}  // namespace lama::spatial
