#pragma once
// The contract between the LLAMA runtime and a manipulator (thesis Appendix 1, V.1.1, V.3.2).
//
// The runtime resolves every LLAMA motion into a MotionRequest in robot axis coordinates and calls
// Robot::Move; the robot moves, and reports how the motion ended (POSITION, FORCE or TIME) with the
// axis readings and the wrist forces at the end. A program only ever sees what a real controller
// would: axis readings (quantized to the axis resolution, without the robot's hidden positioning
// error) and noisy wrist forces. Ground truth (true poses, contacts as feature pairs) is available
// only through GroundTruth, which a simulator implements and the runtime writes to the trace for
// validation; it is never visible to the program.
//
// Axis coordinates and force channels (docs/notation.md, docs/robots.md): x, y, z are the hand
// frame H's origin in T; rz is H's rotation about T's z; g the finger gap; vry the vise rotation
// about T's y; vg the vise jaw gap. Forces are those the hand (with what it holds) exerts on the
// world, expressed along the directions of the x, y, z axes (T's axes), in newtons: pushing the
// held part along +x against an obstacle gives a positive x force. r is the torque the hand exerts
// about the rz axis (N m, positive counter-clockwise seen from above). The real Little Robot's
// sensor turns with the wrist; its arm software rotates readings by rz into these directions, and
// so does the simulator.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/geometry/rigid_transform.h"
#include "engine/model/robot_model.h"

namespace lama {

// Values for every LLAMA axis (indexed by Axis); absent axes hold 0.
using AxisValues = std::array<double, kAxisCount>;

enum class Termination {
  kPosition,  // every moving axis reached its goal (or limit)
  kForce,     // the stop condition became true (a WHILE guard failed, or a WITH goal was met)
  kTime,      // no perceptible motion for the robot's time limit (V.3.2's fail-safe)
};
const char* ToString(Termination t);  // "POSITION", "FORCE", "TIME"

// Force channels as LLAMA names them.
enum class ForceChannel { kX, kY, kZ, kR };
const char* ToString(ForceChannel c);  // "XFORCE", ...

struct ForceReading {
  double x = 0.0;  // N
  double y = 0.0;
  double z = 0.0;
  double r = 0.0;  // N m about z
  double Get(ForceChannel c) const;
};

// A boolean combination of force tests (Appendix 1's force-option): (XFORCE < 0.5),
// (AND (YFORCE = 0) (ZFORCE = 0)), ... The threshold of each test is already evaluated.
struct ForceCondition {
  enum class Kind { kTest, kAnd, kOr, kNot };
  enum class Op { kLess, kGreater, kEqual };
  Kind kind = Kind::kTest;
  ForceChannel channel = ForceChannel::kX;  // kTest
  Op op = Op::kLess;                        // kTest
  double threshold = 0.0;                   // kTest: N or N m
  std::vector<ForceCondition> children;     // kAnd, kOr (two or more), kNot (one)

  // `equal_tolerance`: |f - threshold| within which `=` holds (N, or N m for r).
  bool Evaluate(const ForceReading& f, double equal_tolerance) const;
  // The same with separate tolerances for the force channels (N) and the torque channel r (N m).
  bool Evaluate(const ForceReading& f, double force_tolerance, double torque_tolerance) const;
  std::string ToString() const;
};

// One axis moving to a position (absolute, in axis coordinates). For a force-driven (WITH)
// motion the position is the limit of the motion rather than its goal.
struct AxisGoal {
  Axis axis = Axis::kX;
  double target = 0.0;
};

// A dependent motion (V.1.3): while the goals are pursued, `axis` complies so that the force on
// its channel stays at `force` (MATE's rotation with ZFORCE = 0 and YFORCE = "maintain-contact").
struct ForceServo {
  Axis axis = Axis::kX;
  double force = 0.0;
};

struct MotionRequest {
  std::vector<AxisGoal> goals;              // one for a single-axis motion, several for SIMULT
  std::vector<ForceServo> servos;           // dependent motions
  std::optional<ForceCondition> stop_when;  // ends the motion with FORCE when it becomes true
  SourceLocation source;                    // the LLAMA statement, for traces and ground truth
};

struct MotionResult {
  Termination termination = Termination::kPosition;
  AxisValues start{};   // axis readings when the motion began
  AxisValues end{};     // axis readings at the end
  ForceReading forces;  // wrist forces at the end (noisy)
  double start_time_s = 0.0;
  double end_time_s = 0.0;
};

// A contact that actually happened, as a pair of features (simulator ground truth only).
struct ObservedContact {
  std::string a;  // "PART/COMPONENT/FEATURE", "HAND/FINGER+/...", "TABLE/TOP", ...
  std::string b;
  double max_force_n = 0.0;        // largest normal force seen during the motion
  AxisValues axes_at_first{};      // true axis values when it began
  AxisValues readings_at_first{};  // the axes as the controller read them then (what the
                                   // predicted ranges are written in)
  double first_time_s = 0.0;
};

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  // True pose of every part frame in T, by scene part index.
  virtual std::vector<RigidTransform> PartPoses() const = 0;
  // Contacts that occurred during the last motion.
  virtual std::vector<ObservedContact> LastMotionContacts() const = 0;
};

class Robot {
 public:
  virtual ~Robot() = default;

  virtual const RobotModel& model() const = 0;
  // Executes one motion to its end. Throws InputError only for requests the robot cannot even
  // start (an absent axis, a target outside the travel); physical outcomes are Terminations.
  virtual MotionResult Move(const MotionRequest& request) = 0;
  // The controller's view: quantized axis readings and noisy forces.
  virtual AxisValues ReadAxes() const = 0;
  virtual ForceReading ReadForces() = 0;
  virtual double TimeSeconds() const = 0;
  // Ground truth, or nullptr for a robot that has none (a real one).
  virtual const GroundTruth* ground_truth() const { return nullptr; }
};

}  // namespace lama
