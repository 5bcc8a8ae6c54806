#include "planner/pickplace/path.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/spatial/swept_volume.h"

namespace lama::pickplace {
namespace {

using spatial::Box3;
using Vec = Eigen::Vector3d;

struct Planner {
  const spatial::SpatialWorld& world;
  const spatial::SpatialObject& carried;  // at the start
  Vec start;
  const PathOptions& opt;
  spatial::IntersectionStats stats;
  std::vector<std::string> strategies, avoided;
  bool out_of_budget = false;

  spatial::SpatialObject At(const Vec& p) const {
    return carried.Moved(RigidTransform(Vec(p - start)));
  }

  bool InTravel(const Vec& p) const {
    if (!opt.robot) return true;
    const Axis axes[3] = {Axis::kX, Axis::kY, Axis::kZ};
    for (int k = 0; k < 3; ++k) {
      const AxisSpec& s = opt.robot->axis(axes[k]);
      if (s.present && (p[k] < s.min - 1e-9 || p[k] > s.max + 1e-9)) return false;
    }
    return true;
  }

  // The segment's colliding objects (empty: free).
  std::vector<int> Blocking(const Vec& p, const Vec& q) {
    std::vector<int> met;
    if (stats.queries >= opt.max_queries) {
      out_of_budget = true;
      met.push_back(-1);
      return met;
    }
    SweepCollides(world, At(p), q - p, opt.intersect, &stats, &met);
    return met;
  }

  Box3 BoundsOf(const std::vector<int>& objects) const {
    Box3 b;
    for (int o : objects)
      if (o >= 0) b = b.Hull(world.object(o).Bounds());
    return b;
  }

  void Note(const std::vector<int>& objects) {
    for (int o : objects) {
      if (o < 0) continue;
      const std::string& n = world.object(o).name;
      if (std::find(avoided.begin(), avoided.end(), n) == avoided.end()) avoided.push_back(n);
    }
  }

  void Used(const std::string& s) {
    if (std::find(strategies.begin(), strategies.end(), s) == strategies.end())
      strategies.push_back(s);
  }

  // Plans p -> q through the via points `via` (appended, q included); false when it cannot.
  bool Plan(const Vec& p, const Vec& q, int depth, std::vector<Vec>* via) {
    if (!InTravel(p) || !InTravel(q)) return false;
    if ((q - p).norm() < 1e-12) return true;
    const std::vector<int> met = Blocking(p, q);
    if (met.empty()) {
      via->push_back(q);
      return true;
    }
    if (out_of_budget || depth >= opt.max_depth) return false;
    const Box3 obstacle = BoundsOf(met);
    // The carried object's extent relative to the hand's origin.
    const Box3 self = At(p).Bounds().Shifted(-p);
    const Box3 sweep = self.Shifted(p).Hull(self.Shifted(q));
    std::vector<std::pair<std::string, std::vector<Vec>>> tries;
    // Rise above (IV.7.2): both via points high enough for the object's bottom to clear.
    const double h = obstacle.hi.z() + opt.clearance - self.lo.z();
    if (h > std::max(p.z(), q.z()) + 1e-9) {
      tries.push_back({"rise-above", {Vec(p.x(), p.y(), h), Vec(q.x(), q.y(), h), q}});
    }
    // Retreat along the insertion axis (first segment only), far enough to leave the obstacles'
    // extent along it.
    if (opt.retreat_W && (p - start).norm() < 1e-12) {
      const Vec a = opt.retreat_W->normalized();
      double obs_hi = -1e18, self_lo = 1e18;
      for (const Vec& c : spatial::Corners(obstacle)) obs_hi = std::max(obs_hi, c.dot(a));
      for (const Vec& c : spatial::Corners(self.Shifted(p))) self_lo = std::min(self_lo, c.dot(a));
      const double k = obs_hi - self_lo + opt.clearance;
      if (k > 0) tries.push_back({"retreat", {Vec(p + k * a), q}});
    }
    // Lateral detours around the obstacles' cuboid, the shortest first.
    std::vector<std::pair<double, Vec>> shifts;
    for (int k = 0; k < 2; ++k) {
      const double plus = obstacle.hi[k] + opt.clearance - sweep.lo[k];
      const double minus = obstacle.lo[k] - opt.clearance - sweep.hi[k];
      shifts.push_back({std::abs(plus), Vec::Unit(k) * plus});
      shifts.push_back({std::abs(minus), Vec::Unit(k) * minus});
    }
    std::sort(shifts.begin(), shifts.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [len, s] : shifts) {
      if (len > 1e-9) tries.push_back({"lateral-detour", {Vec(p + s), Vec(q + s), q}});
    }
    for (const auto& [name, points] : tries) {
      std::vector<Vec> sub;
      Vec from = p;
      bool ok = true;
      for (const Vec& v : points) {
        if (!Plan(from, v, depth + 1, &sub)) {
          ok = false;
          break;
        }
        from = v;
      }
      if (out_of_budget) return false;
      if (ok) {
        Used(name);
        Note(met);
        via->insert(via->end(), sub.begin(), sub.end());
        return true;
      }
    }
    return false;
  }

  // The segment's clearance: the largest growth of the world (to the cap) it does not meet.
  PathSegment Measure(const Vec& p, const Vec& q) {
    PathSegment seg{p, q, 0.0, {}};
    spatial::IntersectOptions o = opt.intersect;
    auto met_at = [&](double inflate) {
      o.inflate = inflate;
      std::vector<int> met;
      SweepCollides(world, At(p), q - p, o, &stats, &met);
      return met;
    };
    if (met_at(opt.clearance_cap).empty()) {
      seg.clearance = opt.clearance_cap;
      return seg;
    }
    double lo = 0.0, hi = opt.clearance_cap;
    while (hi - lo > 1e-4) {
      const double mid = 0.5 * (lo + hi);
      (met_at(mid).empty() ? lo : hi) = mid;
    }
    seg.clearance = lo;
    const std::vector<int> met = met_at(hi);
    if (!met.empty()) seg.nearest = world.object(met.front()).name;
    return seg;
  }
};

// Drops via points that lie on the straight line between their neighbours.
std::vector<Vec> Simplify(std::vector<Vec> v) {
  std::vector<Vec> out;
  for (const Vec& p : v) {
    if (!out.empty() && (p - out.back()).norm() < 1e-12) continue;
    if (out.size() >= 2) {
      const Vec a = out[out.size() - 1] - out[out.size() - 2], b = p - out.back();
      if (a.cross(b).norm() < 1e-12 * std::max(1.0, a.norm() * b.norm()) && a.dot(b) > 0)
        out.pop_back();
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::string_view ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kOk:
      return "ok";
    case PathStatus::kNoPath:
      return "no-path";
    case PathStatus::kStartInCollision:
      return "start-in-collision";
    case PathStatus::kGoalInCollision:
      return "goal-in-collision";
    case PathStatus::kUnsupported:
      return "unsupported";
  }
  return "?";
}

bool SweepCollides(const spatial::SpatialWorld& world, const spatial::SpatialObject& object_W,
                   const Eigen::Vector3d& d_W, const spatial::IntersectOptions& options,
                   spatial::IntersectionStats* stats, std::vector<int>* objects_met) {
  const spatial::SpatialObject swept =
      d_W.norm() > 1e-12 ? spatial::SweepTranslation(object_W, d_W) : object_W;
  spatial::IntersectOptions o = options;
  o.stop_at_first = objects_met == nullptr;
  const spatial::IntersectionReport rep = spatial::Intersect(world, swept, {}, o);
  if (stats) *stats += rep.stats;
  if (objects_met) {
    for (const spatial::IntersectionVolume& v : rep.volumes) {
      if (std::find(objects_met->begin(), objects_met->end(), v.world.object) == objects_met->end())
        objects_met->push_back(v.world.object);
    }
  }
  return !rep.empty();
}

PathResult PlanPath(const spatial::SpatialWorld& world, const spatial::SpatialObject& carried_W,
                    const RigidTransform& X_WH_from, const RigidTransform& X_WH_to,
                    const PathOptions& options) {
  PathResult result;
  if (!X_WH_from.rotation().isApprox(X_WH_to.rotation(), 1e-9)) {
    result.status = PathStatus::kUnsupported;
    result.message = "the hand's orientation differs at the two ends: turn it before or after";
    return result;
  }
  const Vec p = X_WH_from.translation(), q = X_WH_to.translation();
  Planner planner{world, carried_W, p, options, {}, {}, {}, false};
  auto object_names = [&](const std::vector<int>& objs) {
    std::string s;
    for (int o : objs) s += (s.empty() ? "" : ", ") + world.object(o).name;
    return s;
  };
  std::vector<int> met;
  SweepCollides(world, carried_W, Vec::Zero(), options.intersect, &planner.stats, &met);
  if (!met.empty()) {
    result.status = PathStatus::kStartInCollision;
    result.message =
        "at the start the hand and its load already share volume with " + object_names(met);
    result.stats = planner.stats;
    return result;
  }
  SweepCollides(world, planner.At(q), Vec::Zero(), options.intersect, &planner.stats, &met);
  if (!met.empty()) {
    result.status = PathStatus::kGoalInCollision;
    result.message =
        "at the goal the hand and its load would share volume with " + object_names(met);
    result.stats = planner.stats;
    return result;
  }
  std::vector<Vec> via{p};
  if (!planner.Plan(p, q, 0, &via)) {
    result.status = PathStatus::kNoPath;
    result.message =
        planner.out_of_budget
            ? fmt::format("no collision-free path found within {} intersection operations",
                          options.max_queries)
            : fmt::format(
                  "no collision-free path: rising above, {}lateral detours fail within "
                  "{} levels or the axis travel",
                  options.retreat_W ? "retreating along the insertion axis, " : "",
                  options.max_depth);
    result.stats = planner.stats;
    return result;
  }
  result.via_W = Simplify(via);
  if (planner.strategies.empty()) planner.strategies.push_back("direct");
  result.strategies = planner.strategies;
  result.avoided = planner.avoided;
  result.clearance = options.clearance_cap;
  for (std::size_t i = 0; i + 1 < result.via_W.size(); ++i) {
    result.segments.push_back(planner.Measure(result.via_W[i], result.via_W[i + 1]));
    result.clearance = std::min(result.clearance, result.segments.back().clearance);
  }
  result.status = PathStatus::kOk;
  result.stats = planner.stats;
  return result;
}

}  // namespace lama::pickplace
