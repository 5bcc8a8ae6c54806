// End-to-end, always run: seeds 1..3 of issue #4's study (the full 20 seeds are
// rod_on_pin_study_full_test, labelled slow). Force feedback makes the 0.0005 in fit in each;
// position alone, with 0.005 in accuracy, in none.

#include "tests/e2e/rod_on_pin_study.h"

namespace lama::testing {
namespace {

TEST(RodOnPinStudyTest, ForceFeedbackFitsWherePositionAloneFails) {
  EXPECT_EQ(GoalMetCount("rod_on_pin_force", 3), 3);
  EXPECT_EQ(GoalMetCount("rod_on_pin_position", 3), 0);
}

}  // namespace
}  // namespace lama::testing
