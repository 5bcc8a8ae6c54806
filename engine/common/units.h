#pragma once
// Units. Every length inside LAMA is in inches (the thesis's unit) and every angle in radians;
// forces are newtons, masses kilograms, times seconds. Conversions happen only when reading files
// (`units: mm`, `7.5 mm`, `90 deg`) and at the physics boundary (engine/physics).

#include <numbers>

namespace lama {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMmPerInch = 25.4;
inline constexpr double kMetersPerInch = 0.0254;
inline constexpr double kCubicCmPerCubicInch = 16.387064;
inline constexpr double kStandardGravity = 9.80665;  // m/s^2: a mass's weight in N per kg

constexpr double Degrees(double deg) { return deg * kPi / 180.0; }
constexpr double ToDegrees(double rad) { return rad * 180.0 / kPi; }
constexpr double Millimeters(double mm) { return mm / kMmPerInch; }

}  // namespace lama
