#include "robots/axis_profile.h"

#include <algorithm>
#include <cmath>

namespace lama {

AxisProfile::AxisProfile(double start, double target, double speed, double accel)
    : start_(start), target_(target), sign_(target >= start ? 1.0 : -1.0), accel_(accel) {
  const double d = std::abs(target - start);
  if (d == 0.0 || speed <= 0.0 || accel <= 0.0) return;
  if (d <= speed * speed / accel) {  // triangular: never reaches top speed
    t_accel_ = std::sqrt(d / accel);
    peak_ = accel * t_accel_;
    duration_ = 2.0 * t_accel_;
  } else {
    t_accel_ = speed / accel;
    peak_ = speed;
    duration_ = 2.0 * t_accel_ + (d - speed * t_accel_) / speed;
  }
}

double AxisProfile::Position(double t) const {
  if (t >= duration_) return target_;
  if (t <= 0.0) return start_;
  double s;
  if (t < t_accel_) {
    s = 0.5 * accel_ * t * t;
  } else if (t <= duration_ - t_accel_) {
    s = 0.5 * accel_ * t_accel_ * t_accel_ + peak_ * (t - t_accel_);
  } else {
    const double r = duration_ - t;
    s = std::abs(target_ - start_) - 0.5 * accel_ * r * r;
  }
  return start_ + sign_ * s;
}

double AxisProfile::Velocity(double t) const {
  if (t <= 0.0 || t >= duration_) return 0.0;
  if (t < t_accel_) return sign_ * accel_ * t;
  if (t <= duration_ - t_accel_) return sign_ * peak_;
  return sign_ * accel_ * (duration_ - t);
}

}  // namespace lama
