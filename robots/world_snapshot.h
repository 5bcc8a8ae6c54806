#pragma once
// What the simulator shows of its world at one instant, for offscreen rendering and traces
// (issue #9): the true pose of every body - parts, the hand's wrist and fingers, the vise's jaws
// and pedestal, fixtures, the table - and the contacts of the step, named as feature pairs. Ground
// truth only: nothing here is visible to a LLAMA program.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/geometry/rigid_transform.h"
#include "robots/robot.h"

namespace lama {

struct BodyPose {
  enum class Kind { kPart, kBox };
  Kind kind = Kind::kPart;
  std::string name;     // "PISTON-ROD" for a part; "HAND/FINGER+", "VISE/JAW-", "TABLE" for boxes
  int part = -1;        // scene part index (kPart)
  RigidTransform X_TB;  // kPart: the part frame P; kBox: the box's center (in T)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // kBox: full extents (in)
};

struct ContactRecord {
  std::string a;                                        // "PISTON-ROD/PIN-END-HOLE/SIDE"
  std::string b;                                        // "PISTON-PIN/PIN/SIDE"
  Eigen::Vector3d point_T = Eigen::Vector3d::Zero();    // in
  Eigen::Vector3d normal_T = Eigen::Vector3d::UnitZ();  // on b, towards a
  double force_n = 0.0;                                 // normal force over the step
  double distance_in = 0.0;
  // A part riding with a carried part, where it rests on it: as when the ride began, carried with
  // it since (docs/physics.md, riding).
  bool riding = false;
};

struct WorldSnapshot {
  double time_s = 0.0;
  long step = 0;
  std::vector<BodyPose> bodies;
  std::vector<ContactRecord> contacts;  // touching points of the step (force > 0)
  AxisValues true_axes{};               // the hand's and vise's true axis values
  AxisValues axis_readings{};           // what the controller read (robot.h's ReadAxes)
  ForceReading true_forces;             // the wrist's wrench before noise
  ForceReading reading;                 // what the controller read
};

}  // namespace lama
