#include "engine/physics/part_pieces.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/physics/convex_polyhedron.h"

namespace lama::physics {
namespace {

// A convex polyhedron given by its faces (planes and polygons), with the tag of each face.
struct TaggedFace {
  Eigen::Vector3d normal;
  double offset = 0.0;
  std::vector<Eigen::Vector3d> polygon;
  int tag = -1;
};

// The faces of a primitive's polyhedral model in a frame F, given X_FC: the cuboid's six faces or
// the n-gon prism's sides (circumscribed about the true radius) and two ends. `tag_of` maps a
// feature and face index to a tag.
template <typename TagOf>
std::vector<TaggedFace> PrimitiveFaces(const Primitive& prim, int sides, const RigidTransform& X_FC,
                                       TagOf tag_of) {
  std::vector<TaggedFace> faces;
  auto add = [&](const Eigen::Vector3d& n_C, std::vector<Eigen::Vector3d> poly_C, FeatureKind kind,
                 int index) {
    TaggedFace f;
    f.normal = X_FC.RotateVector(n_C);
    for (const Eigen::Vector3d& p : poly_C) f.polygon.push_back(X_FC * p);
    f.offset = f.normal.dot(f.polygon[0]);
    f.tag = tag_of(kind, index);
    faces.push_back(std::move(f));
  };
  if (!prim.is_cylindrical()) {
    const Eigen::Vector3d h = prim.size / 2;
    const struct {
      int axis;
      double sign;
      FeatureKind kind;
    } spec[6] = {{0, 1, FeatureKind::kFront}, {0, -1, FeatureKind::kBack},
                 {1, 1, FeatureKind::kLeft},  {1, -1, FeatureKind::kRight},
                 {2, 1, FeatureKind::kTop},   {2, -1, FeatureKind::kBottom}};
    for (int i = 0; i < 6; ++i) {
      const int a = spec[i].axis;
      const int b = (a + 1) % 3;
      const int c = (a + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[a] = spec[i].sign;
      std::vector<Eigen::Vector3d> poly;
      const double sb[4] = {-1, 1, 1, -1};
      const double sc[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3d p;
        p[a] = spec[i].sign * h[a];
        p[b] = sb[k] * h[b];
        p[c] = sc[k] * h[c] * spec[i].sign;
        poly.push_back(p);
      }
      add(n, poly, spec[i].kind, i);
    }
    return faces;
  }
  const int n = sides;
  const double rc = prim.radius / std::cos(kPi / n);  // corner radius
  const double hl = prim.length / 2;
  auto corner = [&](int k, double z) {
    const double a = 2 * kPi * k / n + kPi / n;
    return Eigen::Vector3d(rc * std::cos(a), rc * std::sin(a), z);
  };
  // A chamfered cylinder (c > 0): the sides end c short of each end, where the n faces tangent to
  // the 45-degree cone take over, down to the end face of the polygon of radius r - c. The cone's
  // faces count as the end's feature (kTop or kBottom).
  const double c = prim.chamfer;
  const double s = (prim.radius - c) / prim.radius;  // the end polygon's scale
  auto end_corner = [&](int k, double z) {
    Eigen::Vector3d p = corner(k, z);
    p.x() *= s;
    p.y() *= s;
    return p;
  };
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    add(Eigen::Vector3d(std::cos(a), std::sin(a), 0),
        {corner(k - 1, -hl + c), corner(k, -hl + c), corner(k, hl - c), corner(k - 1, hl - c)},
        FeatureKind::kSide, k);
  }
  const double r2 = 1.0 / std::sqrt(2.0);
  for (int k = 0; c > 0 && k < n; ++k) {
    const double a = 2 * kPi * k / n;
    add(Eigen::Vector3d(r2 * std::cos(a), r2 * std::sin(a), r2),
        {corner(k - 1, hl - c), corner(k, hl - c), end_corner(k, hl), end_corner(k - 1, hl)},
        FeatureKind::kTop, n + 2 + k);
    add(Eigen::Vector3d(r2 * std::cos(a), r2 * std::sin(a), -r2),
        {end_corner(k - 1, -hl), end_corner(k, -hl), corner(k, -hl + c), corner(k - 1, -hl + c)},
        FeatureKind::kBottom, 2 * n + 2 + k);
  }
  std::vector<Eigen::Vector3d> top;
  std::vector<Eigen::Vector3d> bottom;
  for (int k = 0; k < n; ++k) {
    top.push_back(end_corner(k, hl));
    bottom.push_back(end_corner(n - 1 - k, -hl));
  }
  add(Eigen::Vector3d::UnitZ(), top, FeatureKind::kTop, n);
  add(-Eigen::Vector3d::UnitZ(), bottom, FeatureKind::kBottom, n + 1);
  return faces;
}

int SidesOf(const DecompositionOptions& options, const Part& part, int component) {
  const std::size_t i = static_cast<std::size_t>(component);
  if (i < options.sides.size() && options.sides[i] > 0) return options.sides[i];
  return part.component(component).primitive.sides;
}

// True when every point lies on or outside the plane n . x = d.
bool AllOutside(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& n, double d) {
  for (const Eigen::Vector3d& p : points) {
    if (n.dot(p) < d - 1e-11) return false;
  }
  return true;
}

// True when a face plane of either the piece or the hole separates them.
bool Disjoint(const ConvexPolyhedron& piece, const std::vector<TaggedFace>& hole) {
  const std::vector<Eigen::Vector3d> pv = piece.Vertices();
  for (const TaggedFace& f : hole) {
    if (AllOutside(pv, f.normal, f.offset)) return true;
  }
  std::vector<Eigen::Vector3d> hv;
  for (const TaggedFace& f : hole) hv.insert(hv.end(), f.polygon.begin(), f.polygon.end());
  for (const PolyFace& f : piece.faces()) {
    if (AllOutside(hv, f.normal, f.offset)) return true;
  }
  return false;
}

// The walls of sector k of a cylinder-hole's n (H in C: X_CsH): the planes through its axis at
// angles theta_k +- pi/n, their normals pointing out of the sector.
std::array<HalfSpace, 2> SectorWalls(const RigidTransform& X_CsH, int n, int k) {
  std::array<HalfSpace, 2> w;
  const Eigen::Vector3d c = X_CsH.translation();
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const double phi = 2 * kPi * k / n + side * kPi / n;
    const Eigen::Vector3d t =
        X_CsH.rotation() * (side * Eigen::Vector3d(-std::sin(phi), std::cos(phi), 0));
    w[static_cast<std::size_t>(i)] = {t, t.dot(c), -1};
  }
  return w;
}

// A convex piece of component `component`, each face with its origin (`origins`, by tag).
CollisionPiece HullPiece(const ConvexPolyhedron& p, int component, const RigidTransform& X_PC,
                         const std::vector<FaceOrigin>& origins) {
  CollisionPiece piece;
  piece.component = component;
  piece.shape = PieceShape::kConvexHull;
  piece.X_PC = X_PC;
  piece.vertices_C = p.Vertices();
  piece.volume_in3 = p.Volume();
  for (const PolyFace& f : p.faces()) {
    PieceFace pf;
    pf.normal_C = f.normal;
    pf.offset = f.offset;
    pf.polygon_C = f.loop;
    LAMA_CHECK(f.tag >= 0 && f.tag < static_cast<int>(origins.size()));
    pf.origin = origins[static_cast<std::size_t>(f.tag)];
    if (pf.origin.kind == FaceOrigin::Kind::kHole)
      piece.hole_faces.push_back(static_cast<int>(piece.faces.size()));
    piece.faces.push_back(std::move(pf));
  }
  return piece;
}

}  // namespace

int SidesForCornerGap(double radius, double max_corner_gap, int min_sides) {
  int n = std::max(4, ((std::max(min_sides, 4) + 3) / 4) * 4);
  while (n < 512 && radius * (1.0 / std::cos(kPi / n) - 1.0) > max_corner_gap) n += 4;
  return n;
}

double TightestClearance(const SceneModel& scene, double hole_radius) {
  double best = std::numeric_limits<double>::infinity();
  for (const Part& part : scene.parts) {
    for (const Component& c : part.components) {
      if (c.primitive.type != PrimitiveType::kCylinder) continue;
      if (c.primitive.radius < hole_radius) best = std::min(best, hole_radius - c.primitive.radius);
    }
  }
  return best;
}

std::vector<int> ChooseSides(const SceneModel& scene, const Part& part, double clearance_fraction,
                             double outer_corner_gap) {
  std::vector<int> sides(part.components.size(), 0);
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    const Primitive& prim = part.components[i].primitive;
    if (prim.type != PrimitiveType::kCylinderHole) continue;
    const double clearance = TightestClearance(scene, prim.radius);
    const double gap = std::isfinite(clearance) ? clearance_fraction * clearance : outer_corner_gap;
    sides[i] = SidesForCornerGap(prim.radius, gap, prim.sides);
  }
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    const Component& host = part.components[i];
    if (host.primitive.type != PrimitiveType::kCylinder) continue;
    int n = SidesForCornerGap(host.primitive.radius, outer_corner_gap, host.primitive.sides);
    for (std::size_t j = 0; j < part.components.size(); ++j) {
      const Component& hole = part.components[j];
      if (hole.parent != static_cast<int>(i) || hole.primitive.type != PrimitiveType::kCylinderHole)
        continue;
      const RigidTransform X_CH = host.X_PC.inverse() * hole.X_PC;
      const bool coaxial = X_CH.rotation().col(2).z() > 1 - 1e-12 &&
                           X_CH.rotation().col(0).x() > 1 - 1e-12 &&
                           X_CH.translation().head<2>().norm() < 1e-12;
      if (coaxial) n = std::max(n, sides[j]);
    }
    sides[i] = n;
  }
  return sides;
}

std::vector<CollisionPiece> DecomposePart(const Part& part, const DecompositionOptions& options) {
  std::vector<CollisionPiece> out;
  std::vector<FaceOrigin> origins;  // indexed by tag
  auto new_tag = [&](FaceOrigin o) {
    origins.push_back(o);
    return static_cast<int>(origins.size()) - 1;
  };
  const int internal_tag = new_tag(FaceOrigin{});

  for (std::size_t si = 0; si < part.components.size(); ++si) {
    const Component& host = part.components[si];
    if (host.primitive.is_hole()) continue;
    const int host_index = static_cast<int>(si);
    std::vector<int> holes;
    for (std::size_t hi = 0; hi < part.components.size(); ++hi) {
      if (part.components[hi].primitive.is_hole() && part.components[hi].parent == host_index)
        holes.push_back(static_cast<int>(hi));
    }
    if (holes.empty()) {
      CollisionPiece piece;
      piece.component = host_index;
      piece.X_PC = host.X_PC;
      piece.volume_in3 = host.primitive.Volume();
      if (host.primitive.is_cylindrical()) {
        piece.shape = PieceShape::kCylinder;
        piece.radius = host.primitive.radius;
        piece.half_length = host.primitive.length / 2;
        piece.chamfer = host.primitive.chamfer;
      } else {
        piece.shape = PieceShape::kBox;
        piece.half_extents = host.primitive.size / 2;
      }
      out.push_back(std::move(piece));
      continue;
    }

    // The host's polyhedral model, clipped from a larger box so that every face gets its tag.
    const std::vector<TaggedFace> host_faces =
        PrimitiveFaces(host.primitive, SidesOf(options, part, host_index),
                       RigidTransform::Identity(), [&](FeatureKind kind, int) {
                         return new_tag(FaceOrigin{FaceOrigin::Kind::kHost, host_index, kind, -1});
                       });
    const Eigen::Vector3d reach =
        Eigen::Vector3d::Constant(2 * host.primitive.HalfExtents().maxCoeff() + 1.0);
    ConvexPolyhedron hull = ConvexPolyhedron::Box(-reach, reach, internal_tag);
    for (const TaggedFace& f : host_faces) hull = hull.Clipped(f.normal, f.offset, f.tag);
    std::vector<ConvexPolyhedron> pieces = {hull};

    // Cuts the pieces by a convex hole given by its faces: a piece that meets it is split into its
    // parts outside each face f within f's cell (`cells`).
    auto subtract = [&](const std::vector<TaggedFace>& hole_faces,
                        const std::vector<std::vector<HalfSpace>>& cells, double grow) {
      // A box around the hole, a little larger than it: most of a large piece lies outside it and
      // stays whole; only what is inside is cut into the hole's cones.
      Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d box_hi = -box_lo;
      for (const TaggedFace& f : hole_faces) {
        for (const Eigen::Vector3d& v : f.polygon) {
          box_lo = box_lo.cwiseMin(v);
          box_hi = box_hi.cwiseMax(v);
        }
      }
      box_lo -= Eigen::Vector3d::Constant(grow);
      box_hi += Eigen::Vector3d::Constant(grow);
      std::vector<ConvexPolyhedron> next;
      for (const ConvexPolyhedron& whole : pieces) {
        if (Disjoint(whole, hole_faces)) {
          next.push_back(whole);
          continue;
        }
        ConvexPolyhedron p = whole;
        {
          ConvexPolyhedron inside = whole;
          for (int a = 0; a < 3; ++a) {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[a] = 1;
            inside =
                inside.Clipped(n, box_hi[a], internal_tag).Clipped(-n, -box_lo[a], internal_tag);
          }
          if (inside.Volume() < 0.5 * whole.Volume()) {
            // Keep the parts outside the box whole: outside face i, inside faces 0..i-1.
            ConvexPolyhedron rest = whole;
            for (int a = 0; a < 3; ++a) {
              for (int s = 0; s < 2; ++s) {
                Eigen::Vector3d n = Eigen::Vector3d::Zero();
                n[a] = s == 0 ? 1 : -1;
                const double d = s == 0 ? box_hi[a] : -box_lo[a];
                ConvexPolyhedron outside = rest.Clipped(-n, -d, internal_tag);
                if (!outside.empty() && outside.Volume() > options.min_piece_volume_in3)
                  next.push_back(std::move(outside));
                rest = rest.Clipped(n, d, internal_tag);
              }
            }
            p = rest;
            if (p.empty()) continue;
          }
        }
        for (std::size_t fi = 0; fi < hole_faces.size(); ++fi) {
          const TaggedFace& f = hole_faces[fi];
          ConvexPolyhedron q = p.Clipped(-f.normal, -f.offset, f.tag);  // outside face f ...
          for (const HalfSpace& wall : cells[fi]) {                     // ... within its cell
            if (q.empty()) break;
            q = q.Clipped(wall.normal, wall.offset, internal_tag);
          }
          if (!q.empty() && q.Volume() > options.min_piece_volume_in3) next.push_back(std::move(q));
        }
      }
      pieces = std::move(next);
    };

    // Largest holes first: later, smaller holes then split fewer pieces.
    std::stable_sort(holes.begin(), holes.end(), [&](int a, int b) {
      return part.component(a).primitive.Volume() > part.component(b).primitive.Volume();
    });
    for (int h : holes) {
      const Component& hole = part.component(h);
      const RigidTransform X_CsH = host.X_PC.inverse() * hole.X_PC;
      const std::vector<TaggedFace> hole_faces = PrimitiveFaces(
          hole.primitive, SidesOf(options, part, h), X_CsH, [&](FeatureKind kind, int i) {
            return new_tag(FaceOrigin{FaceOrigin::Kind::kHole, h, kind, i});
          });
      const Eigen::Vector3d c = X_CsH.translation();  // inside the hole
      // The space outside the hole is split into cells, one per face of the hole's polyhedron, and
      // a piece outside face f is cut to f's cell. A cylinder-hole's cells are the sectors of the
      // slab between its ends (bounded by the planes through the axis and the polygon's corners)
      // and the two half-spaces beyond its ends: the region beyond a blind hole's bottom stays one
      // piece. A cuboid-hole's cells are the cones from its centre through each face.
      std::vector<std::vector<HalfSpace>> cells(hole_faces.size());
      if (hole.primitive.is_cylindrical()) {
        const int n = static_cast<int>(hole_faces.size()) - 2;
        const Eigen::Vector3d axis = X_CsH.rotation().col(2);
        const double half = hole.primitive.length / 2;
        for (int k = 0; k < n; ++k) {
          std::vector<HalfSpace>& cell = cells[static_cast<std::size_t>(k)];
          cell.push_back({axis, axis.dot(c) + half, -1});
          cell.push_back({-axis, -axis.dot(c) + half, -1});
          for (const HalfSpace& wall : SectorWalls(X_CsH, n, k)) cell.push_back(wall);
        }
      } else {
        for (std::size_t fi = 0; fi < hole_faces.size(); ++fi) {
          const TaggedFace& f = hole_faces[fi];
          Eigen::Vector3d g = Eigen::Vector3d::Zero();
          for (const Eigen::Vector3d& v : f.polygon) g += v;
          g /= static_cast<double>(f.polygon.size());
          for (std::size_t e = 0; e < f.polygon.size(); ++e) {
            const Eigen::Vector3d& a = f.polygon[e];
            const Eigen::Vector3d& b = f.polygon[(e + 1) % f.polygon.size()];
            Eigen::Vector3d m = (a - c).cross(b - c);
            if (m.norm() < 1e-14) continue;
            m.normalize();
            if (m.dot(g - c) > 0) m = -m;
            cells[fi].push_back({m, m.dot(c), -1});
          }
        }
      }
      subtract(hole_faces, cells,
               hole.primitive.is_cylindrical() ? 0.5 * hole.primitive.radius
                                               : 0.25 * hole.primitive.size.minCoeff());
    }

    // Mouth chamfers (Primitive::mouth_chamfer): at each mouth where a cylinder-hole opens into
    // another hole, the frustum of the 45-degree cone is cut too, from radius r c deep in the bore
    // to r + 2 c as far out in the opening, in the hole's own sectors; its sides are the hole's
    // side feature.
    for (int h : holes) {
      const Component& hole = part.component(h);
      const double mc = hole.primitive.mouth_chamfer;
      if (mc <= 0) continue;
      const RigidTransform X_CsH = host.X_PC.inverse() * hole.X_PC;
      const int n = SidesOf(options, part, h);
      const double r = hole.primitive.radius;
      const double sec = 1.0 / std::cos(kPi / n);
      for (const HoleMouth& m : ChamferedMouths(part, h)) {
        const double t_bore = m.z - m.open * mc;
        const double t_open = m.z + m.open * mc;
        auto corner = [&](int k, double t) {
          const double rho = (r + mc + m.open * (t - m.z)) * sec;
          const double a = 2 * kPi * k / n + kPi / n;
          return Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), t);
        };
        std::vector<TaggedFace> faces;
        auto add = [&](std::vector<Eigen::Vector3d> poly_H, const Eigen::Vector3d& out_H, int tag) {
          TaggedFace f;
          Eigen::Vector3d nrm = (poly_H[1] - poly_H[0]).cross(poly_H[2] - poly_H[0]).normalized();
          if (nrm.dot(out_H) < 0) {
            nrm = -nrm;
            std::reverse(poly_H.begin(), poly_H.end());
          }
          f.normal = X_CsH.RotateVector(nrm);
          for (const Eigen::Vector3d& p : poly_H) f.polygon.push_back(X_CsH * p);
          f.offset = f.normal.dot(f.polygon[0]);
          f.tag = tag;
          faces.push_back(std::move(f));
        };
        for (int k = 0; k < n; ++k) {
          const double a = 2 * kPi * k / n;
          add({corner(k - 1, t_bore), corner(k, t_bore), corner(k, t_open), corner(k - 1, t_open)},
              Eigen::Vector3d(std::cos(a), std::sin(a), 0),
              new_tag(FaceOrigin{FaceOrigin::Kind::kHole, h, FeatureKind::kSide, k}));
        }
        for (double t : {t_bore, t_open}) {
          std::vector<Eigen::Vector3d> ring;
          for (int k = 0; k < n; ++k) ring.push_back(corner(k, t));
          add(ring, Eigen::Vector3d(0, 0, t == t_open ? m.open : -m.open), internal_tag);
        }
        // Within a sector the bore's side and the chamfer's face bound one convex piece (the
        // chamfer turns away from the axis), so a piece of one sector that the frustum meets is cut
        // at the mouth's plane and its part on the bore's side clipped by its sector's face, with
        // no piece boundary across the bore at the chamfer's end (where a pin's tip would catch
        // on it). Other pieces the frustum meets are cut into its cells, as a hole's are.
        const Eigen::Vector3d c = X_CsH.translation();
        const Eigen::Vector3d axis = X_CsH.rotation().col(2);
        const Eigen::Vector3d to_open = m.open * axis;
        const double mouth_plane = to_open.dot(c) + m.open * m.z;  // to_open . x there
        auto walls = [&](int k) { return SectorWalls(X_CsH, n, k); };
        // A piece within sector k: its part on the opening's side stays, its part on the bore's
        // side is clipped by the sector's face.
        std::vector<ConvexPolyhedron> next;
        auto keep = [&](ConvexPolyhedron p) {
          if (!p.empty() && p.Volume() > options.min_piece_volume_in3) next.push_back(std::move(p));
        };
        auto chamfer = [&](const ConvexPolyhedron& p, int k) {
          keep(p.Clipped(-to_open, -mouth_plane, internal_tag));
          const TaggedFace& f = faces[static_cast<std::size_t>(k)];
          keep(p.Clipped(to_open, mouth_plane, internal_tag).Clipped(-f.normal, -f.offset, f.tag));
        };
        for (const ConvexPolyhedron& whole : pieces) {
          if (Disjoint(whole, faces)) {
            next.push_back(whole);
            continue;
          }
          // The sector the piece lies in, from its centroid's angle about the hole's axis.
          const std::vector<Eigen::Vector3d> verts = whole.Vertices();
          Eigen::Vector3d g = Eigen::Vector3d::Zero();
          for (const Eigen::Vector3d& v : verts) g += v;
          g /= static_cast<double>(verts.size());
          const Eigen::Vector3d g_H = X_CsH.inverse() * g;
          const double angle = std::atan2(g_H.y(), g_H.x());
          const int k = ((static_cast<int>(std::lround(angle * n / (2 * kPi))) % n) + n) % n;
          bool in_sector = true;
          for (const HalfSpace& wall : walls(k)) {
            for (const Eigen::Vector3d& v : verts)
              in_sector = in_sector && wall.normal.dot(v) <= wall.offset + 1e-9;
          }
          if (in_sector) {
            chamfer(whole, k);
            continue;
          }
          // A piece across sectors is cut along their walls first (boundaries along the axis).
          for (int j = 0; j < n; ++j) {
            ConvexPolyhedron q = whole;
            for (const HalfSpace& wall : walls(j)) {
              if (!q.empty()) q = q.Clipped(wall.normal, wall.offset, internal_tag);
            }
            if (!q.empty() && q.Volume() > options.min_piece_volume_in3) chamfer(q, j);
          }
        }
        pieces = std::move(next);
      }
    }

    for (const ConvexPolyhedron& p : pieces)
      out.push_back(HullPiece(p, host_index, host.X_PC, origins));
  }
  return out;
}

namespace {

// Picks, among candidates (distance to the point, outward normal, value), those within
// `tolerance` of the nearest, the one whose normal best matches `normal` (the first of equals).
// `each(visit)` calls visit(distance, normal, value) for every candidate, the same ones in the
// same order each time: it is called twice, so nothing is stored (the runtime names every contact
// point of every step, and a vector per name was a tenth of a quiet step).
template <typename T, typename Each>
T Choose(const Each& each, const Eigen::Vector3d& normal, double tolerance) {
  double nearest = std::numeric_limits<double>::infinity();
  each([&](double distance, const Eigen::Vector3d&, const T&) {
    nearest = std::min(nearest, distance);
  });
  T best{};
  double best_dot = -2.0;
  each([&](double distance, const Eigen::Vector3d& n, const T& value) {
    if (distance > nearest + tolerance) return;
    const double dot = n.dot(normal);
    if (dot > best_dot) {
      best_dot = dot;
      best = value;
    }
  });
  return best;
}

}  // namespace

FeatureKind ClassifyBoxPoint(const Eigen::Vector3d& half, const Eigen::Vector3d& p_B,
                             const Eigen::Vector3d& normal_B, double tolerance) {
  const auto each = [&](const auto& visit) {
    static constexpr FeatureKind kinds[3][2] = {{FeatureKind::kBack, FeatureKind::kFront},
                                                {FeatureKind::kRight, FeatureKind::kLeft},
                                                {FeatureKind::kBottom, FeatureKind::kTop}};
    for (int a = 0; a < 3; ++a) {
      for (int s = 0; s < 2; ++s) {
        const double sign = s == 0 ? -1.0 : 1.0;
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[a] = sign;
        visit(std::abs(half[a] - sign * p_B[a]), n, kinds[a][s]);
      }
    }
  };
  return Choose<FeatureKind>(each, normal_B, tolerance);
}

PieceFeature ClassifyPoint(const Part& part, const CollisionPiece& piece,
                           const Eigen::Vector3d& p_C, const Eigen::Vector3d& normal_C,
                           double tolerance) {
  const Primitive& prim = part.component(piece.component).primitive;
  if (piece.shape == PieceShape::kBox) {
    return {piece.component, ClassifyBoxPoint(prim.size / 2, p_C, normal_C, tolerance)};
  }
  if (piece.shape == PieceShape::kCylinder) {
    const double rho = p_C.head<2>().norm();
    const Eigen::Vector3d radial =
        rho > 0 ? Eigen::Vector3d(p_C.x() / rho, p_C.y() / rho, 0) : Eigen::Vector3d::UnitX();
    const double h = piece.half_length;
    const double ch = piece.chamfer;
    const auto each = [&](const auto& visit) {
      visit(std::abs(prim.radius - rho) + std::max(0.0, std::abs(p_C.z()) - (h - ch)), radial,
            FeatureKind::kSide);
      visit(std::abs(h - p_C.z()), Eigen::Vector3d::UnitZ(), FeatureKind::kTop);
      visit(std::abs(h + p_C.z()), -Eigen::Vector3d::UnitZ(), FeatureKind::kBottom);
      if (ch > 0) {
        // The chamfers' cones, rho + |z| = r + h - c, belong to their ends.
        const double off =
            std::abs(rho + std::abs(p_C.z()) - (prim.radius + h - ch)) / std::sqrt(2.0);
        const double zs = p_C.z() < 0 ? -1.0 : 1.0;
        const Eigen::Vector3d n = (radial + zs * Eigen::Vector3d::UnitZ()).normalized();
        visit(off, n, zs > 0 ? FeatureKind::kTop : FeatureKind::kBottom);
      }
    };
    return {piece.component, Choose<FeatureKind>(each, normal_C, tolerance)};
  }
  bool any = false;
  for (const PieceFace& f : piece.faces) any = any || f.origin.kind != FaceOrigin::Kind::kInternal;
  if (!any) return {piece.component, FeatureKind::kCenter};
  const auto each = [&](const auto& visit) {
    for (const PieceFace& f : piece.faces) {
      if (f.origin.kind == FaceOrigin::Kind::kInternal) continue;
      visit(std::abs(f.offset - f.normal_C.dot(p_C)), f.normal_C,
            PieceFeature{f.origin.component, f.origin.feature});
    }
  };
  return Choose<PieceFeature>(each, normal_C, tolerance);
}

}  // namespace lama::physics
