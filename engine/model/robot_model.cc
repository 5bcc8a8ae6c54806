#include "engine/model/robot_model.h"

#include <cctype>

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

std::optional<double> RobotModel::Parameter(std::string_view lower_name) const {
  auto it = parameters.find(std::string(lower_name));
  if (it == parameters.end()) return std::nullopt;
  return it->second;
}

}  // namespace lama
