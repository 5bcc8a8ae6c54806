#pragma once
// Plane geometry for the spatial engine: convex hulls of points in a plane, the distance to a
// convex polygon, and the minimum-area enclosing rectangle of IV.7.1.1 ("a better approximation is
// possible by finding the minimum area enclosing rectangle [Freeman & Shapira]").

#include <Eigen/Core>
#include <vector>

namespace lama::spatial {

// Counter-clockwise convex hull without collinear points (Andrew's monotone chain). Fewer than
// three distinct points give the distinct points.
std::vector<Eigen::Vector2d> ConvexHull2D(std::vector<Eigen::Vector2d> points);

// Distance from p to a convex polygon (counter-clockwise): 0 inside or on it.
double DistanceToConvexPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

// A rectangle turned by `angle` (its x axis is (cos angle, sin angle)).
struct OrientedRectangle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double angle = 0.0;
  Eigen::Vector2d half = Eigen::Vector2d::Zero();  // half sizes along its own axes
  double Area() const { return 4 * half.x() * half.y(); }
  bool Contains(const Eigen::Vector2d& p, double tolerance = 0.0) const;
};

// The smallest-area rectangle containing the points: one of its sides lies along an edge of the
// hull (Freeman & Shapira), so every hull edge direction is tried.
OrientedRectangle MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& points);

}  // namespace lama::spatial
