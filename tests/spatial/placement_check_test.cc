#include "engine/spatial/placement_check.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>
#include <utility>

#include "engine/common/error.h"
#include "engine/model/loader.h"

namespace lama::spatial {
namespace {

// Two unit cubes: A at `a_z` (its centre) over (0, 0), B at `b_z` over (0, 3) or, when `stacked`,
// over A.
SceneModel Cubes(double a_z, double b_z, bool stacked) {
  const std::string text = fmt::format(
      "materials: {{m: {{density: 1}}}}\n"
      "workcell: {{table: {{size: [12, 12, 1], material: m}}}}\n"
      "parts:\n"
      "  - {{name: A, material: m, components: [{{name: BOX, type: cuboid, size: [1, 1, 1]}}]}}\n"
      "  - {{name: B, material: m, components: [{{name: BOX, type: cuboid, size: [1, 1, 1]}}]}}\n"
      "placements:\n"
      "  - {{part: A, pose: {{position: [0, 0, {}]}}}}\n"
      "  - {{part: B, pose: {{position: [0, {}, {}]}}}}\n",
      a_z, stacked ? 0.0 : 3.0, b_z);
  return LoadSceneText(text, "cubes.yaml");
}

// The message of the InputError that CheckPlacementsClear throws (empty when it passes) and
// its line.
std::pair<std::string, int> Refusal(const SceneModel& scene) {
  try {
    CheckPlacementsClear(scene);
  } catch (const InputError& e) {
    return {e.message(), e.where().line};
  }
  return {"", 0};
}

TEST(PlacementCheckTest, APartRestingOnTheTableOrOnAnotherPartStandsWithinTheTolerance) {
  EXPECT_EQ(Refusal(Cubes(0.5, 0.5, false)).first, "");
  // Placed a little high (less than kRestTolerance), it lands where it is.
  EXPECT_EQ(Refusal(Cubes(0.5 + 0.9 * kRestTolerance, 0.5, false)).first, "");
  EXPECT_EQ(Refusal(Cubes(0.5, 1.5, true)).first, "");  // B on A
}

TEST(PlacementCheckTest, APartInTheAirIsRefusedWithTheHeightItWouldFall) {
  // A 0.3 in up over the table; then B 0.2 in over A (A resting): each falls onto what is under.
  const auto [air, air_line] = Refusal(Cubes(0.8, 0.5, false));
  EXPECT_NE(air.find("A starts in the air: it falls 0.3 in"), std::string::npos) << air;
  EXPECT_EQ(air_line, 7);
  const auto [stack, stack_line] = Refusal(Cubes(0.5, 1.7, true));
  EXPECT_NE(stack.find("B starts in the air: it falls 0.2 in"), std::string::npos) << stack;
  EXPECT_EQ(stack_line, 8);
  // Just beyond the tolerance is refused too.
  EXPECT_NE(Refusal(Cubes(0.5 + 1.5 * kRestTolerance, 0.5, false)).first, "");
}

}  // namespace
}  // namespace lama::spatial
