#include "engine/spatial/aligned_cover.h"

#include <algorithm>
#include <cmath>

namespace lama::spatial {
namespace {

int Columns(double extent, const CoverOptions& o) {
  if (extent <= 0) return 1;
  return std::clamp(static_cast<int>(std::ceil(extent / o.resolution)), 1, o.max_columns);
}

// The z interval of the vertical line through (x, y) inside the polyhedron (in F).
Interval Chord(const ConvexPolyhedron& poly_F, double x, double y) {
  Interval t = Interval::Unbounded();
  for (const PolyFace& f : poly_F.faces()) {
    const Eigen::Vector3d& n = f.plane.normal;
    const double rest = f.plane.offset - n.x() * x - n.y() * y;  // n.z * z <= rest
    if (std::abs(n.z()) < 1e-15) {
      if (rest < 0) return Interval::Empty();
      continue;
    }
    if (n.z() > 0) {
      t.hi = std::min(t.hi, rest / n.z());
    } else {
      t.lo = std::max(t.lo, rest / n.z());
    }
  }
  return t;
}

}  // namespace

bool AlignedWith(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF) {
  for (const PolyFace& f : poly_W.faces()) {
    const Eigen::Vector3d n_F = X_WF.rotation().transpose() * f.plane.normal;
    if (n_F.cwiseAbs().maxCoeff() < 1 - 1e-9) return false;
  }
  return true;
}

namespace {

// Calls column(x0, x1, y0, y1, slab) for the columns of the polyhedron (in F) cut along x and y;
// `slab` is its part between x0 and x1. A polyhedron aligned with F is its own bounding box.
template <typename Column>
BoxSet3 Cover(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF, const CoverOptions& o,
              Column column) {
  if (poly_W.IsEmpty()) return {};
  const ConvexPolyhedron poly_F = poly_W.Transformed(X_WF.inverse());
  const Box3 bounds = poly_F.BoundingBox();
  if (AlignedWith(poly_W, X_WF)) return BoxSet3(bounds);
  const int nx = Columns(bounds.Size().x(), o);
  const int ny = Columns(bounds.Size().y(), o);
  std::vector<Box3> boxes;
  for (int i = 0; i < nx; ++i) {
    const double x0 = bounds.lo.x() + bounds.Size().x() * i / nx;
    const double x1 = bounds.lo.x() + bounds.Size().x() * (i + 1) / nx;
    const ConvexPolyhedron slab =
        poly_F.Clipped({Eigen::Vector3d::UnitX(), x1}).Clipped({-Eigen::Vector3d::UnitX(), -x0});
    if (slab.IsEmpty()) continue;
    for (int j = 0; j < ny; ++j) {
      const double y0 = bounds.lo.y() + bounds.Size().y() * j / ny;
      const double y1 = bounds.lo.y() + bounds.Size().y() * (j + 1) / ny;
      const Box3 b = column(poly_F, slab, x0, x1, y0, y1);
      if (!b.IsEmpty()) boxes.push_back(b);
    }
  }
  return BoxSet3::FromBoxes(boxes);
}

}  // namespace

BoxSet3 OuterCover(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF,
                   const CoverOptions& o) {
  return Cover(
      poly_W, X_WF, o,
      [](const ConvexPolyhedron&, const ConvexPolyhedron& slab, double, double, double y0,
         double y1) {
        const Box3 slab_box = slab.BoundingBox();
        if (y1 < slab_box.lo.y() || y0 > slab_box.hi.y()) return Box3::Empty();
        const ConvexPolyhedron column =
            slab.Clipped({Eigen::Vector3d::UnitY(), y1}).Clipped({-Eigen::Vector3d::UnitY(), -y0});
        return column.IsEmpty() ? Box3::Empty() : column.BoundingBox();
      });
}

BoxSet3 InnerCover(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF,
                   const CoverOptions& o) {
  return Cover(poly_W, X_WF, o,
               [](const ConvexPolyhedron& poly_F, const ConvexPolyhedron&, double x0, double x1,
                  double y0, double y1) {
                 // The column is inside over the z range common to its four corner chords
                 // (convexity).
                 const Interval z = Chord(poly_F, x0, y0)
                                        .Intersect(Chord(poly_F, x1, y0))
                                        .Intersect(Chord(poly_F, x0, y1))
                                        .Intersect(Chord(poly_F, x1, y1));
                 if (z.IsEmpty() || z.Length() <= 0) return Box3::Empty();
                 return Box3({x0, y0, z.lo}, {x1, y1, z.hi});
               });
}

}  // namespace lama::spatial
