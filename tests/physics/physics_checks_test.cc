// The calibration experiments of `lama physics-check` (issue #3's "Done when"), one test each.

#include "robots/physics_checks.h"

#include <gtest/gtest.h>

#include "tests/physics/scenarios.h"

namespace lama {
namespace {

using testing::RodOnPin;

double Figure(const CheckResult& r, const std::string& name) {
  for (const CheckFigure& f : r.figures) {
    if (f.name == name) return f.value;
  }
  ADD_FAILURE() << r.name << " has no figure " << name;
  return 0.0;
}

TEST(PhysicsCheckTest, TightFitGoesFullyOn) {
  const CheckResult r = CheckTightFit(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
  EXPECT_LE(Figure(r, "depth_error_in"), 0.002);
  EXPECT_NEAR(Figure(r, "clearance_in"), 0.0005, 1e-12);
}

TEST(PhysicsCheckTest, OffsetPegLandsOnTheRim) {
  const CheckResult r = CheckRimLanding(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
  EXPECT_NEAR(Figure(r, "offset_in"), 3 * 0.0005, 1e-12);
  EXPECT_LE(Figure(r, "inside_in"), 0.0005);
}

TEST(PhysicsCheckTest, AChamferLeadsTheOffsetPegIntoTheHole) {
  // The same landing, 3 clearances off, with the pin's ends chamfered 0.01 in x 45 deg: its tip,
  // 0.0705 in in radius, lands inside the hole's mouth and the chamfer slides the pin in under
  // the inserting force, where the sharp pin above stays on the rim.
  Scenario chamfered = RodOnPin();
  Part& pin =
      chamfered.scene.parts[static_cast<std::size_t>(chamfered.scene.FindPart("PISTON-PIN"))];
  pin.components[0].primitive.chamfer = 0.01;
  const CheckResult r = CheckRimLanding(chamfered, {});
  EXPECT_FALSE(r.pass) << r.summary;  // the check expects the rim
  EXPECT_GT(Figure(r, "inside_in"), 0.005);
}

TEST(PhysicsCheckTest, GuardedMoveStopsOnTheTable) {
  const CheckResult r = CheckTableTouch(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
}

TEST(PhysicsCheckTest, OverforceEndsByTimeWithoutPassingThroughTheTable) {
  const CheckResult r = CheckOverforce(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
}

TEST(PhysicsCheckTest, WristReadsTheCommandedForce) {
  const CheckResult r = CheckForceReading(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
}

TEST(PhysicsCheckTest, NoiseMatchesTheSensorModel) {
  const CheckResult r = CheckNoise(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
  EXPECT_EQ(Figure(r, "samples"), 1000);
}

TEST(PhysicsCheckTest, HeldPartSlipsBeyondWhatTheGripHolds) {
  const CheckResult r = CheckSlip(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
  // The observed peak force is the predicted slip load, within the model's approximations.
  EXPECT_NEAR(Figure(r, "peak_yforce_n"), Figure(r, "predicted_slip_force_n"),
              0.25 * Figure(r, "predicted_slip_force_n"));
}

TEST(PhysicsCheckTest, SameSeedIsBitIdenticalAnotherDiffers) {
  const CheckResult r = CheckDeterminism(RodOnPin(), {});
  EXPECT_TRUE(r.pass) << r.summary;
}

TEST(PhysicsCheckTest, RealtimeWorkloadRunsEveryPhase) {
  const RealtimeMeasure m = MeasureRealtime(RodOnPin(), {});
  ASSERT_EQ(m.phases.size(), 7u);
  for (const RealtimePhase& p : m.phases) {
    EXPECT_GT(p.sim_s, 0.0) << p.name;
    EXPECT_GT(p.steps, 0) << p.name;
  }
  EXPECT_GT(m.realtime_factor(), 0.0);
}

}  // namespace
}  // namespace lama
