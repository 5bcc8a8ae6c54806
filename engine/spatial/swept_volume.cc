#include "engine/spatial/swept_volume.h"

#include <cmath>

#include "engine/common/error.h"
#include "engine/spatial/planar_hull.h"

namespace lama::spatial {
namespace {

Interval ExtentAlong(const ConvexPolyhedron& p, const Eigen::Vector3d& u) {
  return {-p.Support(-u), p.Support(u)};
}

bool Parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::abs(std::abs(a.normalized().dot(b.normalized())) - 1) < 1e-9;
}

}  // namespace

ConvexPolyhedron SweptByTranslation(const ConvexPolyhedron& poly, const Eigen::Vector3d& d) {
  if (poly.IsEmpty() || d.norm() < 1e-12) return poly;
  std::vector<Eigen::Vector3d> points = poly.vertices();
  for (const Eigen::Vector3d& v : poly.vertices()) points.push_back(v + d);
  std::vector<Eigen::Vector3d> normals;
  for (const PolyFace& f : poly.faces()) normals.push_back(f.plane.normal);
  for (const Eigen::Vector3d& e : poly.EdgeDirections()) {
    const Eigen::Vector3d n = e.cross(d);
    if (n.norm() < 1e-12 * d.norm()) continue;
    normals.push_back(n);
    normals.push_back(-n);
  }
  return ConvexPolyhedron::Enclosing(points, normals);
}

RigidTransform PathFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& d) {
  LAMA_CHECK_MSG(d.norm() > 0, "a path frame needs a motion");
  const Eigen::Vector3d z = d.normalized();
  const Eigen::Vector3d x = AnyPerpendicular(z);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return RigidTransform(R, origin);
}

FramedBox PathBox(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& d, bool minimum_area) {
  RigidTransform X_WS = PathFrame(origin, d);
  if (minimum_area) {
    std::vector<Eigen::Vector2d> xy;
    const RigidTransform X_SW = X_WS.inverse();
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d q = X_SW * p;
      xy.emplace_back(q.x(), q.y());
    }
    const OrientedRectangle rect = MinimumAreaRectangle(xy);
    X_WS = RigidTransform(X_WS.rotation() * RotationZ(rect.angle), origin);
  }
  FramedBox out{"path", X_WS, {}};
  const RigidTransform X_SW = X_WS.inverse();
  for (const Eigen::Vector3d& p : points) out.box_F = out.box_F.Hull(X_SW * p);
  out.box_F.hi.z() += d.norm();
  return out;
}

SpatialObject SweepTranslation(const SpatialObject& object, const Eigen::Vector3d& d) {
  SpatialObject out;
  out.name = "SWEPT " + object.name;
  out.kind = ObjectKind::kVolume;
  out.part = object.part;
  const double len = d.norm();
  const Eigen::Vector3d u = len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  // Holes that are channels along d: a cylinder-hole along its axis, a cuboid-hole along an edge.
  std::vector<int> hole_map(object.holes.size(), -1);
  for (std::size_t h = 0; h < object.holes.size(); ++h) {
    const Hole& hole = object.holes[h];
    bool channel = false;
    if (hole.cylinder) {
      channel = Parallel(hole.cylinder->axis_W, u);
    } else {
      const std::vector<Eigen::Vector3d> dirs = hole.poly_W.EdgeDirections();
      for (const Eigen::Vector3d& e : dirs)
        channel = channel || (dirs.size() == 3 && Parallel(e, u));
    }
    if (!channel || len == 0) continue;
    Hole swept = hole;
    swept.label = "SWEPT " + hole.label;
    swept.poly_W = SweptByTranslation(hole.poly_W, d);
    swept.aabb_W = swept.poly_W.BoundingBox();
    if (swept.cylinder) {
      swept.cylinder->center_W += d / 2;
      swept.cylinder->half_length += len / 2;
    }
    hole_map[h] = static_cast<int>(out.holes.size());
    out.holes.push_back(std::move(swept));
  }
  for (std::size_t s = 0; s < object.solids.size(); ++s) {
    const Solid& solid = object.solids[s];
    Solid swept = DerivedSolid(solid, static_cast<int>(s), "SWEPT ");
    swept.poly_W = SweptByTranslation(solid.poly_W, d);
    swept.aabb_W = swept.poly_W.BoundingBox();
    if (solid.cylinder && (len == 0 || Parallel(solid.cylinder->axis_W, u))) {
      swept.cylinder = solid.cylinder;
      swept.cylinder->center_W += d / 2;
      swept.cylinder->half_length += len / 2;
    }
    // A swept hole stays only where it runs through the solid along d.
    const Interval extent = ExtentAlong(solid.poly_W, u);
    for (int h : solid.holes) {
      const int mapped = hole_map[static_cast<std::size_t>(h)];
      if (mapped < 0) continue;
      const Interval hole_extent = ExtentAlong(object.holes[static_cast<std::size_t>(h)].poly_W, u);
      if (hole_extent.lo <= extent.lo + 1e-12 && hole_extent.hi >= extent.hi - 1e-12) {
        swept.holes.push_back(mapped);
      }
    }
    out.solids.push_back(std::move(swept));
  }
  return out;
}

std::vector<AnnulusSection> SweptByRotation(const ConvexPolyhedron& poly_W,
                                            const RigidTransform& X_WA, double angle) {
  std::vector<AnnulusSection> out;
  for (const AnnulusSection& s : SectionsOf(poly_W, X_WA)) out.push_back(s.Swept(angle));
  return out;
}

SpatialObject SweepRotation(const SpatialObject& object, const RigidTransform& X_WA, double angle,
                            double max_arc) {
  SpatialObject out;
  out.name = "SWEPT " + object.name;
  out.kind = ObjectKind::kVolume;
  out.part = object.part;
  const Eigen::Vector3d axis = X_WA.rotation().col(2);
  for (std::size_t s = 0; s < object.solids.size(); ++s) {
    const Solid& solid = object.solids[s];
    // A cylinder spinning about its own axis occupies only itself.
    if (solid.cylinder && Parallel(solid.cylinder->axis_W, axis)) {
      const Eigen::Vector3d off = solid.cylinder->center_W - X_WA.translation();
      if ((off - axis * axis.dot(off)).norm() < 1e-12) {
        Solid same = solid;
        same.label = "SWEPT " + solid.label;
        same.source = static_cast<int>(s);
        same.holes.clear();
        out.solids.push_back(std::move(same));
        continue;
      }
    }
    for (const AnnulusSection& section : SweptByRotation(solid.poly_W, X_WA, angle)) {
      for (ConvexPolyhedron& p : EnclosingPolyhedra(section, X_WA, max_arc)) {
        Solid piece = MakeSolid("SWEPT " + solid.label, std::move(p));
        piece.component = solid.component;
        piece.source = static_cast<int>(s);
        out.solids.push_back(std::move(piece));
      }
    }
  }
  return out;
}

}  // namespace lama::spatial
