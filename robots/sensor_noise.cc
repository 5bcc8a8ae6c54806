#include "robots/sensor_noise.h"

#include <algorithm>
#include <cmath>

namespace lama {

double Quantize(double x, double quantum) {
  return quantum > 0 ? std::round(x / quantum) * quantum : x;
}

SensorNoise::SensorNoise(const ForceSensorModel& model, std::uint64_t run_seed, bool enabled)
    : model_(model), enabled_(enabled), stream_(run_seed, "sensor") {
  RandomStream bias_stream(run_seed, "sensor-bias");
  if (enabled_) {
    bias_.x = bias_stream.Uniform(-model.force_bias_n, model.force_bias_n);
    bias_.y = bias_stream.Uniform(-model.force_bias_n, model.force_bias_n);
    bias_.z = bias_stream.Uniform(-model.force_bias_n, model.force_bias_n);
  }
}

ForceReading SensorNoise::Sample(const ForceReading& f) {
  auto force = [&](double v, double bias) {
    if (enabled_) v += bias + model_.force_noise_sigma_n * stream_.Gaussian();
    v = Quantize(v, model_.force_quantum_n);
    const double range = model_.force_range_n;
    return range > 0 ? std::clamp(v, -range, range) : v;
  };
  ForceReading out;
  out.x = force(f.x, bias_.x);
  out.y = force(f.y, bias_.y);
  out.z = force(f.z, bias_.z);
  double r = f.r;
  if (enabled_) r += model_.torque_noise_sigma_nm * stream_.Gaussian();
  r = Quantize(r, model_.torque_quantum_nm);
  const double range = model_.torque_range_nm;
  out.r = range > 0 ? std::clamp(r, -range, range) : r;
  return out;
}

}  // namespace lama
