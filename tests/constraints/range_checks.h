#pragma once
// Helpers for the constraint-range tests: sampling poses of a range, and checking constraints on
// poses directly (so that the ranges are tested against the definitions, not against themselves).

#include <random>
#include <vector>

#include "engine/common/units.h"
#include "engine/constraints/pose_range.h"
#include "engine/geometry/feature.h"
#include "engine/spatial/intersection.h"

namespace lama::constraints::testing {

inline double SampleAngle(const spatial::AngleSet& s, std::mt19937& rng) {
  const std::vector<spatial::AngleInterval> arcs = s.Arcs();
  if (arcs.empty()) return 0.0;
  std::uniform_int_distribution<std::size_t> pick(0, arcs.size() - 1);
  const spatial::AngleInterval& a = arcs[pick(rng)];
  std::uniform_real_distribution<double> u(0, 1);
  return a.start + u(rng) * a.width;
}

struct SampledPose {
  RigidTransform X_WO;
  Eigen::Vector3d p_B;
};

// Poses with positions from `set` (of the range's base frame) and angles from its orientation
// range.
inline std::vector<SampledPose> SamplePoses(const PoseRange& r, const spatial::BoxSet3& set,
                                            std::mt19937& rng, int n) {
  std::vector<SampledPose> out;
  if (set.IsEmpty()) return out;
  std::uniform_int_distribution<std::size_t> pick(0, set.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    const spatial::Box3& b = set.boxes()[pick(rng)];
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = b.lo[k] + u(rng) * (b.hi[k] - b.lo[k]);
    const double theta = SampleAngle(r.orientation.theta, rng);
    const double psi = SampleAngle(r.orientation.psi, rng);
    out.push_back({r.Pose(p, theta, psi), p});
  }
  return out;
}

// Whether two faces (in their planes) overlap: rectangles by separating axes, discs exactly.
inline bool FacesOverlap(const Feature& a, const RigidTransform& X_Wa, const Feature& b,
                         const RigidTransform& X_Wb, double tol = 1e-9) {
  // Everything in b's face frame (z its normal); a is assumed coplanar.
  const RigidTransform X_ba = X_Wb.inverse() * X_Wa;
  const Eigen::Vector2d ca = X_ba.translation().head<2>();
  auto rect_corners = [](const Feature& f, const RigidTransform& X) {
    std::vector<Eigen::Vector2d> c;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p((i & 1 ? 1 : -1) * f.half_extents.x(),
                              (i & 2 ? 1 : -1) * f.half_extents.y(), 0);
      c.push_back((X * p).head<2>());
    }
    return c;
  };
  auto dist_to_rect = [](const Eigen::Vector2d& p, const Eigen::Vector2d& half) {
    const Eigen::Vector2d q = p.cwiseAbs() - half;
    return Eigen::Vector2d(std::max(q.x(), 0.0), std::max(q.y(), 0.0)).norm();
  };
  const bool a_disc = a.shape == FeatureShape::kDisc, b_disc = b.shape == FeatureShape::kDisc;
  if (a_disc && b_disc) return ca.norm() <= a.radius + b.radius + tol;
  if (a_disc) return dist_to_rect(ca, b.half_extents) <= a.radius + tol;
  if (b_disc)
    return dist_to_rect(X_ba.inverse().translation().head<2>(), a.half_extents) <= b.radius + tol;
  const std::vector<Eigen::Vector2d> pa = rect_corners(a, X_ba);
  const std::vector<Eigen::Vector2d> pb = rect_corners(b, RigidTransform());
  const Eigen::Matrix2d Ra = X_ba.rotation().block<2, 2>(0, 0);
  for (const Eigen::Vector2d& axis : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                      Eigen::Vector2d(Ra.col(0)), Eigen::Vector2d(Ra.col(1))}) {
    double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
    for (const auto& p : pa) amin = std::min(amin, p.dot(axis)), amax = std::max(amax, p.dot(axis));
    for (const auto& p : pb) bmin = std::min(bmin, p.dot(axis)), bmax = std::max(bmax, p.dot(axis));
    if (amax < bmin - tol || bmax < amin - tol) return false;
  }
  return true;
}

}  // namespace lama::constraints::testing
