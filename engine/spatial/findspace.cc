#include "engine/spatial/findspace.h"

#include <algorithm>
#include <cmath>

#include "engine/common/units.h"

namespace lama::spatial {
namespace {

// Sorted, distinct cut positions within [lo, hi] (both ends included).
std::vector<double> Cuts(double lo, double hi, const std::vector<double>& candidates) {
  std::vector<double> out{lo, hi};
  for (double c : candidates) {
    if (c > lo && c < hi) out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The sliding window of III.3.2 over pieces of widths `width`: calls emit(i, j) for each group of
// pieces i..j (inclusive).
template <typename Emit>
int SlideGroups(const std::vector<double>& width, double needed, Emit emit) {
  const int n = static_cast<int>(width.size());
  int groups = 0;
  int i = 0;
  int j = -1;
  double total = 0;
  while (i < n) {
    while (total < needed && j + 1 < n) total += width[static_cast<std::size_t>(++j)];
    if (total < needed) break;
    emit(i, j);
    ++groups;
    if (width[static_cast<std::size_t>(j)] >= needed) {
      // A piece wide enough by itself completes the pending group; restart after it.
      if (i < j) {
        emit(j, j);
        ++groups;
      }
      i = j + 1;
      j = i - 1;
      total = 0;
      continue;
    }
    total -= width[static_cast<std::size_t>(i)];
    ++i;
  }
  return groups;
}

// The obstacles' parts inside the region (those that reach into it), and the cuts along `axis`
// at their sides.
template <int D>
std::vector<double> ClipToRegion(const BoxN<D>& region, const std::vector<BoxN<D>>& obstacles,
                                 int axis, std::vector<BoxN<D>>* clipped) {
  std::vector<double> sides;
  for (const BoxN<D>& o : obstacles) {
    const BoxN<D> c = o.Intersect(region);
    if (c.IsEmpty() || !c.OverlapsInterior(region)) continue;
    clipped->push_back(c);
    sides.push_back(c.lo[axis]);
    sides.push_back(c.hi[axis]);
  }
  return Cuts(region.lo[axis], region.hi[axis], sides);
}

}  // namespace

FindSpace2DResult FindSpaceStrips2D(const Box2& region, const std::vector<Box2>& obstacles,
                                    const Eigen::Vector2d& target) {
  FindSpace2DResult result;
  if (region.IsEmpty() || (region.Size().array() < target.array()).any()) return result;
  std::vector<Box2> obs;
  result.strip_edges = ClipToRegion(region, obstacles, 0, &obs);
  const std::size_t strips = result.strip_edges.size() - 1;
  std::vector<double> width(strips);
  std::vector<IntervalSet> occupied(strips);  // 1-bits of Fig 3.10
  for (std::size_t s = 0; s < strips; ++s) {
    const double x0 = result.strip_edges[s];
    const double x1 = result.strip_edges[s + 1];
    width[s] = x1 - x0;
    std::vector<Interval> ys;
    for (const Box2& o : obs) {
      if (o.lo.x() < x1 && o.hi.x() > x0) ys.push_back(o.Axis(1));
    }
    occupied[s] = IntervalSet(ys);
  }
  result.groups = SlideGroups(width, target.x(), [&](int i, int j) {
    IntervalSet merged;  // the inclusive OR of the group's strips
    for (int s = i; s <= j; ++s) merged = merged.Union(occupied[static_cast<std::size_t>(s)]);
    const IntervalSet free = merged.Complement(region.Axis(1)).AtLeast(target.y());
    for (const Interval& y : free.intervals()) {
      result.areas.push_back(Box2({result.strip_edges[static_cast<std::size_t>(i)], y.lo},
                                  {result.strip_edges[static_cast<std::size_t>(j) + 1], y.hi}));
    }
  });
  return result;
}

FindSpace3DResult FindSpaceStrips3D(const Box3& region, const std::vector<Box3>& obstacles,
                                    const Eigen::Vector3d& target) {
  FindSpace3DResult result;
  if (region.IsEmpty() || (region.Size().array() < target.array()).any()) return result;
  std::vector<Box3> obs;
  const std::vector<double> cuts = ClipToRegion(region, obstacles, 2, &obs);
  std::vector<double> height(cuts.size() - 1);
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) height[s] = cuts[s + 1] - cuts[s];
  const Box2 region2({region.lo.x(), region.lo.y()}, {region.hi.x(), region.hi.y()});
  result.slice_groups = SlideGroups(height, target.z(), [&](int i, int j) {
    const double z0 = cuts[static_cast<std::size_t>(i)];
    const double z1 = cuts[static_cast<std::size_t>(j) + 1];
    // Merge the slices: every obstacle meeting the group, projected on the bottom plane.
    std::vector<Box2> projected;
    for (const Box3& o : obs) {
      if (o.lo.z() < z1 && o.hi.z() > z0)
        projected.push_back(Box2({o.lo.x(), o.lo.y()}, {o.hi.x(), o.hi.y()}));
    }
    const FindSpace2DResult r2 = FindSpaceStrips2D(region2, projected, target.head<2>());
    for (const Box2& a : r2.areas) {
      result.areas.push_back(Box3({a.lo.x(), a.lo.y(), z0}, {a.hi.x(), a.hi.y(), z1}));
    }
  });
  return result;
}

template <int D>
BoxSetN<D> CenterRanges(const std::vector<BoxN<D>>& areas, const BoxN<D>& rel) {
  std::vector<BoxN<D>> out;
  for (const BoxN<D>& a : areas) {
    BoxN<D> c(a.lo - rel.lo, a.hi - rel.hi);
    if (!c.IsEmpty()) out.push_back(c);
  }
  return BoxSetN<D>::FromBoxes(out);
}

template <int D>
BoxSetN<D> FreeCenterPositions(const BoxN<D>& region, const std::vector<BoxN<D>>& obstacles,
                               const std::vector<BoxN<D>>& targets) {
  BoxN<D> inside = region;
  for (const BoxN<D>& t : targets)
    inside = inside.Intersect(BoxN<D>(region.lo - t.lo, region.hi - t.hi));
  if (inside.IsEmpty()) return {};
  std::vector<BoxN<D>> grown;
  for (const BoxN<D>& o : obstacles) {
    for (const BoxN<D>& t : targets) grown.push_back(BoxN<D>(o.lo - t.hi, o.hi - t.lo));
  }
  BoxSetN<D> free(inside);
  for (const BoxN<D>& g : grown) {
    free = free.SubtractOpen(g);
    if (free.IsEmpty()) break;
  }
  return free;
}

BoxSet3 CollisionFreeCenters(const BoxSet3& candidates, const std::vector<Box3>& obstacles,
                             const std::vector<Box3>& targets) {
  BoxSet3 free = candidates;
  for (const Box3& o : obstacles) {
    for (const Box3& t : targets) {
      free = free.SubtractOpen(Box3(o.lo - t.hi, o.hi - t.lo));
      if (free.IsEmpty()) return free;
    }
  }
  return free;
}

std::vector<RotatedPlacements> FindSpaceWithRotations(
    const Box3& region_F, const RigidTransform& X_WF,
    const std::vector<ConvexPolyhedron>& obstacles_W, const Eigen::Vector3d& target_size,
    std::vector<double> angles, const CoverOptions& cover) {
  const Eigen::Vector3d z_W = X_WF.rotation().col(2);
  if (angles.empty()) {
    for (int k = 0; k < 36; ++k) angles.push_back(k * kPi / 36);
    // The directions of the obstacles' edges in F's xy plane: a target lined up with an obstacle
    // meets it flat.
    for (const ConvexPolyhedron& o : obstacles_W) {
      for (const Eigen::Vector3d& e_W : o.EdgeDirections()) {
        const Eigen::Vector3d e = X_WF.rotation().transpose() * e_W;
        if (std::hypot(e.x(), e.y()) < 1e-9) continue;
        angles.push_back(std::remainder(std::atan2(e.y(), e.x()), kPi / 2));
      }
    }
  }
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               angles.end());
  const ConvexPolyhedron region_W = ConvexPolyhedron::FromBox(region_F, X_WF);
  const Box3 target_rel = Box3::Around(Eigen::Vector3d::Zero(), target_size / 2);
  std::vector<RotatedPlacements> out;
  for (double angle : angles) {
    RotatedPlacements r;
    r.angle = angle;
    // R: F turned about its z through the region's center.
    const Eigen::Vector3d c_W = X_WF * region_F.Center();
    r.X_WR = RigidTransform(RotationAbout(z_W, angle) * X_WF.rotation(), c_W);
    // The region's bounding box in R, with what lies outside the region turned into obstacles.
    const Box3 bounds_R = region_W.BoundingBoxIn(r.X_WR.inverse());
    std::vector<ConvexPolyhedron> blocked =
        ConvexPolyhedron::FromBox(bounds_R, r.X_WR).Subtract(region_W);
    blocked.insert(blocked.end(), obstacles_W.begin(), obstacles_W.end());
    std::vector<Box3> obstacles_R;
    for (const ConvexPolyhedron& o : blocked) {
      const BoxSet3 covered = OuterCover(o, r.X_WR, cover);
      obstacles_R.insert(obstacles_R.end(), covered.boxes().begin(), covered.boxes().end());
    }
    r.centers_R = FreeCenterPositions(bounds_R, obstacles_R, {target_rel});
    if (!r.centers_R.IsEmpty()) out.push_back(std::move(r));
  }
  return out;
}

template BoxSet2 CenterRanges(const std::vector<Box2>&, const Box2&);
template BoxSet3 CenterRanges(const std::vector<Box3>&, const Box3&);
template BoxSet2 FreeCenterPositions(const Box2&, const std::vector<Box2>&,
                                     const std::vector<Box2>&);
template BoxSet3 FreeCenterPositions(const Box3&, const std::vector<Box3>&,
                                     const std::vector<Box3>&);

}  // namespace lama::spatial
