#include "engine/spatial/intersection.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include "engine/spatial/planar_hull.h"

namespace lama::spatial {
namespace {

// Pieces thinner than this along some axis are floating-point slivers of faces that touch.
constexpr double kSliver = 1e-10;

bool IsSliver(const ConvexPolyhedron& p) {
  return p.IsEmpty() || p.BoundingBox().Size().minCoeff() < kSliver;
}

// Radial distance of point x from the line through c along unit a.
double Radial(const Eigen::Vector3d& x, const Eigen::Vector3d& c, const Eigen::Vector3d& a) {
  const Eigen::Vector3d d = x - c;
  return (d - a * a.dot(d)).norm();
}

}  // namespace

IntersectionStats& IntersectionStats::operator+=(const IntersectionStats& o) {
  queries += o.queries;
  bvh_nodes_visited += o.bvh_nodes_visited;
  pair_tests += o.pair_tests;
  volumes_found += o.volumes_found;
  return *this;
}

std::string IntersectionStats::ToString() const {
  return fmt::format(
      "{} intersection queries, {} tree nodes visited, {} solid pairs clipped, {} "
      "intersection volumes",
      queries, bvh_nodes_visited, pair_tests, volumes_found);
}

std::vector<AnnulusSection> CylindricalRanges(const IntersectionVolume& v,
                                              const RigidTransform& X_WA) {
  std::vector<AnnulusSection> out;
  for (const ConvexPolyhedron& p : v.pieces_W) {
    for (const AnnulusSection& s : SectionsOf(p, X_WA)) out.push_back(s);
  }
  return out;
}

Box3 IntersectionReport::Bounds() const {
  Box3 b;
  for (const IntersectionVolume& v : volumes) b = b.Hull(v.box_G);
  return b;
}

std::vector<ConvexPolyhedron> PartsOutsideCoaxialHole(const Solid& c, const Hole& h, bool* inside) {
  *inside = false;
  if (!c.cylinder || !h.cylinder) return {};
  const CylinderShape& s = *c.cylinder;
  const CylinderShape& hole = *h.cylinder;
  const Eigen::Vector3d& a = hole.axis_W;
  const double cos_tilt = std::abs(s.axis_W.dot(a));
  if (cos_tilt < 1e-6) return {};
  const double sin_tilt = std::sqrt(std::max(0.0, 1 - cos_tilt * cos_tilt));
  // The cylinder's extent along the hole's axis, measured from the hole's center.
  const double zc = a.dot(s.center_W - hole.center_W);
  const double reach = s.half_length * cos_tilt + s.radius * sin_tilt;
  const double z0 = std::max(zc - reach, -hole.half_length);
  const double z1 = std::min(zc + reach, hole.half_length);
  if (z0 >= z1) return {};  // it does not enter the hole's length at all
  // The cross-section of the infinite cylinder by a plane normal to the hole's axis is an ellipse
  // about the axis point at that height, within radius / cos_tilt of it; the axis point's radial
  // distance is convex along the axis, so the ends of [z0, z1] bound it.
  const double ua = s.axis_W.dot(a);
  double worst = 0;
  for (double z : {z0, z1}) {
    const double t = (z - zc) / ua;
    worst = std::max(worst, Radial(s.center_W + t * s.axis_W, hole.center_W, a));
  }
  if (worst + s.radius / cos_tilt > hole.radius + 1e-12) return {};
  *inside = true;
  std::vector<ConvexPolyhedron> out;
  const double top = a.dot(hole.center_W) + hole.half_length;
  const double bottom = a.dot(hole.center_W) - hole.half_length;
  ConvexPolyhedron above = c.poly_W.Clipped({-a, -top});
  ConvexPolyhedron below = c.poly_W.Clipped({a, bottom});
  if (!IsSliver(above)) out.push_back(std::move(above));
  if (!IsSliver(below)) out.push_back(std::move(below));
  return out;
}

bool CylinderMeetsPolyhedron(const CylinderShape& c, const ConvexPolyhedron& p, double inflate) {
  const Eigen::Vector3d a = c.axis_W.normalized();
  const double mid = a.dot(c.center_W);
  // The part of p between the cylinder's end planes, projected along the axis: the cylinder meets
  // p exactly when that polygon comes closer to the axis than the radius.
  const ConvexPolyhedron slab =
      p.Clipped({a, mid + c.half_length + inflate}).Clipped({-a, -(mid - c.half_length - inflate)});
  if (slab.IsEmpty()) return false;
  const Eigen::Vector3d e1 = AnyPerpendicular(a);
  const Eigen::Vector3d e2 = a.cross(e1);
  std::vector<Eigen::Vector2d> xy;
  for (const Eigen::Vector3d& v : slab.vertices()) {
    const Eigen::Vector3d d = v - c.center_W;
    xy.emplace_back(e1.dot(d), e2.dot(d));
  }
  return DistanceToConvexPolygon(ConvexHull2D(xy), Eigen::Vector2d::Zero()) < c.radius + inflate;
}

std::vector<ConvexPolyhedron> IntersectSolids(const SpatialObject& a, int ia,
                                              const SpatialObject& b, int ib, double inflate,
                                              bool holes) {
  const Solid& sa = a.solids[static_cast<std::size_t>(ia)];
  const Solid& sb = b.solids[static_cast<std::size_t>(ib)];
  if (!sa.aabb_W.Dilated(std::max(0.0, inflate)).Overlaps(sb.aabb_W)) return {};
  // A true cylinder that misses the other's polyhedron meets nothing of it (its own prism may
  // poke out where the cylinder does not: a cylinder resting against a slanted face).
  if (sa.cylinder && !CylinderMeetsPolyhedron(*sa.cylinder, sb.poly_W, inflate)) return {};
  if (sb.cylinder && !CylinderMeetsPolyhedron(*sb.cylinder, sa.poly_W, inflate)) return {};
  std::vector<ConvexPolyhedron> pa{sa.poly_W};
  std::vector<ConvexPolyhedron> pb{sb.poly_W};
  // A cylinder inside a coaxial hole of the other object: keep only its parts beyond the hole.
  auto coaxial = [&](const Solid& cyl, std::vector<ConvexPolyhedron>* pieces,
                     const SpatialObject& host, const Solid& host_solid) {
    if (!holes || !cyl.cylinder) return;
    for (int h : host_solid.holes) {
      const Hole& hole = host.holes[static_cast<std::size_t>(h)];
      bool inside = false;
      Solid current = cyl;
      std::vector<ConvexPolyhedron> next;
      for (const ConvexPolyhedron& p : *pieces) {
        current.poly_W = p;
        std::vector<ConvexPolyhedron> outside = PartsOutsideCoaxialHole(current, hole, &inside);
        if (!inside) {
          next.push_back(p);
        } else {
          next.insert(next.end(), outside.begin(), outside.end());
        }
      }
      *pieces = std::move(next);
    }
  };
  coaxial(sa, &pa, b, sb);
  coaxial(sb, &pb, a, sa);

  std::vector<ConvexPolyhedron> pieces;
  for (const ConvexPolyhedron& x : pa) {
    for (const ConvexPolyhedron& y : pb) {
      ConvexPolyhedron c = x.Intersect(y, inflate);
      if (!IsSliver(c)) pieces.push_back(std::move(c));
    }
  }
  if (!holes) return pieces;
  auto subtract = [&](const SpatialObject& owner, const Solid& solid) {
    for (int h : solid.holes) {
      const Hole& hole = owner.holes[static_cast<std::size_t>(h)];
      std::vector<ConvexPolyhedron> next;
      for (const ConvexPolyhedron& p : pieces) {
        for (ConvexPolyhedron& q : p.Subtract(hole.poly_W)) {
          if (!IsSliver(q)) next.push_back(std::move(q));
        }
      }
      pieces = std::move(next);
      if (pieces.empty()) return;
    }
  };
  subtract(a, sa);
  subtract(b, sb);
  return pieces;
}

IntersectionReport Intersect(const SpatialWorld& world, const SpatialObject& query,
                             const RigidTransform& X_WG, const IntersectOptions& options) {
  IntersectionReport report;
  report.stats.queries = 1;
  const RigidTransform X_GW = X_WG.inverse();
  for (std::size_t qs = 0; qs < query.solids.size(); ++qs) {
    const Solid& solid = query.solids[qs];
    std::vector<std::pair<int, int>> candidates;
    report.stats.bvh_nodes_visited +=
        world.Candidates(solid.aabb_W.Dilated(std::max(0.0, options.inflate)), &candidates);
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [o, s] : candidates) {
      if (std::find(options.ignore_objects.begin(), options.ignore_objects.end(), o) !=
          options.ignore_objects.end()) {
        continue;
      }
      if (std::find(options.ignore_solids.begin(), options.ignore_solids.end(), SolidRef{o, s}) !=
          options.ignore_solids.end()) {
        continue;
      }
      ++report.stats.pair_tests;
      std::vector<ConvexPolyhedron> pieces = IntersectSolids(
          query, static_cast<int>(qs), world.object(o), s, options.inflate, options.holes);
      if (pieces.empty()) continue;
      IntersectionVolume v;
      v.query_solid = static_cast<int>(qs);
      v.world = {o, s};
      v.query_label = solid.label;
      v.world_label = world.object(o).solids[static_cast<std::size_t>(s)].label;
      for (const ConvexPolyhedron& p : pieces) {
        const Box3 b = p.BoundingBoxIn(X_GW);
        v.piece_boxes_G.push_back(b);
        v.box_G = v.box_G.Hull(b);
        v.volume += p.Volume();
      }
      v.pieces_W = std::move(pieces);
      report.volumes.push_back(std::move(v));
      ++report.stats.volumes_found;
      if (options.stop_at_first) return report;
    }
  }
  return report;
}

}  // namespace lama::spatial
