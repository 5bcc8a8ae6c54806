#include "engine/spatial/interaction_volume.h"

#include <cmath>

#include "engine/common/units.h"

namespace lama::spatial {
namespace {

constexpr double kMaxArc = kPi / 8;

// Replaces each point by the polygon circumscribing its arc about `axis` through `pivot`.
std::vector<Eigen::Vector3d> ArcStage(const std::vector<Eigen::Vector3d>& points,
                                      const Eigen::Vector3d& pivot, const Eigen::Vector3d& axis,
                                      const Interval& range) {
  if (range.IsPoint() && range.lo == 0) return points;
  std::vector<Eigen::Vector3d> out;
  const double width = std::min(range.Length(), 2 * kPi);
  const int pieces = width > 0 ? std::max(1, static_cast<int>(std::ceil(width / kMaxArc))) : 0;
  const double w = pieces > 0 ? width / pieces : 0.0;
  const double grow = pieces > 0 ? 1.0 / std::cos(w / 2) : 1.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d v = p - pivot;
    const Eigen::Vector3d par = axis * axis.dot(v);
    const Eigen::Vector3d perp = v - par;
    for (int k = 0; k <= pieces; ++k) {
      out.push_back(pivot + par + RotationAbout(axis, range.lo + k * w) * perp);
      if (k < pieces)
        out.push_back(pivot + par + grow * (RotationAbout(axis, range.lo + (k + 0.5) * w) * perp));
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> LatticeDirections() {
  std::vector<Eigen::Vector3d> out;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x || y || z) out.push_back(Eigen::Vector3d(x, y, z).normalized());
      }
    }
  }
  return out;
}

// Support function of the translation region (box plus a disc in the xy plane).
double TranslationSupport(const PoseUncertainty& u, const Eigen::Vector3d& n) {
  const Eigen::Vector3d c = u.translation.Center();
  const Eigen::Vector3d h = u.translation.HalfSize();
  return n.dot(c) + n.cwiseAbs().dot(h) + u.xy_radius * std::hypot(n.x(), n.y());
}

}  // namespace

PoseUncertainty PoseUncertainty::FromPlacement(const PlacementUncertainty& p) {
  PoseUncertainty u;
  u.translation = Box3({0, 0, -p.z}, {0, 0, p.z});
  u.xy_radius = p.position_radius;
  u.rot_z = {-p.angle, p.angle};
  return u;
}

bool PoseUncertainty::IsZero() const {
  return translation.Size().isZero() && translation.Center().isZero() && xy_radius == 0 &&
         rot_x == Interval::Point(0) && rot_y == Interval::Point(0) && rot_z == Interval::Point(0);
}

RigidTransform PoseUncertainty::Perturbation(const Eigen::Vector3d& pivot, const Eigen::Vector3d& t,
                                             double a, double b, double c) {
  const Eigen::Matrix3d R = RotationFromAngles(a, b, c);
  return RigidTransform(R, pivot + t - R * pivot);
}

// Many points (a volume turned about two axes) are replaced by the vertices of a polyhedron
// enclosing them, which keeps the next stage small and the result conservative.
std::vector<Eigen::Vector3d> Thinned(std::vector<Eigen::Vector3d> points) {
  constexpr std::size_t kMaxPoints = 400;
  if (points.size() <= kMaxPoints) return points;
  return ConvexPolyhedron::Enclosing(points, LatticeDirections()).vertices();
}

std::vector<Eigen::Vector3d> RotationVolumePoints(const std::vector<Eigen::Vector3d>& points,
                                                  const Eigen::Vector3d& pivot,
                                                  const PoseUncertainty& u) {
  std::vector<Eigen::Vector3d> p =
      Thinned(ArcStage(points, pivot, Eigen::Vector3d::UnitX(), u.rot_x));
  p = Thinned(ArcStage(p, pivot, Eigen::Vector3d::UnitY(), u.rot_y));
  return ArcStage(p, pivot, Eigen::Vector3d::UnitZ(), u.rot_z);
}

ConvexPolyhedron InteractionVolume(const ConvexPolyhedron& poly, const Eigen::Vector3d& pivot,
                                   const PoseUncertainty& u) {
  if (poly.IsEmpty()) return poly;
  const std::vector<Eigen::Vector3d> points = RotationVolumePoints(poly.vertices(), pivot, u);
  std::vector<Eigen::Vector3d> normals = LatticeDirections();
  // The object's face normals turned to the ends and middle of the ranges.
  for (double fa : {0.0, 0.5, 1.0}) {
    const Eigen::Matrix3d R =
        RotationFromAngles(u.rot_x.lo + fa * u.rot_x.Length(), u.rot_y.lo + fa * u.rot_y.Length(),
                           u.rot_z.lo + fa * u.rot_z.Length());
    for (const PolyFace& f : poly.faces()) normals.push_back(R * f.plane.normal);
    // Edges against the translation box's edges: the side facets of a Minkowski sum (for a
    // polyhedron with many edge directions, the first few; any normals keep it conservative).
    std::vector<Eigen::Vector3d> edges = poly.EdgeDirections();
    if (edges.size() > 24) edges.resize(24);
    for (const Eigen::Vector3d& e : edges) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d n = (R * e).cross(Eigen::Vector3d::Unit(k));
        if (n.norm() > 1e-9) {
          normals.push_back(n);
          normals.push_back(-n);
        }
      }
    }
    if (u.rot_x.IsPoint() && u.rot_y.IsPoint() && u.rot_z.IsPoint()) break;
  }
  std::vector<Plane> planes;
  Box3 bound;
  for (const Eigen::Vector3d& p : points) bound = bound.Hull(p);
  bound =
      bound.Plus(u.translation).Dilated(Eigen::Vector3d(u.xy_radius, u.xy_radius, 0)).Dilated(1e-9);
  for (const Eigen::Vector3d& n_raw : normals) {
    const Eigen::Vector3d n = n_raw.normalized();
    double d = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : points) d = std::max(d, n.dot(p));
    planes.push_back({n, d + TranslationSupport(u, n)});
  }
  return ConvexPolyhedron::FromPlanes(planes, bound);
}

SpatialObject InteractionVolumeObject(const SpatialObject& object, const RigidTransform& X_WB,
                                      const Eigen::Vector3d& pivot_W, const PoseUncertainty& u) {
  SpatialObject out;
  out.name = "IV " + object.name;
  out.kind = ObjectKind::kVolume;
  out.part = object.part;
  const RigidTransform X_BW = X_WB.inverse();
  const Eigen::Vector3d pivot_B = X_BW * pivot_W;
  const bool turns_x_or_y =
      !(u.rot_x.IsPoint() && u.rot_x.lo == 0) || !(u.rot_y.IsPoint() && u.rot_y.lo == 0);
  const bool turns_z = !(u.rot_z.IsPoint() && u.rot_z.lo == 0);
  for (std::size_t s = 0; s < object.solids.size(); ++s) {
    const Solid& solid = object.solids[s];
    Solid iv = DerivedSolid(solid, static_cast<int>(s), "IV ");
    if (solid.cylinder && !turns_x_or_y) {
      // A cylinder stays one when the range does not turn its axis: no rotation, or a rotation
      // about B's z with the axis along z through the pivot.
      const CylinderShape& c = *solid.cylinder;
      const Eigen::Vector3d a_B = X_BW.RotateVector(c.axis_W);
      const Eigen::Vector3d c_B = X_BW * c.center_W;
      const Eigen::Vector3d off = c_B - pivot_B;
      const bool spins_in_place =
          std::abs(std::abs(a_B.z()) - 1) < 1e-12 && std::hypot(off.x(), off.y()) < 1e-12;
      if (!turns_z || spins_in_place) {
        const Eigen::Vector3d center = u.translation.Center();
        double radial = 0, axial = 0;
        for (const Eigen::Vector3d& corner :
             Corners(Box3::Around(Eigen::Vector3d::Zero(), u.translation.HalfSize()))) {
          radial = std::max(radial, (corner - a_B * a_B.dot(corner)).norm());
          axial = std::max(axial, std::abs(a_B.dot(corner)));
        }
        radial += u.xy_radius;
        axial += u.xy_radius * std::hypot(a_B.x(), a_B.y());
        const Primitive fat =
            Primitive::Cylinder(c.radius + radial, 2 * (c.half_length + axial), false, 8);
        Eigen::Matrix3d R = MinimalRotation(Eigen::Vector3d::UnitZ(), c.axis_W);
        const RigidTransform X_WC(R, c.center_W + X_WB.RotateVector(center));
        Solid fat_solid = MakeSolid(iv.label, solid.component, fat, X_WC);
        fat_solid.source = static_cast<int>(s);
        out.solids.push_back(std::move(fat_solid));
        continue;
      }
    }
    const ConvexPolyhedron poly_B = solid.poly_W.Transformed(X_BW);
    iv.poly_W = InteractionVolume(poly_B, pivot_B, u).Transformed(X_WB);
    iv.aabb_W = iv.poly_W.BoundingBox();
    out.solids.push_back(std::move(iv));
  }
  return out;
}

SpatialObject CascadedInteractionVolume(const std::vector<UncertainLink>& chain) {
  if (chain.empty()) return {};
  SpatialObject current = chain.back().solids_L;
  for (std::size_t i = chain.size(); i-- > 0;) {
    const UncertainLink& link = chain[i];
    // The volume attached to L, expressed in P, then over L's range about L's origin.
    const SpatialObject in_parent = current.Moved(link.X_PL);
    SpatialObject iv = InteractionVolumeObject(in_parent, RigidTransform(), link.X_PL.translation(),
                                               link.uncertainty);
    if (i == 0) return iv;
    current = MergeObjects("CASCADE", chain[i - 1].solids_L, iv);
  }
  return current;
}

}  // namespace lama::spatial
