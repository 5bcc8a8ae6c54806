#pragma once
// Resolving LLAMA motions into the robot's terms (robots/robot.h): axis goals in robot axis
// coordinates, force servos, and one stop condition on T's force channels. Pure functions of the
// evaluated statement, LOCAL-REF and the readings at the start, so that they can be tested alone.
//
// Semantics (docs/llama.md has the full text, with the thesis's words):
//  - Positions are LOCAL-REF coordinates of the hand frame's origin (x y z), of the hand's
//    rotation about the local axis that is T's z (RX, RY or RZ, whichever it is), of the vise's
//    rotation about the local axis that is T's y, and the grips G and VG. CHANGE is relative to the
//    reading at the start of the motion, MOVE absolute.
//  - Forces are those the hand exerts on the world, expressed along LOCAL-REF's axes; RFORCE is
//    the torque about the local axis that is T's z.
//  - WHILE c: the motion goes on only while c holds: stop_when = (NOT c).
//  - WITH c (a test or an AND of tests; "move in such a way as to make the force condition
//    true"): tests on the moved axis's own channel are its goal (the motion ends FORCE when they
//    hold; the position, optional, is then a limit); tests on other channels must be `=` and
//    become force servos on their axes (V.1.3's dependent motions). A goal `=` is reached from the
//    side the force starts on: (XFORCE = f) starting below f stops when XFORCE > f - tolerance.
//    Without a position the motion heads for the end of the axis's travel in the direction that
//    makes the goal true.
//  - `=` elsewhere holds within the parameter table's "force-tolerance" (N) or
//    "torque-tolerance" (N m for RFORCE).
//  - SIMULT: one request with every goal and servo; it ends when every goal is reached, or
//    (FORCE) as soon as any part's stop condition holds.

#include <optional>
#include <vector>

#include "engine/model/robot_model.h"
#include "llama_runtime/program.h"
#include "llama_runtime/reff.h"
#include "robots/robot.h"

namespace lama::llama {

// One CHANGE or MOVE with its expressions evaluated.
struct EvaluatedMotion {
  const MotionSpec* spec = nullptr;
  std::optional<double> position;  // BY amount or TO position (in, rad)
  std::vector<double> thresholds;  // by ForceTest::threshold
};

struct MotionContext {
  const RobotModel* robot = nullptr;
  LocalFrame frame;               // LOCAL-REF at the start
  AxisValues start{};             // axis readings at the start
  ForceReading forces;            // force readings at the start
  double force_tolerance = 0.0;   // N
  double torque_tolerance = 0.0;  // N m
};

// Throws Fault (no location) for what only the run can tell: a rotation the robot does not have
// in this LOCAL-REF, a target outside the travel, two parts of a SIMULT driving one robot axis.
MotionRequest ResolveMotions(const std::vector<EvaluatedMotion>& motions, const MotionContext& c);

// The robot axis a local axis drives in `frame` (Fault if none, e.g. the hand about T's x).
Axis RobotAxisOf(Axis local, const LocalFrame& frame);
// A local axis's coordinate for robot readings `axes` (Fault as RobotAxisOf).
double LocalPosition(Axis local, const LocalFrame& frame, const AxisValues& axes);
// A force channel's value in `frame` from T-aligned readings.
double LocalForce(ForceChannel local, const LocalFrame& frame, const ForceReading& f);

}  // namespace lama::llama
