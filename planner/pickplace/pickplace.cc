#include "planner/pickplace/pickplace.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lama::pickplace {
namespace {

using spatial::Box2;

spatial::SpatialWorld WorldWithPart(const GraspWorld& w, const RigidTransform& X_WP, int* index) {
  spatial::SpatialWorld out =
      w.world.With(spatial::PartObject(w.scene->part(w.part), X_WP, w.part));
  *index = out.FindPart(w.part);
  return out;
}

void AddBlockers(const std::vector<Blocker>& from, std::vector<Blocker>* to) {
  for (const Blocker& b : from) {
    auto same = [&](const Blocker& o) {
      return o.object == b.object && o.solid == b.solid && o.hand_piece == b.hand_piece;
    };
    auto it = std::find_if(to->begin(), to->end(), same);
    if (it == to->end()) {
      to->push_back(b);
    } else {
      it->removed = it->removed.Hull(b.removed);
    }
  }
}

}  // namespace

GraspWorld MakeGraspWorld(const SceneModel& scene, const RobotModel& robot,
                          const spatial::ScenePoses& poses, int part) {
  GraspWorld w;
  w.scene = &scene;
  w.robot = &robot;
  w.part = part;
  spatial::WorldOptions options;
  options.exclude_parts = {part};
  w.world = spatial::BuildSceneWorld(scene, poses, options);
  return w;
}

std::vector<PrunedGset> GraspSets(const GraspWorld& w, const RigidTransform& X_WP,
                                  const Eigen::Vector3d& d_W, const PruneOptions& options) {
  PruneContext ctx;
  const spatial::SpatialWorld world = WorldWithPart(w, X_WP, &ctx.part_object);
  ctx.world = &world;
  ctx.robot = w.robot;
  ctx.options = options;
  const Part& part = w.scene->part(w.part);
  std::vector<PrunedGset> out;
  for (int c = 0; c < static_cast<int>(part.components.size()); ++c) {
    for (const Gset& g : GsetsOfComponent(part, c, X_WP, w.robot->hand.finger_size.z()))
      out.push_back(Prune(g, X_WP, ctx, d_W));
  }
  return out;
}

std::vector<PrunedGset> IntersectGraspRanges(
    const std::vector<std::vector<PrunedGset>>& per_situation) {
  if (per_situation.empty()) return {};
  std::vector<PrunedGset> out = per_situation.front();
  for (std::size_t k = 1; k < per_situation.size(); ++k) {
    for (PrunedGset& g : out) {
      auto it = std::find_if(per_situation[k].begin(), per_situation[k].end(),
                             [&](const PrunedGset& o) { return o.gset.SameSurface(g.gset); });
      if (it == per_situation[k].end()) {
        g.accessible = false;
        g.reason = fmt::format("the surface does not exist in situation {}", k + 1);
        g.legal = spatial::BoxSet2();
        continue;
      }
      if (!it->accessible && g.accessible) {
        g.accessible = false;
        g.reason = fmt::format("situation {}: {}", k + 1, it->reason);
      }
      g.legal = g.accessible ? g.legal.Intersect(it->legal) : spatial::BoxSet2();
      AddBlockers(it->blocked_by, &g.blocked_by);
      g.stats += it->stats;
    }
  }
  return out;
}

std::vector<PrunedGset> GraspRangesOver(const GraspWorld& w, const std::vector<PartMotion>& over,
                                        const PruneOptions& options) {
  std::vector<std::vector<PrunedGset>> per;
  for (const PartMotion& m : over) per.push_back(GraspSets(w, m.X_WP, m.d_W, options));
  return IntersectGraspRanges(per);
}

std::optional<GraspChoice> ChooseGrasp(const std::vector<PrunedGset>& gsets, const GraspWorld& w,
                                       const RigidTransform& X_WP) {
  const Eigen::Vector3d cg_W = X_WP * w.scene->PartMass(w.part).com_P;
  std::optional<GraspChoice> best;
  auto better = [](const GraspChoice& a, const GraspChoice& b) {
    const int ra = PreferenceRank(a.gset.gset.kind), rb = PreferenceRank(b.gset.gset.kind);
    if (ra != rb) return ra < rb;
    if (std::abs(a.box_area - b.box_area) > 1e-9) return a.box_area > b.box_area;
    if (std::abs(a.area - b.area) > 1e-9) return a.area > b.area;
    return a.distance_to_cg < b.distance_to_cg - 1e-12;
  };
  for (std::size_t i = 0; i < gsets.size(); ++i) {
    const PrunedGset& g = gsets[i];
    if (!g.accessible || g.LegalArea() <= 1e-12) continue;
    // The largest legal box, shrunk by a quarter of its size on each side.
    Box2 big;
    for (const Box2& b : g.legal.boxes())
      if (b.Volume() > big.Volume()) big = b;
    const Box2 inner = big.Dilated(Eigen::Vector2d(-big.Size() / 4));
    const RigidTransform X_WL = X_WP * g.gset.X_PL;
    const Eigen::Vector3d cg_L = X_WL.inverse() * cg_W;
    Eigen::Vector2d u = inner.Center();
    if (IsLinear(g.gset.kind)) {
      u = cg_L.head<2>().cwiseMax(inner.lo).cwiseMin(inner.hi);
    } else if (g.gset.kind == GsetKind::kPgset1) {
      u.y() = std::clamp(cg_L.z(), inner.lo.y(), inner.hi.y());
    }
    GraspChoice c;
    c.index = static_cast<int>(i);
    c.gset = g;
    c.u = u;
    c.X_WH = HandPose(g.gset, X_WP, u);
    c.X_PH = X_WP.inverse() * c.X_WH;
    c.opening = Opening(g.gset);
    c.area = g.LegalArea();
    c.box_area = big.Volume();
    c.distance_to_cg = (c.X_WH.translation() - cg_W).norm();
    if (!best || better(c, *best)) best = c;
  }
  if (best) {
    best->why = fmt::format(
        "{} on {} ({}): preference rank {} (LGSET > PGSET[2] > PGSET[1] > PGSET[3]), legal area "
        "{:.4g}{}, grasp point {:.4g} in from the center of gravity",
        ToString(best->gset.gset.kind), best->gset.gset.component_name, best->gset.gset.side,
        PreferenceRank(best->gset.gset.kind), best->area,
        best->box_area < best->area - 1e-9
            ? fmt::format(" (its largest box {:.4g})", best->box_area)
            : std::string(),
        best->distance_to_cg);
  }
  return best;
}

spatial::SpatialObject Carried(const GraspWorld& w, const GraspChoice& c,
                               const RigidTransform& X_WH) {
  const spatial::SpatialObject hand = spatial::HandObject(w.robot->hand, X_WH, c.opening);
  const spatial::SpatialObject part =
      spatial::PartObject(w.scene->part(w.part), X_WH * c.X_PH.inverse(), w.part);
  return spatial::MergeObjects("HAND+" + w.scene->part(w.part).name, hand, part);
}

}  // namespace lama::pickplace
