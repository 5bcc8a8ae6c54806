#include "engine/spatial/cylindrical.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "engine/common/units.h"
#include "engine/spatial/planar_hull.h"

namespace lama::spatial {
namespace {

constexpr double kTwoPi = 2 * kPi;

// The section of one convex piece whose projection does not contain the axis, or whose
// projection has the axis on its boundary (`touching`).
AnnulusSection SectionOfPiece(const std::vector<Eigen::Vector3d>& pts_A, bool lower_half,
                              bool touching) {
  AnnulusSection s;
  std::vector<Eigen::Vector2d> xy;
  for (const Eigen::Vector3d& p : pts_A) {
    xy.emplace_back(p.x(), p.y());
    s.z = s.z.Hull(Interval::Point(p.z()));
  }
  const std::vector<Eigen::Vector2d> hull = ConvexHull2D(xy);
  double r_max = 0;
  for (const Eigen::Vector2d& p : xy) r_max = std::max(r_max, p.norm());
  const double r_min = touching ? 0.0 : DistanceToConvexPolygon(hull, Eigen::Vector2d::Zero());
  s.r = {r_min, r_max};
  if (touching) {
    // The half y >= 0 spans theta in [0, pi]; y <= 0 spans [pi, 2 pi].
    double lo = kTwoPi, hi = 0;
    for (const Eigen::Vector2d& p : xy) {
      if (p.norm() < 1e-12) continue;
      double t = std::atan2(lower_half ? -p.y() : p.y(), p.x());  // in [-pi, pi]
      t = std::clamp(t, 0.0, kPi);
      if (lower_half) t = kTwoPi - t;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    if (lo > hi) lo = hi = 0;
    s.theta = {lo, hi - lo};
    return s;
  }
  // Angles relative to the direction of the centroid lie within (-pi, pi) of it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : xy) mean += p;
  const double ref = std::atan2(mean.y(), mean.x());
  double lo = kPi, hi = -kPi;
  for (const Eigen::Vector2d& p : xy) {
    const double t = std::remainder(std::atan2(p.y(), p.x()) - ref, kTwoPi);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  s.theta = {WrapTo(ref + lo, kTwoPi), hi - lo};
  return s;
}

std::vector<Eigen::Vector3d> InFrame(const ConvexPolyhedron& poly_W, const RigidTransform& X_AW) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : poly_W.vertices()) out.push_back(X_AW * v);
  return out;
}

}  // namespace

CylindricalPoint ToCylindrical(const Eigen::Vector3d& p) {
  return {std::hypot(p.x(), p.y()), WrapTo(std::atan2(p.y(), p.x()), kTwoPi), p.z()};
}

Eigen::Vector3d FromCylindrical(const CylindricalPoint& c) {
  return {c.r * std::cos(c.theta), c.r * std::sin(c.theta), c.z};
}

bool AnnulusSection::Contains(const Eigen::Vector3d& p, double tol) const {
  const CylindricalPoint c = ToCylindrical(p);
  if (!r.Contains(c.r, tol) || !z.Contains(c.z, tol)) return false;
  if (c.r <= tol) return r.lo <= tol;
  // An angular tolerance matching `tol` at this radius.
  return theta.Contains(c.theta, kTwoPi, tol / c.r);
}

double AnnulusSection::Volume() const {
  if (IsEmpty()) return 0;
  return 0.5 * theta.width * (r.hi * r.hi - r.lo * r.lo) * z.Length();
}

Box3 AnnulusSection::BoundingBox() const {
  if (IsEmpty()) return {};
  Box3 box;
  for (double rr : {r.lo, r.hi}) {
    for (double t : {theta.start, theta.end()}) {
      box = box.Hull(Eigen::Vector3d(rr * std::cos(t), rr * std::sin(t), z.lo));
    }
  }
  // Extreme directions crossed by the arc, at the outer radius.
  for (int k = 0; k < 8; ++k) {
    const double t = k * kPi / 2;
    if (theta.Contains(t, kTwoPi))
      box = box.Hull(Eigen::Vector3d(r.hi * std::cos(t), r.hi * std::sin(t), z.lo));
  }
  box.lo.z() = z.lo;
  box.hi.z() = z.hi;
  return box;
}

AnnulusSection AnnulusSection::Swept(double angle) const {
  AnnulusSection s = *this;
  if (angle < 0) s.theta.start = WrapTo(s.theta.start + angle, kTwoPi);
  s.theta.width = std::min(kTwoPi, s.theta.width + std::abs(angle));
  return s;
}

std::string AnnulusSection::ToString() const {
  return fmt::format("r {} theta {} z {}", r.ToString(), theta.ToString(), z.ToString());
}

std::vector<AnnulusSection> SectionsOf(const ConvexPolyhedron& poly_W, const RigidTransform& X_WA) {
  if (poly_W.IsEmpty()) return {};
  const RigidTransform X_AW = X_WA.inverse();
  const std::vector<Eigen::Vector3d> pts = InFrame(poly_W, X_AW);
  std::vector<Eigen::Vector2d> xy;
  double scale = 1;
  for (const Eigen::Vector3d& p : pts) {
    xy.emplace_back(p.x(), p.y());
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const std::vector<Eigen::Vector2d> hull = ConvexHull2D(xy);
  if (hull.size() >= 3 && DistanceToConvexPolygon(hull, Eigen::Vector2d::Zero()) > 1e-12 * scale) {
    return {SectionOfPiece(pts, false, false)};
  }
  // The axis passes through (or touches) the polyhedron: cut it at the plane y_A = 0.
  const Eigen::Vector3d y_W = X_WA.rotation().col(1);
  const double offset = y_W.dot(X_WA.translation());
  std::vector<AnnulusSection> out;
  const ConvexPolyhedron upper = poly_W.Clipped({-y_W, -offset});
  const ConvexPolyhedron lower = poly_W.Clipped({y_W, offset});
  if (!upper.IsEmpty()) out.push_back(SectionOfPiece(InFrame(upper, X_AW), false, true));
  if (!lower.IsEmpty()) out.push_back(SectionOfPiece(InFrame(lower, X_AW), true, true));
  if (out.empty()) {
    // Flat in y (the polyhedron lies in the cutting plane within rounding): one section.
    AnnulusSection s = SectionOfPiece(pts, false, true);
    out.push_back(s);
  }
  return out;
}

std::vector<ConvexPolyhedron> EnclosingPolyhedra(const AnnulusSection& s,
                                                 const RigidTransform& X_WA, double max_arc) {
  std::vector<ConvexPolyhedron> out;
  if (s.IsEmpty()) return out;
  const int pieces = std::max(1, static_cast<int>(std::ceil(s.theta.width / max_arc - 1e-12)));
  const double w = s.theta.width / pieces;
  for (int i = 0; i < pieces; ++i) {
    const double t0 = s.theta.start + i * w;
    const double t1 = t0 + w;
    const double tm = 0.5 * (t0 + t1);
    auto at = [](double r, double t) { return Eigen::Vector2d(r * std::cos(t), r * std::sin(t)); };
    std::vector<Eigen::Vector2d> polygon;
    if (s.r.lo > 1e-12) {
      polygon.push_back(at(s.r.lo, t0));
    } else {
      polygon.push_back(Eigen::Vector2d::Zero());
    }
    polygon.push_back(at(s.r.hi, t0));
    if (w > 1e-12) {
      polygon.push_back(at(s.r.hi / std::cos(w / 2), tm));
      polygon.push_back(at(s.r.hi, t1));
      if (s.r.lo > 1e-12) polygon.push_back(at(s.r.lo, t1));
    }
    const std::vector<Eigen::Vector2d> hull = ConvexHull2D(polygon);
    if (hull.size() < 3) {
      // A radial segment (no angular width): a thin sliver around it keeps it a solid.
      const Eigen::Vector2d dir = at(1.0, t0);
      const Eigen::Vector2d nrm(-dir.y(), dir.x());
      const double e = 1e-9;
      out.push_back(ConvexPolyhedron::Prism({s.r.lo * dir - e * nrm, s.r.hi * dir - e * nrm,
                                             s.r.hi * dir + e * nrm, s.r.lo * dir + e * nrm},
                                            s.z, X_WA));
      continue;
    }
    out.push_back(ConvexPolyhedron::Prism(hull, s.z, X_WA));
  }
  return out;
}

}  // namespace lama::spatial
