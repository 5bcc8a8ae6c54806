// End-to-end, slow (about 25 s in the release build): issue #4's Done-when on the Bullet robot
// with default noise - the force-feedback example meets the goal in at least 19 of seeds 1..20,
// the position-only one fails in most of them.

#include "tests/e2e/rod_on_pin_study.h"

namespace lama::testing {
namespace {

TEST(RodOnPinStudyFullTest, TwentySeeds) {
  EXPECT_GE(GoalMetCount("rod_on_pin_force", 20), 19);
  EXPECT_LE(GoalMetCount("rod_on_pin_position", 20), 9);
}

}  // namespace
}  // namespace lama::testing
