// The simulated Little Robot behind the Robot interface: what the controller sees, motions and
// their terminations, request errors, grasping and releasing, the vise, faults, ground truth.

#include "robots/simulated_little_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "tests/physics/scenarios.h"

namespace lama {
namespace {

using testing::PistonStart;
using testing::RodOnPin;

SimulationOptions NoNoise() {
  SimulationOptions o;
  o.noise = false;
  return o;
}

std::size_t I(Axis a) { return static_cast<std::size_t>(a); }

MotionRequest To(Axis axis, double target) {
  MotionRequest m;
  m.goals.push_back({axis, target});
  return m;
}

ForceCondition ForceTest(ForceChannel c, ForceCondition::Op op, double threshold) {
  ForceCondition f;
  f.channel = c;
  f.op = op;
  f.threshold = threshold;
  return f;
}

TEST(SimulatedRobotTest, StartsHoldingTheRodWithThePinInTheVise) {
  auto r = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  const SceneModel& s = r->scene();
  EXPECT_EQ(r->Grip().part, s.FindPart("PISTON-ROD"));
  EXPECT_NEAR(r->Grip().width_in, 0.114, 1e-12);
  EXPECT_EQ(r->ClampedPart(), s.FindPart("PISTON-PIN"));
  const AxisValues a = r->ReadAxes();
  EXPECT_DOUBLE_EQ(a[I(Axis::kX)], 2.48);
  EXPECT_DOUBLE_EQ(a[I(Axis::kZ)], 1.844);
  EXPECT_DOUBLE_EQ(a[I(Axis::kG)], 0.114);
  EXPECT_DOUBLE_EQ(a[I(Axis::kVG)], 0.161);
  EXPECT_EQ(a[I(Axis::kRX)], 0.0);  // absent axes read 0
  EXPECT_EQ(r->TimeSeconds(), 0.0);
  EXPECT_EQ(r->ground_truth(), r.get());
}

TEST(SimulatedRobotTest, ErrorsAreHiddenAndWithinTheAccuracy) {
  SimulationOptions o;
  o.seed = 5;
  auto r = MakeSimulatedLittleRobot(RodOnPin(), o);
  const AxisValues e = r->positioning_errors();
  const AxisValues read = r->ReadAxes();
  const AxisValues truth = r->TrueAxes();
  bool any = false;
  for (Axis a : {Axis::kX, Axis::kY, Axis::kZ, Axis::kRZ, Axis::kVRY}) {
    const AxisSpec& spec = r->model().axis(a);
    EXPECT_LE(std::abs(e[I(a)]), spec.accuracy) << ToString(a);
    any = any || e[I(a)] != 0.0;
    // The controller reads where it was told to be; the arm is off by the hidden error.
    EXPECT_NEAR(truth[I(a)] - read[I(a)], e[I(a)], spec.resolution / 2 + 1e-9) << ToString(a);
    EXPECT_NEAR(read[I(a)] / spec.resolution, std::round(read[I(a)] / spec.resolution), 1e-6);
  }
  EXPECT_TRUE(any);
  // Another seed, other errors; no noise, none.
  o.seed = 6;
  EXPECT_NE(MakeSimulatedLittleRobot(RodOnPin(), o)->positioning_errors()[I(Axis::kX)],
            e[I(Axis::kX)]);
  EXPECT_EQ(MakeSimulatedLittleRobot(RodOnPin(), NoNoise())->positioning_errors()[I(Axis::kX)],
            0.0);
}

TEST(SimulatedRobotTest, PlacementsAreSampledWithinTheirRanges) {
  const SceneModel& s = PistonStart().scene;
  SimulationOptions o;
  for (std::uint64_t seed : {1, 2, 3}) {
    o.seed = seed;
    auto r = MakeSimulatedLittleRobot(PistonStart(), o);
    const std::vector<RigidTransform> poses = r->PartPoses();
    for (const Placement& pl : s.placements) {
      const RigidTransform& X = poses[static_cast<std::size_t>(pl.part)];
      const Eigen::Vector3d d = X.translation() - pl.X_FP.translation();
      // Resting parts may have settled a little since they were placed.
      EXPECT_LE(d.head<2>().norm(), pl.uncertainty.position_radius + 1e-3);
      const double turn = std::acos(
          std::clamp(((pl.X_FP.rotation().transpose() * X.rotation()).trace() - 1) / 2, -1.0, 1.0));
      EXPECT_LE(turn, pl.uncertainty.angle + 1e-3);
    }
  }
}

TEST(SimulatedRobotTest, RequestsItCannotStartAreInputErrors) {
  auto r = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  EXPECT_THROW(r->Move(To(Axis::kRX, 0.1)), InputError);  // no such axis
  EXPECT_THROW(r->Move(To(Axis::kZ, 4.5)), InputError);   // beyond the travel [0, 4]
  EXPECT_THROW(r->Move(To(Axis::kX, std::nan(""))), InputError);
  MotionRequest twice = To(Axis::kX, 2.4);
  twice.goals.push_back({Axis::kX, 2.3});
  EXPECT_THROW(r->Move(twice), InputError);
  MotionRequest servo_g;
  servo_g.servos.push_back({Axis::kG, 1.0});  // the fingers have no force channel
  EXPECT_THROW(r->Move(servo_g), InputError);
  MotionRequest both = To(Axis::kY, 0.1);
  both.servos.push_back({Axis::kY, 0.0});
  EXPECT_THROW(r->Move(both), InputError);
  try {
    MotionRequest m = To(Axis::kRX, 0.1);
    m.source = SourceLocation{"prog.llama", 3, 7};
    r->Move(m);
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(std::string(e.what()).find("RX"), std::string::npos);
  }
  EXPECT_EQ(r->TimeSeconds(), 0.0);  // nothing moved
}

TEST(SimulatedRobotTest, FreeMotionEndsByPositionAtTheQuantizedTarget) {
  auto r = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  EXPECT_EQ(r->Move(MotionRequest{}).termination, Termination::kPosition);
  EXPECT_EQ(r->TimeSeconds(), 0.0);
  const MotionResult res = r->Move(To(Axis::kZ, 2.0004));  // commands are quantized to 0.001
  EXPECT_EQ(res.termination, Termination::kPosition);
  EXPECT_DOUBLE_EQ(res.end[I(Axis::kZ)], 2.0);
  EXPECT_NEAR(r->TrueAxes()[I(Axis::kZ)], 2.0, 1e-4);
  EXPECT_DOUBLE_EQ(res.start[I(Axis::kZ)], 1.844);
  // 0.156 in at 1 in/s and 5 in/s^2: a triangle of 2 sqrt(0.156 / 5) s, plus settling.
  EXPECT_NEAR(res.end_time_s - res.start_time_s, 2 * std::sqrt(0.156 / 5), 0.02);
  // The rod came along.
  EXPECT_EQ(r->Grip().part, r->scene().FindPart("PISTON-ROD"));
  EXPECT_LT(r->Grip().slip_in, 1e-6);
}

TEST(SimulatedRobotTest, AStopConditionAlreadyTrueEndsAtOnce) {
  auto r = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  MotionRequest m = To(Axis::kZ, 2.5);
  m.stop_when = ForceTest(ForceChannel::kZ, ForceCondition::Op::kLess, 1.0);  // |z| is ~0.02 N
  const MotionResult res =
      m.stop_when->Evaluate(r->ReadForces(), 0.05) ? r->Move(m) : MotionResult{};
  EXPECT_EQ(res.termination, Termination::kForce);
  EXPECT_EQ(res.end_time_s, res.start_time_s);
}

TEST(SimulatedRobotTest, GuardedMoveOntoTheTableReportsTheContact) {
  Scenario s = RodOnPin();
  s.scene.hand.position_T = Eigen::Vector3d(-1, 1, 1.2);
  auto r = MakeSimulatedLittleRobot(s, NoNoise());
  MotionRequest m = To(Axis::kZ, 0.5);
  m.stop_when = ForceTest(ForceChannel::kZ, ForceCondition::Op::kLess, -0.5);
  const MotionResult res = r->Move(m);
  EXPECT_EQ(res.termination, Termination::kForce);
  EXPECT_LT(res.forces.z, -0.5);
  bool table = false;
  for (const ObservedContact& c : r->LastMotionContacts()) {
    if (c.b == "TABLE/TOP" && c.a.rfind("PISTON-ROD/PIN-END-CYL/", 0) == 0) {
      table = true;
      EXPECT_GT(c.max_force_n, 0.5);
      EXPECT_NEAR(c.axes_at_first[I(Axis::kZ)], 0.978, 2e-3);
    }
  }
  EXPECT_TRUE(table);
  // The piston resting on the table is not a contact of this motion.
  for (const ObservedContact& c : r->LastMotionContacts())
    EXPECT_EQ(c.a.find("PISTON/"), std::string::npos);
}

TEST(SimulatedRobotTest, ServoWithNothingToPushEndsByTime) {
  Scenario s = RodOnPin();
  s.scene.hand.position_T = Eigen::Vector3d(-1, 1, 1.5);
  auto r = MakeSimulatedLittleRobot(s, NoNoise());
  MotionRequest m;
  m.servos.push_back({Axis::kZ, 0.0});  // nothing to push: the rod's weight keeps it still
  const MotionResult res = r->Move(m);
  EXPECT_EQ(res.termination, Termination::kTime);
  EXPECT_NEAR(res.end_time_s - res.start_time_s, r->model().time_limit_s, 0.05);
}

TEST(SimulatedRobotTest, GraspsThePinFromTheTableAndLetsItGo) {
  auto r = MakeSimulatedLittleRobot(PistonStart(), NoNoise());
  const int pin = r->scene().FindPart("PISTON-PIN");
  const RigidTransform X0 = r->PartPoses()[static_cast<std::size_t>(pin)];
  EXPECT_EQ(r->Grip().part, -1);
  // Over the pin, fingers across it (rz 90 deg: H's x along T's y), open. (Centred exactly on a
  // pin placed exactly, the pads' deepest points in the step the grip is taken lie at their end
  // edges, 0.0011 and 0.0016 in deep, and the seat read 0.163 until the width was bounded by the
  // span when both pads first touched: docs/physics.md, Grasping.)
  MotionRequest over;
  over.goals = {{Axis::kX, X0.translation().x()},
                {Axis::kY, X0.translation().y()},
                {Axis::kRZ, kPi / 2},
                {Axis::kG, 0.4}};
  EXPECT_EQ(r->Move(over).termination, Termination::kPosition);
  EXPECT_EQ(r->Move(To(Axis::kZ, 0.03)).termination, Termination::kPosition);
  // Close: the fingers stop on the pin's diameter; the grasp ends by FORCE.
  const MotionResult close = r->Move(To(Axis::kG, 0.0));
  EXPECT_EQ(close.termination, Termination::kForce);
  EXPECT_NEAR(close.end[I(Axis::kG)], 0.161, 0.0015);
  EXPECT_EQ(r->Grip().part, pin);
  // Closing again on what is held ends at once.
  EXPECT_EQ(r->Move(To(Axis::kG, 0.0)).termination, Termination::kForce);
  // Lift: the pin comes along.
  r->Move(To(Axis::kZ, 0.5));
  EXPECT_NEAR(
      r->PartPoses()[static_cast<std::size_t>(pin)].translation().z() - X0.translation().z(), 0.47,
      0.002);
  // Open: the pin falls back to the table.
  r->Move(To(Axis::kG, 0.4));
  EXPECT_EQ(r->Grip().part, -1);
  r->Hold(0.3);
  EXPECT_NEAR(r->PartPoses()[static_cast<std::size_t>(pin)].translation().z(), 0.0805, 0.002);
}

// A pin yawed 0.0285 rad on the table (seed 2's draw in scenarios/piston_on_pin.yaml), grasped end
// to end: the fingers touch its end faces' rims first and go on closing until both press into it;
// g reads the width the pin then spans between the pads, L cos(yaw) + d sin(yaw), 0.0043 in more
// than its length.
TEST(SimulatedRobotTest, FingersClosingOnAYawedPinReadTheWidthItSpans) {
  Scenario s = PistonStart();
  const int pin = s.scene.FindPart("PISTON-PIN");
  const double yaw0 = 0.0285;
  for (Placement& pl : s.scene.placements) {
    if (pl.part == pin)
      pl.X_FP = RigidTransform(RotationZ(yaw0) * pl.X_FP.rotation(), pl.X_FP.translation());
  }
  auto r = MakeSimulatedLittleRobot(s, NoNoise());
  const RigidTransform X0 = r->PartPoses()[static_cast<std::size_t>(pin)];
  auto yaw_of = [&](const RigidTransform& X) {
    const Eigen::Vector3d a = X.rotation().col(2);  // the pin's axis
    return std::atan2(a.y(), a.x());
  };
  EXPECT_NEAR(yaw_of(X0), yaw0, 1e-9);
  // Over the pin, fingers along T's x (onto its ends), open; tips at the axis' height.
  MotionRequest over;
  over.goals = {{Axis::kX, X0.translation().x()},
                {Axis::kY, X0.translation().y()},
                {Axis::kRZ, 0.0},
                {Axis::kG, 0.65}};
  EXPECT_EQ(r->Move(over).termination, Termination::kPosition);
  EXPECT_EQ(r->Move(To(Axis::kZ, 0.0805)).termination, Termination::kPosition);
  const MotionResult close = r->Move(To(Axis::kG, 0.5));
  EXPECT_EQ(close.termination, Termination::kForce);
  ASSERT_EQ(r->Grip().part, pin);
  const double yaw1 = yaw_of(r->PartPoses()[static_cast<std::size_t>(pin)]);
  // Touched at diagonal points of its rims, it is not turned away from square (it may turn some
  // way towards it: 0.0285 -> 0.0280 rad here, without noise).
  EXPECT_LE(std::abs(yaw1), yaw0 + 1e-4) << yaw1;
  // The width between the pads of a cylinder L long, d across, turned by yaw1 from them.
  const double L = 0.55, d = 0.161;
  const double width = L * std::cos(yaw1) + d * std::abs(std::sin(yaw1));
  EXPECT_NEAR(close.end[I(Axis::kG)], width, 0.0015) << yaw1;
}

// A pin lying on the table at a sampled pose (yawed off the table's axes within its 2 deg) stays
// where it was put: without the rolling resistance against fixed bodies (collision_hooks.cc) it
// rolled away, accelerating, for 19 of 20 seeds.
TEST(SimulatedRobotTest, APinLyingOnTheTableStaysPut) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SimulationOptions o;
    o.seed = seed;
    auto r = MakeSimulatedLittleRobot(PistonStart(), o);
    const int pin = r->scene().FindPart("PISTON-PIN");
    const Eigen::Vector3d p0 = r->PartPoses()[static_cast<std::size_t>(pin)].translation();
    r->Hold(3.0);
    const Eigen::Vector3d p1 = r->PartPoses()[static_cast<std::size_t>(pin)].translation();
    EXPECT_LT((p1 - p0).norm(), 0.002) << "seed " << seed;
  }
}

TEST(SimulatedRobotTest, OpeningTheViseReleasesThePin) {
  auto r = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  const int pin = r->scene().FindPart("PISTON-PIN");
  const double z0 = r->PartPoses()[static_cast<std::size_t>(pin)].translation().z();
  EXPECT_EQ(r->Move(To(Axis::kVG, 0.5)).termination, Termination::kPosition);
  EXPECT_EQ(r->ClampedPart(), -1);
  r->Hold(0.2);
  EXPECT_LT(r->PartPoses()[static_cast<std::size_t>(pin)].translation().z(), z0 - 0.1);  // it fell
}

TEST(SimulatedRobotTest, FaultsChangeTheWorldNotTheReadings) {
  SimulationOptions o = NoNoise();
  o.missing_parts = {"PISTON"};
  o.part_offsets = {{"PISTON-PIN", Eigen::Vector3d(0.01, 0, 0), 0.0}};
  auto r = MakeSimulatedLittleRobot(RodOnPin(), o);
  EXPECT_FALSE(r->PartPresent(r->scene().FindPart("PISTON")));
  EXPECT_TRUE(r->PartPresent(r->scene().FindPart("PISTON-ROD")));
  auto ref = MakeSimulatedLittleRobot(RodOnPin(), NoNoise());
  const int pin = r->scene().FindPart("PISTON-PIN");
  EXPECT_NEAR(r->PartPoses()[static_cast<std::size_t>(pin)].translation().x() -
                  ref->PartPoses()[static_cast<std::size_t>(pin)].translation().x(),
              0.01, 1e-9);
  EXPECT_EQ(r->ReadAxes(), ref->ReadAxes());
  SimulationOptions bad = NoNoise();
  bad.missing_parts = {"NO-SUCH-PART"};
  EXPECT_THROW(MakeSimulatedLittleRobot(RodOnPin(), bad), InputError);
  // A weaker grip holds less.
  SimulationOptions weak = NoNoise();
  weak.grip_scale = 0.25;
  EXPECT_NEAR(MakeSimulatedLittleRobot(RodOnPin(), weak)->Grip().force_limit_n,
              0.25 * ref->Grip().force_limit_n, 1e-9);
}

TEST(SimulatedRobotTest, SnapshotsShowEveryBodyAndTheContacts) {
  SimulationOptions o = NoNoise();
  int calls = 0;
  WorldSnapshot last;
  o.snapshot_every_steps = 10;
  o.on_snapshot = [&](const WorldSnapshot& s) {
    ++calls;
    last = s;
  };
  auto r = MakeSimulatedLittleRobot(RodOnPin(), o);
  r->Hold(0.05);  // 100 steps
  EXPECT_EQ(calls, 10);
  std::set<std::string> names;
  for (const BodyPose& b : last.bodies) names.insert(b.name);
  for (const char* n : {"PISTON-ROD", "PISTON-PIN", "PISTON", "HAND/WRIST", "HAND/FINGER+",
                        "HAND/FINGER-", "VISE/JAW+", "VISE/JAW-", "VISE/PEDESTAL", "TABLE"}) {
    EXPECT_EQ(names.count(n), 1u) << n;
  }
  EXPECT_NEAR(last.time_s, 0.05, 1e-12);
  bool piston_on_table = false;
  for (const ContactRecord& c : last.contacts) {
    if ((c.a == "PISTON/BODY/TOP" && c.b == "TABLE/TOP") ||
        (c.b == "PISTON/BODY/TOP" && c.a == "TABLE/TOP"))
      piston_on_table = true;
  }
  EXPECT_TRUE(piston_on_table);
}

TEST(SimulatedRobotTest, SameSeedSameReadings) {
  SimulationOptions o;
  o.seed = 11;
  auto a = MakeSimulatedLittleRobot(RodOnPin(), o);
  auto b = MakeSimulatedLittleRobot(RodOnPin(), o);
  MotionRequest m = To(Axis::kX, 2.3);
  m.stop_when = ForceTest(ForceChannel::kX, ForceCondition::Op::kLess, -0.5);
  const MotionResult ra = a->Move(m);
  const MotionResult rb = b->Move(m);
  EXPECT_EQ(ra.end, rb.end);
  EXPECT_EQ(ra.forces.x, rb.forces.x);
  EXPECT_EQ(ra.end_time_s, rb.end_time_s);
  EXPECT_EQ(a->ReadForces().z, b->ReadForces().z);
}

}  // namespace
}  // namespace lama
