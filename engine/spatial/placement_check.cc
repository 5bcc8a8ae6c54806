#include "engine/spatial/placement_check.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/intersection.h"
#include "engine/spatial/world.h"

namespace lama::spatial {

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
  }
}

Scenario LoadClearScenario(const std::string& path) {
  Scenario s = LoadScenario(path);
  CheckPlacementsClear(s.scene);
  return s;
}

}  // namespace lama::spatial
