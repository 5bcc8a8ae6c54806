#include "engine/physics/convex_polyhedron.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lama::physics {
namespace {

// Adds `p` to `points` unless a point within `tol` is already there.
void AddDistinct(std::vector<Eigen::Vector3d>* points, const Eigen::Vector3d& p, double tol) {
  for (const Eigen::Vector3d& q : *points) {
    if ((q - p).squaredNorm() <= tol * tol) return;
  }
  points->push_back(p);
}

// Removes consecutive duplicates (and a duplicate closing vertex) from a loop.
void CleanLoop(std::vector<Eigen::Vector3d>* loop, double tol) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : *loop) {
    if (out.empty() || (out.back() - p).squaredNorm() > tol * tol) out.push_back(p);
  }
  while (out.size() > 1 && (out.front() - out.back()).squaredNorm() <= tol * tol) out.pop_back();
  *loop = std::move(out);
}

}  // namespace

ConvexPolyhedron ConvexPolyhedron::Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                       int tag) {
  ConvexPolyhedron box;
  auto corner = [&](int i) {
    return Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                           i & 4 ? hi.z() : lo.z());
  };
  // Each face: outward normal and its four corners counter-clockwise seen from outside.
  struct Spec {
    Eigen::Vector3d n;
    int c[4];
  };
  const Spec specs[6] = {
      {Eigen::Vector3d(1, 0, 0), {1, 3, 7, 5}}, {Eigen::Vector3d(-1, 0, 0), {0, 4, 6, 2}},
      {Eigen::Vector3d(0, 1, 0), {2, 6, 7, 3}}, {Eigen::Vector3d(0, -1, 0), {0, 1, 5, 4}},
      {Eigen::Vector3d(0, 0, 1), {4, 5, 7, 6}}, {Eigen::Vector3d(0, 0, -1), {0, 2, 3, 1}},
  };
  for (const Spec& s : specs) {
    PolyFace f;
    f.normal = s.n;
    f.tag = tag;
    for (int c : s.c) f.loop.push_back(corner(c));
    f.offset = s.n.dot(f.loop[0]);
    box.faces_.push_back(std::move(f));
  }
  return box;
}

ConvexPolyhedron ConvexPolyhedron::Clipped(const Eigen::Vector3d& normal_in, double offset_in,
                                           int tag, double eps) const {
  const double len = normal_in.norm();
  if (empty() || len == 0.0) return *this;
  const Eigen::Vector3d n = normal_in / len;
  const double d = offset_in / len;

  bool any_out = false;
  bool any_in = false;
  for (const PolyFace& f : faces_) {
    for (const Eigen::Vector3d& p : f.loop) {
      const double s = n.dot(p) - d;
      if (s > eps) any_out = true;
      if (s < -eps) any_in = true;
    }
  }
  if (!any_out) return *this;  // entirely inside
  if (!any_in) return {};      // entirely outside (or flat on the plane)

  ConvexPolyhedron out;
  std::vector<Eigen::Vector3d> cap;
  const double tol = 10 * eps;
  for (const PolyFace& f : faces_) {
    PolyFace g;
    g.normal = f.normal;
    g.offset = f.offset;
    g.tag = f.tag;
    const std::size_t m = f.loop.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector3d& a = f.loop[i];
      const Eigen::Vector3d& b = f.loop[(i + 1) % m];
      const double sa = n.dot(a) - d;
      const double sb = n.dot(b) - d;
      if (sa <= eps) {
        g.loop.push_back(a);
        if (sa >= -eps) AddDistinct(&cap, a, tol);
      }
      if ((sa < -eps && sb > eps) || (sa > eps && sb < -eps)) {
        const Eigen::Vector3d x = a + (b - a) * (sa / (sa - sb));
        g.loop.push_back(x);
        AddDistinct(&cap, x, tol);
      }
    }
    CleanLoop(&g.loop, tol);
    if (g.loop.size() >= 3) out.faces_.push_back(std::move(g));
  }
  bool coplanar_face = false;  // a face already lies on the cutting plane
  for (const PolyFace& f : out.faces_) {
    if (f.normal.dot(n) > 1 - 1e-9 && std::abs(f.offset - d) <= tol) coplanar_face = true;
  }
  if (cap.size() >= 3 && !coplanar_face) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : cap) c += p;
    c /= static_cast<double>(cap.size());
    // A basis (u, v) of the plane with u x v = n, so increasing angle is counter-clockwise seen
    // from outside (along -n).
    Eigen::Vector3d u = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX().cross(n)
                                              : Eigen::Vector3d::UnitY().cross(n);
    u.normalize();
    const Eigen::Vector3d v = n.cross(u);
    std::sort(cap.begin(), cap.end(), [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return std::atan2(v.dot(p - c), u.dot(p - c)) < std::atan2(v.dot(q - c), u.dot(q - c));
    });
    PolyFace f;
    f.normal = n;
    f.offset = d;
    f.tag = tag;
    f.loop = std::move(cap);
    CleanLoop(&f.loop, tol);
    if (f.loop.size() >= 3) out.faces_.push_back(std::move(f));
  }
  if (out.faces_.size() < 4) return {};
  return out;
}

std::vector<Eigen::Vector3d> ConvexPolyhedron::Vertices() const {
  std::vector<Eigen::Vector3d> v;
  for (const PolyFace& f : faces_) {
    for (const Eigen::Vector3d& p : f.loop) AddDistinct(&v, p, 1e-10);
  }
  return v;
}

Eigen::Vector3d ConvexPolyhedron::Centroid() const {
  const std::vector<Eigen::Vector3d> v = Vertices();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : v) c += p;
  return v.empty() ? c : Eigen::Vector3d(c / static_cast<double>(v.size()));
}

double ConvexPolyhedron::Volume() const {
  if (empty()) return 0.0;
  const Eigen::Vector3d c = Centroid();
  double volume = 0.0;
  for (const PolyFace& f : faces_) {
    for (std::size_t i = 1; i + 1 < f.loop.size(); ++i) {
      volume += std::abs((f.loop[0] - c).dot((f.loop[i] - c).cross(f.loop[i + 1] - c))) / 6.0;
    }
  }
  return volume;
}

double ConvexPolyhedron::MinFaceDistance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const PolyFace& f : faces_) best = std::min(best, f.offset - f.normal.dot(p));
  return best;
}

ConvexPolyhedron FromHalfSpaces(const std::vector<HalfSpace>& planes, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi) {
  ConvexPolyhedron p = ConvexPolyhedron::Box(lo, hi, -1);
  for (const HalfSpace& h : planes) {
    p = p.Clipped(h.normal, h.offset, h.tag);
    if (p.empty()) break;
  }
  return p;
}

}  // namespace lama::physics
