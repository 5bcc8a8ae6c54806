#include "engine/spatial/placement_check.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/intersection.h"
#include "engine/spatial/world.h"

namespace lama::spatial {
namespace {

// Whether `part`, lowered by `drop` (in), shares more than kOverlapVolume with the rest of the
// world: what it would rest on, were it let go there.
bool MeetsSomethingLowered(const SpatialWorld& world, int object, double drop) {
  IntersectOptions options;
  options.ignore_objects = {object};
  const SpatialObject lowered =
      world.object(object).Moved(RigidTransform(Eigen::Vector3d(0, 0, -drop)));
  for (const IntersectionVolume& v : Intersect(world, lowered, {}, options).volumes) {
    if (v.volume > kOverlapVolume) return true;
  }
  return false;
}

// How far (in) `object` falls before it meets something: bisection between `drop` (too little)
// and the height of its lowest point over the table's top (enough: it would be in the table).
double FallHeight(const SpatialWorld& world, int object, double drop) {
  double lo = drop;
  double hi = world.object(object).Bounds().lo.z() + drop;
  for (int i = 0; i < 30 && hi - lo > 1e-5; ++i) {
    const double mid = (lo + hi) / 2;
    (MeetsSomethingLowered(world, object, mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

void CheckPlacementsClear(const SceneModel& scene) {
  const ScenePoses poses = NominalScenePoses(scene);
  const SpatialWorld world = BuildSceneWorld(scene, poses);
  const Table& table = scene.table;
  for (const Placement& pl : scene.placements) {
    const int object = world.FindPart(pl.part);
    if (object < 0) continue;
    const std::string& name = scene.part(pl.part).name;
    const std::string off =
        table.WhereOff(name, poses.X_WP[static_cast<std::size_t>(pl.part)].translation());
    if (!off.empty()) throw InputError(pl.loc, off);
    IntersectOptions options;
    options.ignore_objects = {object};
    const IntersectionReport report = Intersect(world, world.object(object), {}, options);
    for (const IntersectionVolume& v : report.volumes) {
      if (v.volume <= kOverlapVolume) continue;
      // A part placed in the jaws with them set narrower than it is.
      const std::string hint =
          pl.frame == PlacementFrame::kVise && v.world_label.rfind("VISE-JAW", 0) == 0 && scene.vise
              ? fmt::format(" (the vise starts {:.4g} in open: open it to the part's width)",
                            scene.vise->opening)
              : "";
      throw InputError(pl.loc,
                       fmt::format("{} starts inside {}: {} shares {:.3g} in^3 with it{}; parts "
                                   "must start clear of each other, the table, the vise and the "
                                   "fixtures",
                                   name, v.world_label, v.query_label, v.volume, hint));
    }
    // Held by the vise's jaws or the fingers, a part needs nothing under it; else it must rest on
    // something (the table, a fixture, the vise, another part): the physics would drop it.
    if (pl.frame != PlacementFrame::kTable) continue;
    if (!MeetsSomethingLowered(world, object, kRestTolerance)) {
      throw InputError(
          pl.loc,
          fmt::format("{} starts in the air: it falls {:.3g} in before it meets anything; rest "
                      "it on the table, a fixture or another part (to within {:g} in), or hold "
                      "it in the vise or the hand",
                      name, FallHeight(world, object, kRestTolerance), kRestTolerance));
    }
  }
}

Scenario LoadClearScenario(const std::string& path) {
  Scenario s = LoadScenario(path);
  CheckPlacementsClear(s.scene);
  return s;
}

}  // namespace lama::spatial
