#include "engine/model/robot_model.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "engine/geometry/part.h"

namespace lama {

std::string_view ToString(Axis axis) {
  switch (axis) {
    case Axis::kX:
      return "X";
    case Axis::kY:
      return "Y";
    case Axis::kZ:
      return "Z";
    case Axis::kRX:
      return "RX";
    case Axis::kRY:
      return "RY";
    case Axis::kRZ:
      return "RZ";
    case Axis::kG:
      return "G";
    case Axis::kVRX:
      return "VRX";
    case Axis::kVRY:
      return "VRY";
    case Axis::kVRZ:
      return "VRZ";
    case Axis::kVG:
      return "VG";
  }
  return "?";
}

std::optional<Axis> AxisFromString(std::string_view name) {
  std::string n(name);
  for (char& c : n) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (n == "R") return Axis::kRZ;
  for (int i = 0; i < kAxisCount; ++i) {
    if (ToString(static_cast<Axis>(i)) == n) return static_cast<Axis>(i);
  }
  return std::nullopt;
}

bool IsRotary(Axis axis) {
  switch (axis) {
    case Axis::kRX:
    case Axis::kRY:
    case Axis::kRZ:
    case Axis::kVRX:
    case Axis::kVRY:
    case Axis::kVRZ:
      return true;
    default:
      return false;
  }
}

RigidTransform HandModel::X_H_finger(int side, double g) const {
  const double s = side > 0 ? 1.0 : -1.0;
  return RigidTransform(
      Eigen::Vector3d(s * (g / 2 + finger_size.x() / 2), 0.0, finger_size.z() / 2));
}

RigidTransform HandModel::X_H_wrist() const {
  return RigidTransform(Eigen::Vector3d(0, 0, finger_size.z() + wrist_size.z() / 2));
}

double FingerPatch::width() const { return std::max(y1 - y0, 1e-3); }
double FingerPatch::height() const { return std::max(z1 - z0, 1e-3); }
Eigen::Vector3d FingerPatch::center_H() const {
  return Eigen::Vector3d(0.0, (y0 + y1) / 2, (z0 + z1) / 2);
}
double FingerPatch::TurningTorque(double mu, double grip_force_n) const {
  return 2.0 * mu * grip_force_n * (width() + height()) / 6.0;
}

FingerPatch FingerPatchOf(const HandModel& hand, const Part& part, const RigidTransform& X_HP) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Component& c : part.components) {
    if (c.primitive.is_hole()) continue;
    const Eigen::Vector3d h = c.primitive.HalfExtents();
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p_C(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(),
                                i & 4 ? h.z() : -h.z());
      const Eigen::Vector3d p_H = X_HP * (c.X_PC * p_C);
      lo = lo.cwiseMin(p_H);
      hi = hi.cwiseMax(p_H);
    }
  }
  FingerPatch f;
  f.lo_H = lo;
  f.hi_H = hi;
  f.y0 = std::max(lo.y(), -hand.finger_size.y() / 2);
  f.y1 = std::min(hi.y(), hand.finger_size.y() / 2);
  f.z0 = std::max(lo.z(), 0.0);
  f.z1 = std::min(hi.z(), hand.finger_size.z());
  return f;
}

std::optional<double> RobotModel::Parameter(std::string_view lower_name) const {
  auto it = parameters.find(std::string(lower_name));
  if (it == parameters.end()) return std::nullopt;
  return it->second;
}

}  // namespace lama
