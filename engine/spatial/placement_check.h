#pragma once
// The scene's start must be a world: every placed part clear of the others, the table, the vise
// and the fixtures, and above the table (thesis III.3: objects are solids that do not share
// volume). The scene loader checks each file's syntax and each part alone; this checks the parts
// together at their nominal poses, with the spatial modeller (holes included, so a pin in a hole
// of 0.0005 in clearance is clear).

#include <string>

#include "engine/model/scenario.h"
#include "engine/model/scene_model.h"

namespace lama::spatial {

// More shared material than this (in^3) is an overlap: a 0.001 in deep overlap over
// 0.03 x 0.03 in. Parts touching (resting on the table, in the jaws) share none.
inline constexpr double kOverlapVolume = 1e-6;
// A part placed in the table's frame must rest on something: lowered this much (in), it meets the
// table, a fixture, the vise or another part. (Dropped from this high, a part lands where it was
// placed, to within its placement uncertainty.)
inline constexpr double kRestTolerance = 0.01;

// Throws InputError at the placement of the first part that overlaps something (naming it and
// the shared volume), starts below the table's top or off it, or (placed in the table's frame)
// starts in the air, more than kRestTolerance above anything it could rest on.
void CheckPlacementsClear(const SceneModel& scene);

// LoadScenario (engine/model/loader.h), and the check above on its scene: what the commands that
// plan, compile or run a scenario read it with.
Scenario LoadClearScenario(const std::string& path);

}  // namespace lama::spatial
