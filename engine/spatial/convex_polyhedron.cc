#include "engine/spatial/convex_polyhedron.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama::spatial {
namespace {

double Scale(const std::vector<Eigen::Vector3d>& vertices) {
  double s = 1.0;
  for (const Eigen::Vector3d& v : vertices) s = std::max(s, v.cwiseAbs().maxCoeff());
  return s;
}

}  // namespace

std::vector<Eigen::Vector2d> CylinderPolygon(double radius, int sides, PolygonFit fit) {
  LAMA_CHECK(sides >= 3);
  const double apothem = fit == PolygonFit::kOuter ? radius : radius * std::cos(kPi / sides);
  const double circumradius = apothem / std::cos(kPi / sides);
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < sides; ++k) {
    // Vertices halfway between the face normals at 2*pi*k/n.
    const double theta = 2 * kPi * (k + 0.5) / sides;
    out.emplace_back(circumradius * std::cos(theta), circumradius * std::sin(theta));
  }
  return out;
}

ConvexPolyhedron ConvexPolyhedron::Prism(const std::vector<Eigen::Vector2d>& polygon,
                                         const Interval& z, const RigidTransform& X_WF) {
  ConvexPolyhedron out;
  const int n = static_cast<int>(polygon.size());
  if (n < 3 || z.IsEmpty()) return out;
  for (double zz : {z.lo, z.hi}) {
    for (const Eigen::Vector2d& p : polygon)
      out.vertices_.push_back(X_WF * Eigen::Vector3d(p.x(), p.y(), zz));
  }
  const Eigen::Vector3d up = X_WF.rotation().col(2);
  auto face = [&](std::vector<int> loop, const Eigen::Vector3d& normal) {
    PolyFace f;
    f.plane.normal = normal;
    f.plane.offset = normal.dot(out.vertices_[static_cast<std::size_t>(loop[0])]);
    f.loop = std::move(loop);
    out.faces_.push_back(std::move(f));
  };
  std::vector<int> bottom, top;
  for (int i = n - 1; i >= 0; --i) bottom.push_back(i);
  for (int i = 0; i < n; ++i) top.push_back(i + n);
  face(bottom, -up);
  face(top, up);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const Eigen::Vector2d e =
        polygon[static_cast<std::size_t>(j)] - polygon[static_cast<std::size_t>(i)];
    const Eigen::Vector3d n_F = Eigen::Vector3d(e.y(), -e.x(), 0).normalized();
    face({i, j, j + n, i + n}, X_WF.rotation() * n_F);
  }
  return out;
}

ConvexPolyhedron ConvexPolyhedron::FromBox(const Box3& box, const RigidTransform& X_WF) {
  if (box.IsEmpty()) return {};
  const Eigen::Vector3d& a = box.lo;
  const Eigen::Vector3d& b = box.hi;
  return Prism({{a.x(), a.y()}, {b.x(), a.y()}, {b.x(), b.y()}, {a.x(), b.y()}}, box.Axis(2), X_WF);
}

ConvexPolyhedron ConvexPolyhedron::FromPrimitive(const Primitive& prim, const RigidTransform& X_WC,
                                                 PolygonFit fit) {
  if (!prim.is_cylindrical())
    return FromBox(Box3::Around(Eigen::Vector3d::Zero(), prim.size / 2), X_WC);
  return Prism(CylinderPolygon(prim.radius, prim.sides, fit), {-prim.length / 2, prim.length / 2},
               X_WC);
}

ConvexPolyhedron ConvexPolyhedron::FromPlanes(const std::vector<Plane>& planes, const Box3& bound) {
  ConvexPolyhedron out = FromBox(bound);
  for (const Plane& p : planes) {
    if (!out.Clip(p)) break;
  }
  return out;
}

ConvexPolyhedron ConvexPolyhedron::Enclosing(const std::vector<Eigen::Vector3d>& points,
                                             const std::vector<Eigen::Vector3d>& normals) {
  if (points.empty()) return {};
  std::vector<Plane> planes;
  for (const Eigen::Vector3d& n_raw : normals) {
    if (n_raw.norm() < 1e-12) continue;
    const Eigen::Vector3d n = n_raw.normalized();
    double d = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : points) d = std::max(d, n.dot(p));
    planes.push_back({n, d});
  }
  // The bounding box is itself a valid enclosure; a little margin keeps its faces from
  // coinciding with the planes along the axes.
  const Box3 bound = spatial::BoundingBox(points).Dilated(1e-9 * (1 + Scale(points)));
  return FromPlanes(planes, bound);
}

std::vector<Plane> ConvexPolyhedron::Planes() const {
  std::vector<Plane> out;
  out.reserve(faces_.size());
  for (const PolyFace& f : faces_) out.push_back(f.plane);
  return out;
}

std::vector<Eigen::Vector3d> ConvexPolyhedron::EdgeDirections() const {
  std::vector<Eigen::Vector3d> out;
  for (const PolyFace& f : faces_) {
    for (std::size_t i = 0; i < f.loop.size(); ++i) {
      const Eigen::Vector3d e =
          vertices_[static_cast<std::size_t>(f.loop[(i + 1) % f.loop.size()])] -
          vertices_[static_cast<std::size_t>(f.loop[i])];
      if (e.norm() < 1e-12) continue;
      const Eigen::Vector3d d = e.normalized();
      bool known = false;
      for (const Eigen::Vector3d& o : out) {
        if (std::abs(std::abs(o.dot(d)) - 1) < 1e-9) {
          known = true;
          break;
        }
      }
      if (!known) out.push_back(d);
    }
  }
  return out;
}

ConvexPolyhedron ConvexPolyhedron::Clipped(const Plane& hs) const {
  ConvexPolyhedron out = *this;
  out.Clip(hs);
  return out;
}

bool ConvexPolyhedron::Clip(const Plane& hs) {
  if (IsEmpty()) return false;
  const double eps = 1e-12 * Scale(vertices_);
  std::vector<double> dist(vertices_.size());
  bool any_inside = false;
  bool any_outside = false;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    dist[i] = hs.normal.dot(vertices_[i]) - hs.offset;
    if (dist[i] < -eps) any_inside = true;
    if (dist[i] > eps) any_outside = true;
  }
  if (!any_outside) return true;
  if (!any_inside) {  // nothing strictly inside: at most a touching face
    *this = {};
    return false;
  }

  ConvexPolyhedron out;
  out.vertices_.reserve(vertices_.size() + 8);
  std::vector<int> remap(vertices_.size(), -1);
  std::vector<int> on_plane;  // new indices of vertices on the cutting plane
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (dist[i] <= eps) {
      remap[i] = static_cast<int>(out.vertices_.size());
      out.vertices_.push_back(vertices_[i]);
      if (dist[i] >= -eps) on_plane.push_back(remap[i]);
    }
  }
  // Each cut edge is met by its two faces: a short list finds the point made for the first.
  std::vector<std::pair<std::pair<int, int>, int>> cuts;
  auto cut = [&](int a, int b) {
    const std::pair<int, int> key = std::minmax(a, b);
    for (const auto& [k, index] : cuts) {
      if (k == key) return index;
    }
    const double t = dist[static_cast<std::size_t>(a)] /
                     (dist[static_cast<std::size_t>(a)] - dist[static_cast<std::size_t>(b)]);
    const Eigen::Vector3d p =
        vertices_[static_cast<std::size_t>(a)] +
        t * (vertices_[static_cast<std::size_t>(b)] - vertices_[static_cast<std::size_t>(a)]);
    const int index = static_cast<int>(out.vertices_.size());
    out.vertices_.push_back(p);
    cuts.emplace_back(key, index);
    on_plane.push_back(index);
    return index;
  };
  for (const PolyFace& f : faces_) {
    std::vector<int> loop;
    const std::size_t m = f.loop.size();
    for (std::size_t i = 0; i < m; ++i) {
      const int a = f.loop[i];
      const int b = f.loop[(i + 1) % m];
      const double da = dist[static_cast<std::size_t>(a)];
      const double db = dist[static_cast<std::size_t>(b)];
      if (da <= eps) loop.push_back(remap[static_cast<std::size_t>(a)]);
      if ((da < -eps && db > eps) || (da > eps && db < -eps)) loop.push_back(cut(a, b));
    }
    loop.erase(std::unique(loop.begin(), loop.end()), loop.end());
    while (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
    if (loop.size() >= 3) out.faces_.push_back({f.plane, std::move(loop)});
  }
  // The cap on the cutting plane: its vertices ordered counter-clockwise about the normal.
  std::sort(on_plane.begin(), on_plane.end());
  on_plane.erase(std::unique(on_plane.begin(), on_plane.end()), on_plane.end());
  if (on_plane.size() >= 3) {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    for (int i : on_plane) center += out.vertices_[static_cast<std::size_t>(i)];
    center /= static_cast<double>(on_plane.size());
    const Eigen::Vector3d e1 = AnyPerpendicular(hs.normal);
    const Eigen::Vector3d e2 = hs.normal.cross(e1);
    std::vector<std::pair<double, int>> order;
    for (int i : on_plane) {
      const Eigen::Vector3d d = out.vertices_[static_cast<std::size_t>(i)] - center;
      order.emplace_back(std::atan2(d.dot(e2), d.dot(e1)), i);
    }
    std::sort(order.begin(), order.end());
    PolyFace cap;
    cap.plane = hs;
    for (const auto& [angle, i] : order) cap.loop.push_back(i);
    out.faces_.push_back(std::move(cap));
  }
  out.Compact();
  if (out.faces_.size() < 4) out = {};
  *this = std::move(out);
  return !IsEmpty();
}

void ConvexPolyhedron::Compact() {
  std::vector<int> used(vertices_.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  for (PolyFace& f : faces_) {
    for (int& i : f.loop) {
      if (used[static_cast<std::size_t>(i)] < 0) {
        used[static_cast<std::size_t>(i)] = static_cast<int>(kept.size());
        kept.push_back(vertices_[static_cast<std::size_t>(i)]);
      }
      i = used[static_cast<std::size_t>(i)];
    }
  }
  vertices_ = std::move(kept);
}

ConvexPolyhedron ConvexPolyhedron::Intersect(const ConvexPolyhedron& other, double inflate) const {
  if (other.IsEmpty()) return {};
  ConvexPolyhedron out = *this;
  for (const PolyFace& f : other.faces_) {
    if (!out.Clip({f.plane.normal, f.plane.offset + inflate})) return {};
  }
  return out;
}

std::vector<ConvexPolyhedron> ConvexPolyhedron::Subtract(const ConvexPolyhedron& other) const {
  if (IsEmpty()) return {};
  if (other.IsEmpty() || !BoundingBox().OverlapsInterior(other.BoundingBox())) return {*this};
  std::vector<ConvexPolyhedron> pieces;
  ConvexPolyhedron rest = *this;
  for (const PolyFace& f : other.faces_) {
    ConvexPolyhedron outside = rest.Clipped({-f.plane.normal, -f.plane.offset});
    if (!outside.IsEmpty()) pieces.push_back(std::move(outside));
    if (!rest.Clip(f.plane)) break;
  }
  return pieces;
}

ConvexPolyhedron ConvexPolyhedron::Transformed(const RigidTransform& X_AW) const {
  ConvexPolyhedron out = *this;
  for (Eigen::Vector3d& v : out.vertices_) v = X_AW * v;
  for (PolyFace& f : out.faces_) {
    f.plane.normal = X_AW.RotateVector(f.plane.normal);
    f.plane.offset += f.plane.normal.dot(X_AW.translation());
  }
  return out;
}

double ConvexPolyhedron::Volume() const {
  if (IsEmpty()) return 0.0;
  const Eigen::Vector3d c = Centroid();
  double v = 0;
  for (const PolyFace& f : faces_) {
    const Eigen::Vector3d& a = vertices_[static_cast<std::size_t>(f.loop[0])];
    for (std::size_t i = 1; i + 1 < f.loop.size(); ++i) {
      const Eigen::Vector3d& b = vertices_[static_cast<std::size_t>(f.loop[i])];
      const Eigen::Vector3d& d = vertices_[static_cast<std::size_t>(f.loop[i + 1])];
      v += (a - c).dot((b - c).cross(d - c)) / 6.0;
    }
  }
  return std::abs(v);
}

Eigen::Vector3d ConvexPolyhedron::Centroid() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : vertices_) c += v;
  return vertices_.empty() ? c : Eigen::Vector3d(c / static_cast<double>(vertices_.size()));
}

bool ConvexPolyhedron::Contains(const Eigen::Vector3d& p, double tolerance) const {
  if (IsEmpty()) return false;
  for (const PolyFace& f : faces_) {
    if (f.plane.normal.dot(p) > f.plane.offset + tolerance) return false;
  }
  return true;
}

Box3 ConvexPolyhedron::BoundingBox() const { return spatial::BoundingBox(vertices_); }

Box3 ConvexPolyhedron::BoundingBoxIn(const RigidTransform& X_GW) const {
  Box3 box;
  for (const Eigen::Vector3d& v : vertices_) box = box.Hull(X_GW * v);
  return box;
}

double ConvexPolyhedron::Support(const Eigen::Vector3d& d) const {
  double s = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : vertices_) s = std::max(s, d.dot(v));
  return s;
}

}  // namespace lama::spatial
