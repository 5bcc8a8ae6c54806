#pragma once
// The robot as data (robots/*.yaml): the Little Robot of thesis I.1 and Fig 1.2 - an xy table,
// a wrist that moves along and rotates about z, a two-finger hand (Fig 4.7) and a vise rotating
// about y - with travel limits, speeds, accuracy and resolution, the force-sensing wrist and the
// LLAMA parameter table ("detect-contact", "emergency-stop", ...; thesis V.3.2).
//
// Hand frame H ("ARM-REFF" of Appendix 1): origin midway between the finger tips, z up along the
// wrist, x the direction the fingers close along. Axis values: x, y, z are H's origin in T
// (the table moves under a fixed arm on the real robot; only the relative position matters),
// rz H's rotation about T's z, g the gap between the fingers' inner faces, vry the vise rotation
// about T's y, vg the gap between the vise jaws. Fingers are cuboids FX x FY x FZ whose inner
// faces are at H's x = +-g/2 and whose tips are at H's z = 0; the wrist is a cuboid WX x WY x WZ
// centered on H's z axis with its bottom at z = FZ.

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "engine/common/source_location.h"
#include "engine/geometry/rigid_transform.h"

namespace lama {

class Part;

// Every axis LLAMA can name (Appendix 1). The Little Robot has only x y z rz g vry vg; a motion
// of any other axis is an error.
enum class Axis { kX, kY, kZ, kRX, kRY, kRZ, kG, kVRX, kVRY, kVRZ, kVG };
inline constexpr int kAxisCount = 11;

std::string_view ToString(Axis axis);  // "X", "RZ", "VG", ...
// Accepts the LLAMA names (case-insensitive) and R for RZ (the strategies' and Inoue's name).
std::optional<Axis> AxisFromString(std::string_view name);
bool IsRotary(Axis axis);

struct AxisSpec {
  bool present = false;  // the robot has this axis
  double min = 0.0;      // travel (in or rad)
  double max = 0.0;
  double home = 0.0;        // value at the start of a run unless the scene says otherwise
  double max_speed = 0.0;   // in/s or rad/s
  double max_accel = 0.0;   // in/s^2 or rad/s^2
  double accuracy = 0.0;    // positioning error bound (in or rad), thesis I.1: 0.005 in
  double resolution = 0.0;  // smallest commandable step, thesis I.1: 0.001 in
  SourceLocation loc;
};

struct HandModel {
  Eigen::Vector3d wrist_size = Eigen::Vector3d::Zero();   // WX WY WZ (Fig 4.7)
  Eigen::Vector3d finger_size = Eigen::Vector3d::Zero();  // FX FY FZ
  double max_opening = 0.0;                               // largest g
  double grip_force_n = 0.0;                              // force the fingers close with
  std::string material;

  // Finger box centers in H for a gap `g`: side +1 is on H's +x side.
  RigidTransform X_H_finger(int side, double g) const;
  // Wrist box center in H.
  RigidTransform X_H_wrist() const;
};

// Where a part held at X_HP (its pose in H) meets the fingers' inner faces: the overlap, across
// the fingers (H's y) and up from their tips (H's z), of the faces and the box in H around the
// part's solids. The grip model of docs/physics.md (Grasping): the simulator grips the part there,
// and the feedback planner computes the force that turns a held part in the fingers from it.
struct FingerPatch {
  Eigen::Vector3d lo_H = Eigen::Vector3d::Zero();  // the box in H around the part's solids
  Eigen::Vector3d hi_H = Eigen::Vector3d::Zero();
  double y0 = 0.0, y1 = 0.0;  // in H, clipped to the faces' width
  double z0 = 0.0, z1 = 0.0;  // in H, clipped to the faces' height
  double width() const;       // y1 - y0, at least 0.001 in
  double height() const;      // z1 - z0, at least 0.001 in
  Eigen::Vector3d center_H() const;
  // The torque about the closing direction that turns the part in the fingers (N in): both
  // fingers' friction, mu times `grip_force_n` each, at the patch's mean radius, (w + h) / 6 for a
  // uniformly pressed rectangle.
  double TurningTorque(double mu, double grip_force_n) const;
};
FingerPatch FingerPatchOf(const HandModel& hand, const Part& part, const RigidTransform& X_HP);

struct ViseMechanics {
  double grip_force_n = 0.0;  // clamping force of the jaws
};

// The force-sensing wrist (thesis I.1): forces along and torques about H's axes, with a seeded
// noise model applied by the simulator.
struct ForceSensorModel {
  double force_range_n = 0.0;  // |reading| saturates here
  double torque_range_nm = 0.0;
  double force_noise_sigma_n = 0.0;  // gaussian noise, standard deviation
  double force_bias_n = 0.0;         // constant offset per run (sampled in [-bias, bias])
  double force_quantum_n = 0.0;      // readings are rounded to this step (0: none)
  double torque_noise_sigma_nm = 0.0;
  double torque_quantum_nm = 0.0;
};

struct RobotModel {
  std::string file;
  std::string name;
  std::array<AxisSpec, kAxisCount> axes{};
  HandModel hand;
  ViseMechanics vise;
  ForceSensorModel sensor;
  // LLAMA's parameter table: lower-case names as the thesis writes them in strings
  // ("detect-contact"), values in the unit of what they are compared with (N, in, rad, s).
  std::map<std::string, double> parameters;
  double time_limit_s = 0.5;  // TIME termination: no perceptible motion for this long
  double still_speed = 0.0;   // "perceptible motion" threshold (in/s)

  const AxisSpec& axis(Axis a) const { return axes[static_cast<std::size_t>(a)]; }
  AxisSpec& axis(Axis a) { return axes[static_cast<std::size_t>(a)]; }
  bool HasAxis(Axis a) const { return axis(a).present; }
  // The parameter's value, or nothing when the table does not hold it.
  std::optional<double> Parameter(std::string_view lower_name) const;
};

}  // namespace lama
