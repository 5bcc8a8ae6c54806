#include "engine/spatial/planar_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lama::spatial {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

}  // namespace

std::vector<Eigen::Vector2d> ConvexHull2D(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
                        return (a - b).norm() < 1e-15;
                      }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  double scale = 1;
  for (const auto& q : p) scale = std::max(scale, q.cwiseAbs().maxCoeff());
  const double eps = 1e-14 * scale * scale;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= eps) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], p[i - 1]) <= eps) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

double DistanceToConvexPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return (hull[0] - p).norm();
  bool inside = hull.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (Cross(a, b, p) < 0) inside = false;
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return inside ? 0.0 : best;
}

bool OrientedRectangle::Contains(const Eigen::Vector2d& p, double tolerance) const {
  const Eigen::Vector2d d = p - center;
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return std::abs(local.x()) <= half.x() + tolerance && std::abs(local.y()) <= half.y() + tolerance;
}

OrientedRectangle MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& points) {
  const std::vector<Eigen::Vector2d> hull = ConvexHull2D(points);
  std::vector<double> angles{0.0};
  const std::size_t edges = hull.size() >= 3 ? hull.size() : (hull.size() == 2 ? 1 : 0);
  for (std::size_t i = 0; i < edges; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    angles.push_back(std::atan2(e.y(), e.x()));
  }
  OrientedRectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  for (double a : angles) {
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const Eigen::Vector2d& p : hull) {
      const Eigen::Vector2d q(c * p.x() + s * p.y(), -s * p.x() + c * p.y());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const double area = (hi - lo).prod();
    if (area < best_area - 1e-15) {
      best_area = area;
      const Eigen::Vector2d mid = 0.5 * (lo + hi);
      best.center = Eigen::Vector2d(c * mid.x() - s * mid.y(), s * mid.x() + c * mid.y());
      best.angle = a;
      best.half = 0.5 * (hi - lo);
    }
  }
  return best;
}

}  // namespace lama::spatial
