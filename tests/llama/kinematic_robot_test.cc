// The kinematic robot (robots/kinematic_robot.h): guarded moves end by FORCE at computable
// positions, by TIME against something immovable, servos hold forces, readings hide the
// positioning error, and the scene's geometry gives the contacts.

#include "robots/kinematic_robot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/model/loader.h"

namespace lama {
namespace {

std::size_t At(Axis a) { return static_cast<std::size_t>(a); }

const RobotModel& Model() {
  static const RobotModel robot = LoadRobot(LAMA_SOURCE_DIR "/robots/little_robot.yaml");
  return robot;
}

AxisValues Start() {
  AxisValues q{};
  q[At(Axis::kX)] = 1.0;
  q[At(Axis::kZ)] = 2.0;
  q[At(Axis::kG)] = 0.5;
  return q;
}

KinematicOptions Exact() {
  KinematicOptions o;
  o.positioning_error = false;
  return o;
}

// A wall at x = 1.5: the hand may not go beyond.
KinematicObstacle WallAtX(double x, double stiffness) {
  KinematicObstacle o;
  o.a = "HAND";
  o.b = "WALL";
  o.min[0] = x;
  o.stiffness = stiffness;
  return o;
}

ForceCondition Probe(ForceChannel ch, ForceCondition::Op op, double threshold) {
  ForceCondition c;
  c.channel = ch;
  c.op = op;
  c.threshold = threshold;
  return c;
}

MotionRequest GuardedX(double target, double stop_above) {
  MotionRequest r;
  r.goals.push_back({Axis::kX, target});
  r.stop_when = Probe(ForceChannel::kX, ForceCondition::Op::kGreater, stop_above);
  return r;
}

TEST(KinematicRobotTest, FreeMotionEndsByPosition) {
  KinematicRobot robot(Model(), Start(), {WallAtX(1.5, 400)}, Exact());
  const MotionResult r = robot.Move(GuardedX(1.2, 0.5));
  EXPECT_EQ(r.termination, Termination::kPosition);
  EXPECT_DOUBLE_EQ(r.end[At(Axis::kX)], 1.2);
  EXPECT_NEAR(r.end_time_s - r.start_time_s, 0.2 / Model().axis(Axis::kX).max_speed, 1e-12);
  EXPECT_TRUE(robot.LastMotionContacts().empty());
}

TEST(KinematicRobotTest, GuardedMoveStopsAtWallPlusThresholdOverStiffness) {
  for (double stiffness : {250.0, 400.0, 1000.0}) {
    for (double threshold : {0.3, 0.5, 2.0}) {
      KinematicRobot robot(Model(), Start(), {WallAtX(1.5, stiffness)}, Exact());
      const MotionResult r = robot.Move(GuardedX(2.0, threshold));
      EXPECT_EQ(r.termination, Termination::kForce);
      const double expected = 1.5 + threshold / stiffness;
      EXPECT_NEAR(robot.true_axes()[At(Axis::kX)], expected, 1e-9);
      // The reading is the true position to the axis resolution.
      EXPECT_NEAR(r.end[At(Axis::kX)], std::round(expected / 0.001) * 0.001, 1e-12);
      EXPECT_NEAR(r.forces.x, threshold, 1e-9);
      ASSERT_EQ(robot.LastMotionContacts().size(), 1u);
      EXPECT_EQ(robot.LastMotionContacts()[0].b, "WALL");
      EXPECT_NEAR(robot.LastMotionContacts()[0].axes_at_first[At(Axis::kX)], 1.5, 1e-4);
    }
  }
}

TEST(KinematicRobotTest, PushingPastTheStallForceEndsByTime) {
  KinematicOptions o = Exact();
  KinematicRobot robot(Model(), Start(), {WallAtX(1.5, 400)}, o);
  const MotionResult r = robot.Move(GuardedX(2.0, 100.0));
  EXPECT_EQ(r.termination, Termination::kTime);
  EXPECT_NEAR(robot.true_axes()[At(Axis::kX)], 1.5 + o.stall_force_n / 400, 1e-9);
  // The time limit passes without perceptible motion before TIME is declared (V.3.2).
  EXPECT_NEAR(r.end_time_s, (0.5 + o.stall_force_n / 400) / 1.0 + Model().time_limit_s, 1e-9);
}

TEST(KinematicRobotTest, AlreadyTrueStopConditionEndsAtOnce) {
  KinematicRobot robot(Model(), Start(), {}, Exact());
  MotionRequest r;
  r.goals.push_back({Axis::kX, 2.0});
  r.stop_when = Probe(ForceChannel::kX, ForceCondition::Op::kLess, 1.0);  // 0 < 1 at rest
  const MotionResult m = robot.Move(r);
  EXPECT_EQ(m.termination, Termination::kForce);
  EXPECT_DOUBLE_EQ(m.end[At(Axis::kX)], 1.0);
}

TEST(KinematicRobotTest, ServoKeepsTheForceWhileAnotherAxisMoves) {
  // Press on the wall with 0.3 N while Z moves: X settles where the spring gives 0.3 N.
  KinematicRobot robot(Model(), Start(), {WallAtX(1.5, 400)}, Exact());
  robot.Move(GuardedX(2.0, 0.5));
  MotionRequest r;
  r.goals.push_back({Axis::kZ, 2.2});
  r.servos.push_back({Axis::kX, 0.3});
  const MotionResult m = robot.Move(r);
  EXPECT_EQ(m.termination, Termination::kPosition);
  EXPECT_NEAR(robot.true_axes()[At(Axis::kX)], 1.5 + 0.3 / 400, 1e-6);
  EXPECT_NEAR(m.forces.x, 0.3, 1e-3);
  EXPECT_DOUBLE_EQ(m.end[At(Axis::kZ)], 2.2);
}

TEST(KinematicRobotTest, ServoSeeksContactInFreeSpaceAtTheAxisSpeed) {
  KinematicRobot robot(Model(), Start(), {WallAtX(1.05, 400)}, Exact());
  MotionRequest r;
  r.goals.push_back({Axis::kZ, 2.2});  // 0.2 s at 1 in/s
  r.servos.push_back({Axis::kX, 0.3});
  robot.Move(r);
  // 0.05 in to the wall at 1 in/s, then held at 0.3 N.
  EXPECT_NEAR(robot.true_axes()[At(Axis::kX)], 1.05 + 0.3 / 400, 1e-6);
}

TEST(KinematicRobotTest, RotaryStopGivesTorque) {
  KinematicObstacle stop;
  stop.a = "HAND";
  stop.b = "STOP";
  stop.min[3] = 0.05;
  stop.torsional_stiffness = 20.0;
  KinematicRobot robot(Model(), Start(), {stop}, Exact());
  MotionRequest r;
  r.goals.push_back({Axis::kRZ, 0.2});
  r.stop_when = Probe(ForceChannel::kR, ForceCondition::Op::kGreater, 0.1);
  const MotionResult m = robot.Move(r);
  EXPECT_EQ(m.termination, Termination::kForce);
  EXPECT_NEAR(robot.true_axes()[At(Axis::kRZ)], 0.05 + 0.1 / 20.0, 1e-9);
}

TEST(KinematicRobotTest, ReadingsHideTheSeededPositioningError) {
  KinematicOptions o;
  o.seed = 42;
  KinematicRobot a(Model(), Start(), {}, o);
  KinematicRobot b(Model(), Start(), {}, o);
  o.seed = 43;
  KinematicRobot c(Model(), Start(), {}, o);
  EXPECT_EQ(a.hidden_error(), b.hidden_error());  // same seed, same error
  EXPECT_NE(a.hidden_error(), c.hidden_error());
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisSpec& s = Model().axis(static_cast<Axis>(i));
    if (s.present) {
      EXPECT_LE(std::abs(a.hidden_error()[static_cast<std::size_t>(i)]), s.accuracy);
    }
  }
  // The controller reads the commanded start; the hand is elsewhere by the error.
  EXPECT_DOUBLE_EQ(a.ReadAxes()[At(Axis::kX)], 1.0);
  EXPECT_NEAR(a.true_axes()[At(Axis::kX)], 1.0 + a.hidden_error()[At(Axis::kX)], 1e-15);
}

TEST(KinematicRobotTest, RefusesAxesItDoesNotHaveAndTargetsOutsideTheTravel) {
  KinematicRobot robot(Model(), Start(), {}, Exact());
  MotionRequest r;
  r.goals.push_back({Axis::kRX, 0.1});
  EXPECT_THROW(robot.Move(r), InputError);
  r.goals = {{Axis::kZ, 4.5}};
  EXPECT_THROW(robot.Move(r), InputError);
  r.goals = {{Axis::kZ, 2.5}};
  r.servos = {{Axis::kG, 1.0}};
  EXPECT_THROW(robot.Move(r), InputError);
}

TEST(KinematicRobotTest, SceneContactIsWhereTheGeometrySaysRodMeetsPin) {
  const Scenario scenario = LoadScenario(LAMA_SOURCE_DIR "/scenarios/rod_on_pin.yaml");
  std::unique_ptr<KinematicRobot> robot = MakeKinematicRobot(scenario, Exact());
  // From the scene: the pin's tip and the rod's small end face, both along T's x.
  const SceneModel& scene = scenario.scene;
  const int pin = scene.FindPart("PISTON-PIN");
  const int rod = scene.FindPart("PISTON-ROD");
  const std::vector<RigidTransform> poses = robot->PartPoses();
  const Component& pin_c = scene.part(pin).component(0);
  const Component& end_c = scene.part(rod).component(scene.part(rod).FindComponent("PIN-END-CYL"));
  const double tip_x = (poses[static_cast<std::size_t>(pin)] * pin_c.X_PC).translation().x() +
                       pin_c.primitive.length / 2;
  const double face_x = (poses[static_cast<std::size_t>(rod)] * end_c.X_PC).translation().x() -
                        end_c.primitive.length / 2;
  const double hand_x = robot->ReadAxes()[At(Axis::kX)];
  MotionRequest r;
  r.goals.push_back({Axis::kX, hand_x - 0.2});
  r.stop_when = Probe(ForceChannel::kX, ForceCondition::Op::kLess, -0.5);
  const MotionResult m = robot->Move(r);
  EXPECT_EQ(m.termination, Termination::kForce);
  EXPECT_NEAR(robot->true_axes()[At(Axis::kX)], hand_x - (face_x - tip_x) - 0.5 / 400, 1e-9);
  ASSERT_FALSE(robot->LastMotionContacts().empty());
  EXPECT_EQ(robot->LastMotionContacts()[0].a, "PISTON-ROD/PIN-END-CYL/BOTTOM");
  EXPECT_EQ(robot->LastMotionContacts()[0].b, "PISTON-PIN/PIN/TOP");
  // The held rod moved with the hand; the pin did not.
  const std::vector<RigidTransform> after = robot->PartPoses();
  EXPECT_NEAR(after[static_cast<std::size_t>(rod)].translation().x() -
                  poses[static_cast<std::size_t>(rod)].translation().x(),
              robot->true_axes()[At(Axis::kX)] - hand_x, 1e-12);
  EXPECT_TRUE(after[static_cast<std::size_t>(pin)].IsApprox(poses[static_cast<std::size_t>(pin)]));
}

TEST(KinematicRobotTest, SameSeedSameRun) {
  const Scenario scenario = LoadScenario(LAMA_SOURCE_DIR "/scenarios/rod_on_pin.yaml");
  KinematicOptions o;
  o.seed = 5;
  auto a = MakeKinematicRobot(scenario, o);
  auto b = MakeKinematicRobot(scenario, o);
  MotionRequest r;
  r.goals.push_back({Axis::kX, 2.2});
  r.stop_when = Probe(ForceChannel::kX, ForceCondition::Op::kLess, -0.5);
  const MotionResult ma = a->Move(r);
  const MotionResult mb = b->Move(r);
  EXPECT_EQ(ma.end, mb.end);
  EXPECT_EQ(ma.end_time_s, mb.end_time_s);
}

}  // namespace
}  // namespace lama
