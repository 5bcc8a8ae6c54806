#pragma once
// A point-to-point motion of one axis: the trapezoidal velocity profile the Little Robot's servos
// follow (thesis V.1.3: "all the axes are independently servoed to their position or force
// destinations"), from rest to rest, limited by the axis's speed and acceleration (robot file).

namespace lama {

class AxisProfile {
 public:
  AxisProfile() = default;
  // From `start` to `target` (in or rad) with top speed `speed` and acceleration `accel` (> 0).
  AxisProfile(double start, double target, double speed, double accel);

  double Position(double t) const;  // t: seconds since the start
  double Velocity(double t) const;
  double duration() const { return duration_; }
  double target() const { return target_; }

 private:
  double start_ = 0.0;
  double target_ = 0.0;
  double sign_ = 1.0;
  double accel_ = 1.0;
  double peak_ = 0.0;     // top speed reached
  double t_accel_ = 0.0;  // duration of the acceleration (and of the deceleration)
  double duration_ = 0.0;
};

}  // namespace lama
