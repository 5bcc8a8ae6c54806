// Resolving LLAMA motions into robot requests (llama_runtime/motion.h): LOCAL-REF frames, force
// channels, WHILE and WITH.

#include "llama_runtime/motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::llama {
namespace {

const RobotModel& Robot() {
  static const RobotModel robot = LoadRobot(LAMA_SOURCE_DIR "/robots/little_robot.yaml");
  return robot;
}

std::size_t At(Axis a) { return static_cast<std::size_t>(a); }

int LocalIndex(Axis a) {
  if (a == Axis::kX || a == Axis::kRX || a == Axis::kVRX) return 0;
  if (a == Axis::kY || a == Axis::kRY || a == Axis::kVRY) return 1;
  return 2;
}

// Every rotation by multiples of pi/2: the 24 signed permutation matrices with determinant +1.
std::vector<Eigen::Matrix3d> RightAngleRotations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) R(p[k], k) = (signs >> k) & 1 ? -1.0 : 1.0;
      if (R.determinant() > 0) out.push_back(R);
    }
  }
  return out;
}

struct Builder {
  MotionSpec spec;
  EvaluatedMotion Evaluated(std::optional<double> position, std::vector<double> thresholds) {
    EvaluatedMotion m;
    m.spec = &spec;
    m.position = position;
    if (position) thresholds.insert(thresholds.begin(), *position);
    m.thresholds = std::move(thresholds);
    return m;
  }
};

ForceTest Probe(ForceChannel ch, ForceCondition::Op op, int threshold) {
  ForceTest t;
  t.channel = ch;
  t.op = op;
  t.threshold = threshold;
  return t;
}

MotionContext Context(const RigidTransform& X_TL = RigidTransform()) {
  MotionContext c;
  c.robot = &Robot();
  c.frame = *LocalFrame::From(X_TL);
  c.start.fill(0.0);
  c.start[At(Axis::kX)] = 1.0;
  c.start[At(Axis::kY)] = 0.5;
  c.start[At(Axis::kZ)] = 2.0;
  c.force_tolerance = 0.1;
  c.torque_tolerance = 0.002;
  return c;
}

TEST(LocalFrameTest, AcceptsExactlyTheRightAngleRotations) {
  EXPECT_EQ(RightAngleRotations().size(), 24u);
  for (const Eigen::Matrix3d& R : RightAngleRotations()) {
    EXPECT_TRUE(LocalFrame::From(RigidTransform(R, Eigen::Vector3d(1, 2, 3)))) << R;
  }
  EXPECT_FALSE(LocalFrame::From(RigidTransform(RotationZ(Degrees(45)), Eigen::Vector3d::Zero())));
  EXPECT_FALSE(LocalFrame::From(RigidTransform(RotationX(1e-3), Eigen::Vector3d::Zero())));
  // Within the tolerance (readings quantized to 0.01 deg still give exact right angles).
  EXPECT_TRUE(LocalFrame::From(RigidTransform(RotationZ(kPi / 2 + 1e-9), Eigen::Vector3d::Zero())));
}

TEST(LocalFrameTest, PositionsRoundTripInEveryFrame) {
  // MOVE axis TO p then reading the axis gives p back, for every right-angle frame and every
  // axis the robot can drive in it.
  for (const Eigen::Matrix3d& R : RightAngleRotations()) {
    const LocalFrame f = *LocalFrame::From(RigidTransform(R, Eigen::Vector3d(0.3, -0.2, 1.0)));
    for (Axis local : {Axis::kX, Axis::kY, Axis::kZ, Axis::kRX, Axis::kRY, Axis::kRZ, Axis::kVRX,
                       Axis::kVRY, Axis::kVRZ, Axis::kG}) {
      Axis robot_axis;
      try {
        robot_axis = RobotAxisOf(local, f);
      } catch (const Fault&) {
        continue;  // this frame has no such rotation on the Little Robot
      }
      MotionContext c = Context(RigidTransform(R, Eigen::Vector3d(0.3, -0.2, 1.0)));
      Builder b;
      b.spec.axis = local;
      b.spec.relative = false;
      b.spec.has_position = true;
      // Rotations read from the frame's zero: a quarter radian past it is inside the travel.
      const double position =
          IsRotary(robot_axis) ? f.angle_offset(LocalIndex(local)) + 0.25 : 0.75;
      const MotionRequest req = ResolveMotions({b.Evaluated(position, {})}, c);
      ASSERT_EQ(req.goals.size(), 1u);
      EXPECT_EQ(req.goals[0].axis, robot_axis);
      AxisValues end = c.start;
      end[At(robot_axis)] = req.goals[0].target;
      EXPECT_NEAR(LocalPosition(local, f, end), position, 1e-12) << ToString(local) << "\n" << R;
    }
  }
}

TEST(MotionTest, TableFrameChangeIsRelativeToTheReading) {
  Builder b;
  b.spec.axis = Axis::kZ;
  b.spec.has_position = true;
  const MotionRequest req = ResolveMotions({b.Evaluated(-0.25, {})}, Context());
  ASSERT_EQ(req.goals.size(), 1u);
  EXPECT_EQ(req.goals[0].axis, Axis::kZ);
  EXPECT_DOUBLE_EQ(req.goals[0].target, 1.75);
  EXPECT_FALSE(req.stop_when.has_value());
  EXPECT_TRUE(req.servos.empty());
}

TEST(MotionTest, WhileStopsWhenTheConditionFails) {
  Builder b;
  b.spec.axis = Axis::kX;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWhile;
  b.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kLess, 1);
  const MotionRequest req = ResolveMotions({b.Evaluated(0.5, {0.5})}, Context());
  ASSERT_TRUE(req.stop_when.has_value());
  ForceReading f;
  f.x = 0.4;
  EXPECT_FALSE(req.stop_when->Evaluate(f, 0.0));
  f.x = 0.6;
  EXPECT_TRUE(req.stop_when->Evaluate(f, 0.0));
}

TEST(MotionTest, RotatedFrameFlipsDirectionsAndForces) {
  // Local x is T's -x: (CHANGE X BY 0.2 WHILE (XFORCE < 0.5)) moves T's x down and stops when
  // the hand pushes along T's -x with more than 0.5 N.
  const RigidTransform X_TL(RotationZ(kPi), Eigen::Vector3d(2.35, 0, 1.844));
  Builder b;
  b.spec.axis = Axis::kX;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWhile;
  b.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kLess, 1);
  const MotionRequest req = ResolveMotions({b.Evaluated(0.2, {0.5})}, Context(X_TL));
  EXPECT_DOUBLE_EQ(req.goals[0].target, 0.8);
  ForceReading f;
  f.x = -0.4;
  EXPECT_FALSE(req.stop_when->Evaluate(f, 0.0));
  f.x = -0.6;
  EXPECT_TRUE(req.stop_when->Evaluate(f, 0.0));
  f.x = +0.6;  // pulling the other way is no contact for this guard
  EXPECT_FALSE(req.stop_when->Evaluate(f, 0.0));
  EXPECT_NEAR(LocalForce(ForceChannel::kX, *LocalFrame::From(X_TL), f), -0.6, 1e-15);
}

TEST(MotionTest, EqualIsABandOfTheForceTolerance) {
  Builder b;
  b.spec.axis = Axis::kZ;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWhile;
  b.spec.condition = Probe(ForceChannel::kY, ForceCondition::Op::kEqual, 1);
  const MotionRequest req = ResolveMotions({b.Evaluated(0.5, {0.3})}, Context());
  ForceReading f;
  for (double y : {0.21, 0.3, 0.39}) {
    f.y = y;
    EXPECT_FALSE(req.stop_when->Evaluate(f, 0.0)) << y;  // still equal: keep going
  }
  for (double y : {0.19, 0.41, -0.3}) {
    f.y = y;
    EXPECT_TRUE(req.stop_when->Evaluate(f, 0.0)) << y;
  }
}

TEST(MotionTest, WithSplitsGoalAndServos) {
  // MATE's rotation (Fig 5.3): (CHANGE R BY -0.1 WITH (AND (ZFORCE = 0) (YFORCE = 0.3))) in a
  // frame whose y is T's -y: R is the goal axis, Z and Y are servoed, Y's force flips sign.
  const RigidTransform X_TL(RotationZ(kPi), Eigen::Vector3d::Zero());
  Builder b;
  b.spec.axis = Axis::kRZ;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWith;
  b.spec.condition.kind = ForceCondition::Kind::kAnd;
  b.spec.condition.children = {Probe(ForceChannel::kZ, ForceCondition::Op::kEqual, 1),
                               Probe(ForceChannel::kY, ForceCondition::Op::kEqual, 2)};
  const MotionRequest req = ResolveMotions({b.Evaluated(-0.1, {0.0, 0.3})}, Context(X_TL));
  ASSERT_EQ(req.goals.size(), 1u);
  EXPECT_EQ(req.goals[0].axis, Axis::kRZ);
  EXPECT_DOUBLE_EQ(req.goals[0].target, -0.1);
  ASSERT_EQ(req.servos.size(), 2u);
  EXPECT_EQ(req.servos[0].axis, Axis::kZ);
  EXPECT_DOUBLE_EQ(req.servos[0].force, 0.0);
  EXPECT_EQ(req.servos[1].axis, Axis::kY);
  EXPECT_DOUBLE_EQ(req.servos[1].force, -0.3);
  EXPECT_FALSE(req.stop_when.has_value());  // no goal on RFORCE: it ends by position
}

TEST(MotionTest, WithEqualGoalIsReachedFromTheStartingSide) {
  Builder b;
  b.spec.axis = Axis::kX;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWith;
  b.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kEqual, 1);
  MotionContext c = Context();
  const MotionRequest from_below = ResolveMotions({b.Evaluated(0.3, {0.5})}, c);
  ForceReading f;
  f.x = 0.45;
  EXPECT_TRUE(from_below.stop_when->Evaluate(f, 0.0));
  f.x = 3.0;  // overshooting a stiff contact still ends the motion
  EXPECT_TRUE(from_below.stop_when->Evaluate(f, 0.0));
  f.x = 0.35;
  EXPECT_FALSE(from_below.stop_when->Evaluate(f, 0.0));
  c.forces.x = 2.0;
  const MotionRequest from_above = ResolveMotions({b.Evaluated(-0.3, {0.5})}, c);
  f.x = 0.55;
  EXPECT_TRUE(from_above.stop_when->Evaluate(f, 0.0));
  f.x = 0.7;
  EXPECT_FALSE(from_above.stop_when->Evaluate(f, 0.0));
}

TEST(MotionTest, WithoutPositionHeadsForTheTravelEnd) {
  Builder b;
  b.spec.axis = Axis::kX;
  b.spec.relative = false;
  b.spec.mode = MotionSpec::Mode::kWith;
  b.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kGreater, 0);
  const MotionRequest plus = ResolveMotions({b.Evaluated(std::nullopt, {0.5})}, Context());
  EXPECT_DOUBLE_EQ(plus.goals[0].target, Robot().axis(Axis::kX).max);
  b.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kLess, 0);
  const MotionRequest minus = ResolveMotions({b.Evaluated(std::nullopt, {-0.5})}, Context());
  EXPECT_DOUBLE_EQ(minus.goals[0].target, Robot().axis(Axis::kX).min);
  // In a frame where local x is T's -x, "more force along local x" is towards T's min.
  const MotionRequest flipped =
      ResolveMotions({b.Evaluated(std::nullopt, {-0.5})},
                     Context(RigidTransform(RotationZ(kPi), Eigen::Vector3d::Zero())));
  EXPECT_DOUBLE_EQ(flipped.goals[0].target, Robot().axis(Axis::kX).max);
}

TEST(MotionTest, SimultMergesAndEndsOnAnyStop) {
  Builder a;
  a.spec.axis = Axis::kX;
  a.spec.has_position = true;
  a.spec.mode = MotionSpec::Mode::kWhile;
  a.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kLess, 1);
  Builder b;
  b.spec.axis = Axis::kZ;
  b.spec.has_position = true;
  b.spec.mode = MotionSpec::Mode::kWhile;
  b.spec.condition = Probe(ForceChannel::kZ, ForceCondition::Op::kLess, 1);
  const MotionRequest req =
      ResolveMotions({a.Evaluated(0.1, {0.5}), b.Evaluated(0.2, {0.5})}, Context());
  ASSERT_EQ(req.goals.size(), 2u);
  ASSERT_TRUE(req.stop_when);
  EXPECT_EQ(req.stop_when->kind, ForceCondition::Kind::kOr);
  ForceReading f;
  f.z = 0.6;
  EXPECT_TRUE(req.stop_when->Evaluate(f, 0.0));
}

TEST(MotionTest, FaultsOnlyTheRunCanFind) {
  Builder b;
  b.spec.axis = Axis::kRZ;
  b.spec.has_position = true;
  // The hand cannot turn about T's x, which is local z here.
  EXPECT_THROW(ResolveMotions({b.Evaluated(0.1, {})},
                              Context(RigidTransform(RotationY(kPi / 2), Eigen::Vector3d::Zero()))),
               Fault);
  b.spec.axis = Axis::kZ;
  EXPECT_THROW(ResolveMotions({b.Evaluated(3.0, {})}, Context()), Fault);  // 5 in > travel 4 in
  // One robot axis both moved (X) and servoed (by the other part's WITH).
  Builder x;
  x.spec.axis = Axis::kX;
  x.spec.has_position = true;
  Builder z;
  z.spec.axis = Axis::kZ;
  z.spec.has_position = true;
  z.spec.mode = MotionSpec::Mode::kWith;
  z.spec.condition = Probe(ForceChannel::kX, ForceCondition::Op::kEqual, 1);
  EXPECT_THROW(ResolveMotions({x.Evaluated(0.1, {}), z.Evaluated(0.1, {0.0})}, Context()), Fault);
  EXPECT_NO_THROW(ResolveMotions({z.Evaluated(0.1, {0.0})}, Context()));
}

}  // namespace
}  // namespace lama::llama
