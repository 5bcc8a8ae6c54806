#include "renders/part_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama::render {
namespace {

// Distances below this (inches) count as lying on a plane. Part features are 1e-4 in and more;
// transform round-off is near 1e-16.
constexpr double kEps = 1e-7;

// How a polygon's normal is computed at each vertex when it is turned into triangles.
struct Surface {
  bool cylindrical = false;
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // cylindrical: a point on the axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // cylindrical: unit axis direction
};

// A convex planar polygon, counter-clockwise seen from the side its normal points to.
struct Poly {
  std::vector<Eigen::Vector3d> v;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // unit normal, outward from the region it bounds
  Surface surface;
};

struct HalfSpace {
  Eigen::Vector3d n;  // unit, pointing out of the region
  double d = 0;       // the region is n . x <= d
};

// A convex region (a primitive's polyhedron) with its boundary faces, in the mesh frame.
struct Convex {
  std::vector<HalfSpace> planes;
  std::vector<Poly> faces;
};

Convex MakeConvex(const Primitive& prim_in, const RigidTransform& X_FC, int sides) {
  Primitive prim = prim_in;
  if (prim.is_cylindrical()) prim.sides = sides;
  Convex out;
  for (const Plane& pl : prim.FacePlanes()) {
    const Eigen::Vector3d n = X_FC.RotateVector(pl.normal);
    out.planes.push_back({n, pl.offset + n.dot(X_FC.translation())});
  }
  auto add = [&](std::vector<Eigen::Vector3d> v_C, const Eigen::Vector3d& n_C, bool side) {
    Poly p;
    for (const Eigen::Vector3d& q : v_C) p.v.push_back(X_FC * q);
    p.n = X_FC.RotateVector(n_C);
    if (side) {
      p.surface.cylindrical = true;
      p.surface.axis_point = X_FC.translation();
      p.surface.axis = X_FC.RotateVector(Eigen::Vector3d::UnitZ());
    }
    out.faces.push_back(std::move(p));
  };
  if (!prim.is_cylindrical()) {
    const Eigen::Vector3d h = prim.size / 2;
    // For each axis and sign, the face's corners counter-clockwise seen from outside.
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3;
      const int w = (axis + 2) % 3;
      for (double s : {1.0, -1.0}) {
        std::vector<Eigen::Vector3d> v;
        const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto& c : corners) {
          Eigen::Vector3d q;
          q[axis] = s * h[axis];
          q[u] = c[0] * h[u];
          q[w] = s * c[1] * h[w];  // mirrored on the negative face to stay counter-clockwise
          v.push_back(q);
        }
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = s;
        add(v, n, false);
      }
    }
    return out;
  }
  const double R = prim.PolygonCircumradius();
  const double hz = prim.length / 2;
  auto corner = [&](int k, double z) {
    // Vertices halfway between the face normals at 2*pi*k/n (Primitive::Vertices).
    const double theta = 2 * kPi * (k + 0.5) / sides;
    return Eigen::Vector3d(R * std::cos(theta), R * std::sin(theta), z);
  };
  for (int k = 0; k < sides; ++k) {
    const double theta = 2 * kPi * k / sides;
    add({corner(k - 1, -hz), corner(k, -hz), corner(k, hz), corner(k - 1, hz)},
        Eigen::Vector3d(std::cos(theta), std::sin(theta), 0), true);
  }
  std::vector<Eigen::Vector3d> top, bottom;
  for (int k = 0; k < sides; ++k) {
    top.push_back(corner(k, hz));
    bottom.push_back(corner(sides - 1 - k, -hz));
  }
  add(top, Eigen::Vector3d::UnitZ(), false);
  add(bottom, -Eigen::Vector3d::UnitZ(), false);
  return out;
}

enum class Tie { kInside, kOutside };
// How a polygon lying in one of a region's boundary planes is classified, by whether its normal
// points the same way as that plane's or the opposite way.
struct TieRule {
  Tie same = Tie::kInside;
  Tie opposite = Tie::kInside;
};

// The point where segment ab crosses the plane, computed from the lexicographically smaller
// endpoint so that two polygons sharing the edge get the very same point (no cracks).
Eigen::Vector3d Crossing(const Eigen::Vector3d& a, double da, const Eigen::Vector3d& b, double db) {
  const bool a_first = std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  const Eigen::Vector3d& p = a_first ? a : b;
  const Eigen::Vector3d& q = a_first ? b : a;
  const double dp = a_first ? da : db;
  const double dq = a_first ? db : da;
  return p + (q - p) * (dp / (dp - dq));
}

// Distances of the polygon's vertices to the plane, snapped to 0 within kEps.
std::vector<double> Distances(const Poly& p, const HalfSpace& h) {
  std::vector<double> d(p.v.size());
  for (std::size_t i = 0; i < p.v.size(); ++i) {
    d[i] = h.n.dot(p.v[i]) - h.d;
    if (std::abs(d[i]) <= kEps) d[i] = 0;
  }
  return d;
}

// Removes consecutive duplicates; true when a polygon with area remains.
bool Clean(Poly* p) {
  std::vector<Eigen::Vector3d> v;
  for (const Eigen::Vector3d& q : p->v) {
    if (v.empty() || (q - v.back()).norm() > kEps) v.push_back(q);
  }
  while (v.size() > 1 && (v.front() - v.back()).norm() <= kEps) v.pop_back();
  p->v = std::move(v);
  if (p->v.size() < 3) return false;
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i + 1 < p->v.size(); ++i) {
    area += (p->v[i] - p->v[0]).cross(p->v[i + 1] - p->v[0]);
  }
  return area.dot(p->n) > kEps * kEps;
}

// Splits a polygon that straddles the plane into its part outside (d > 0) and inside (d < 0).
void Split(const Poly& p, const std::vector<double>& d, Poly* front, Poly* back) {
  front->v.clear();
  back->v.clear();
  front->n = back->n = p.n;
  front->surface = back->surface = p.surface;
  const std::size_t n = p.v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (d[i] >= 0) front->v.push_back(p.v[i]);
    if (d[i] <= 0) back->v.push_back(p.v[i]);
    if ((d[i] > 0 && d[j] < 0) || (d[i] < 0 && d[j] > 0)) {
      const Eigen::Vector3d x = Crossing(p.v[i], d[i], p.v[j], d[j]);
      front->v.push_back(x);
      back->v.push_back(x);
    }
  }
}

enum class Side { kOutside, kInside, kStraddles, kCoplanar };
Side Classify(const std::vector<double>& d) {
  bool pos = false, neg = false;
  for (double x : d) {
    pos = pos || x > 0;
    neg = neg || x < 0;
  }
  if (pos && neg) return Side::kStraddles;
  if (pos) return Side::kOutside;
  if (neg) return Side::kInside;
  return Side::kCoplanar;
}

// The parts of `poly` outside the region. Returns the polygon itself, unsplit, when the region
// removes nothing from it.
std::vector<Poly> Subtract(const Poly& poly, const Convex& region, TieRule rule) {
  std::vector<Poly> kept;
  Poly cur = poly;
  for (const HalfSpace& h : region.planes) {
    const std::vector<double> d = Distances(cur, h);
    switch (Classify(d)) {
      case Side::kOutside:
        return {poly};
      case Side::kInside:
        continue;
      case Side::kCoplanar: {
        const bool same = h.n.dot(poly.n) > 0;
        if ((same ? rule.same : rule.opposite) == Tie::kOutside) return {poly};
        continue;
      }
      case Side::kStraddles: {
        Poly front, back;
        Split(cur, d, &front, &back);
        if (Clean(&front)) kept.push_back(std::move(front));
        if (!Clean(&back)) return {poly};  // only a sliver was inside: nothing removed
        cur = std::move(back);
        break;
      }
    }
  }
  return kept;  // `cur` is inside the region and is dropped
}

// The part of `poly` strictly inside the region (a polygon in a boundary plane is not inside).
std::vector<Poly> Intersect(const Poly& poly, const Convex& region) {
  Poly cur = poly;
  for (const HalfSpace& h : region.planes) {
    const std::vector<double> d = Distances(cur, h);
    switch (Classify(d)) {
      case Side::kOutside:
      case Side::kCoplanar:
        return {};
      case Side::kInside:
        continue;
      case Side::kStraddles: {
        Poly front, back;
        Split(cur, d, &front, &back);
        if (!Clean(&back)) return {};
        cur = std::move(back);
        break;
      }
    }
  }
  return {cur};
}

void SubtractAll(std::vector<Poly>* pieces, const Convex& region, TieRule rule) {
  std::vector<Poly> out;
  for (const Poly& p : *pieces) {
    std::vector<Poly> r = Subtract(p, region, rule);
    for (Poly& q : r) out.push_back(std::move(q));
  }
  *pieces = std::move(out);
}

Eigen::Vector3d VertexNormal(const Poly& p, const Eigen::Vector3d& q) {
  if (!p.surface.cylindrical) return p.n;
  const Eigen::Vector3d r = q - p.surface.axis_point;
  Eigen::Vector3d radial = r - r.dot(p.surface.axis) * p.surface.axis;
  if (radial.norm() < kEps) return p.n;
  radial.normalize();
  return radial.dot(p.n) >= 0 ? radial : Eigen::Vector3d(-radial);
}

void Emit(const Poly& p, const Color3& color, Mesh* mesh) {
  for (std::size_t i = 1; i + 1 < p.v.size(); ++i) {
    for (std::size_t k : {std::size_t{0}, i, i + 1}) {
      mesh->AddVertex(p.v[k], VertexNormal(p, p.v[k]), color);
    }
  }
}

Poly Flipped(const Poly& p) {
  Poly f = p;
  std::reverse(f.v.begin(), f.v.end());
  f.n = -p.n;
  return f;
}

}  // namespace

void Mesh::AddVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Color3& c) {
  for (int i = 0; i < 3; ++i) {
    positions.push_back(static_cast<float>(p[i]));
    normals.push_back(static_cast<float>(n[i]));
    colors.push_back(c[static_cast<std::size_t>(i)]);
  }
}

void Mesh::Append(const Mesh& other) {
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  colors.insert(colors.end(), other.colors.begin(), other.colors.end());
}

namespace {
Eigen::Vector3d VertexAt(const Mesh& m, std::size_t i) {
  return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
}
}  // namespace

double SignedVolume(const Mesh& mesh) {
  double v = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3d a = VertexAt(mesh, 3 * t), b = VertexAt(mesh, 3 * t + 1),
                          c = VertexAt(mesh, 3 * t + 2);
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

Eigen::Vector3d AreaVectorSum(const Mesh& mesh) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3d a = VertexAt(mesh, 3 * t), b = VertexAt(mesh, 3 * t + 1),
                          c = VertexAt(mesh, 3 * t + 2);
    s += (b - a).cross(c - a) / 2.0;
  }
  return s;
}

Mesh BuildPartMesh(const Part& part, int sides, const SurfaceColors& colors) {
  LAMA_CHECK(sides >= 3);
  std::vector<Convex> solids, holes;
  for (const Component& c : part.components) {
    (c.primitive.is_hole() ? holes : solids).push_back(MakeConvex(c.primitive, c.X_PC, sides));
  }
  Mesh mesh;
  // Outer surface: each solid's faces outside the other solids and outside every hole.
  for (std::size_t i = 0; i < solids.size(); ++i) {
    for (const Poly& face : solids[i].faces) {
      std::vector<Poly> pieces{face};
      for (std::size_t k = 0; k < solids.size() && !pieces.empty(); ++k) {
        if (k == i) continue;
        // Coplanar faces pointing the same way are kept by the lower-numbered solid; faces of
        // touching solids that face each other are inner walls and vanish.
        SubtractAll(&pieces, solids[k], {k < i ? Tie::kInside : Tie::kOutside, Tie::kInside});
      }
      for (std::size_t j = 0; j < holes.size() && !pieces.empty(); ++j) {
        // A face flush with a hole's end is opened; a hole touching the face from outside
        // removes nothing.
        SubtractAll(&pieces, holes[j], {Tie::kInside, Tie::kOutside});
      }
      for (const Poly& p : pieces) Emit(p, colors.outer, &mesh);
    }
  }
  // Hole walls: each hole's faces inside the material and outside the other holes.
  for (std::size_t j = 0; j < holes.size(); ++j) {
    for (const Poly& face : holes[j].faces) {
      std::vector<Poly> pieces;
      for (std::size_t i = 0; i < solids.size(); ++i) {
        std::vector<Poly> inside = Intersect(face, solids[i]);
        for (std::size_t k = 0; k < i && !inside.empty(); ++k) {
          SubtractAll(&inside, solids[k], {Tie::kInside, Tie::kInside});
        }
        for (Poly& p : inside) pieces.push_back(std::move(p));
      }
      for (std::size_t k = 0; k < holes.size() && !pieces.empty(); ++k) {
        if (k == j) continue;
        SubtractAll(&pieces, holes[k], {k < j ? Tie::kInside : Tie::kOutside, Tie::kInside});
      }
      for (const Poly& p : pieces) Emit(Flipped(p), colors.hole, &mesh);
    }
  }
  return mesh;
}

Mesh BuildPrimitiveMesh(const Primitive& primitive, const RigidTransform& X_FC, int sides,
                        const Color3& color) {
  Mesh mesh;
  for (const Poly& p : MakeConvex(primitive, X_FC, sides).faces) Emit(p, color, &mesh);
  return mesh;
}

}  // namespace lama::render
