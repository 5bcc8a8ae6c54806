#pragma once
// The force-sensing wrist's noise model (thesis I.1; docs/robots.md "Sensor"): the physics gives
// the true wrench; a reading adds a per-run bias (drawn once, uniform in [-force_bias, force_bias]
// per force channel; the model has no torque bias), gaussian noise drawn anew every sample
// (force_sigma, torque_sigma), rounds to the quantum (force_quantum, torque_quantum) and saturates
// at the ranges. Disabled, it only rounds and saturates (the instrument's resolution and range are
// not noise).

#include <cstdint>

#include "engine/model/robot_model.h"
#include "robots/random_streams.h"
#include "robots/robot.h"

namespace lama {

class SensorNoise {
 public:
  SensorNoise(const ForceSensorModel& model, std::uint64_t run_seed, bool enabled);

  // One sample of the sensor for the true wrench `f`.
  ForceReading Sample(const ForceReading& f);
  const ForceReading& bias() const { return bias_; }
  const ForceSensorModel& model() const { return model_; }
  bool enabled() const { return enabled_; }

 private:
  ForceSensorModel model_;
  bool enabled_;
  RandomStream stream_;
  ForceReading bias_;
};

// x rounded to a multiple of `quantum` (unchanged when quantum is 0).
double Quantize(double x, double quantum);

}  // namespace lama
