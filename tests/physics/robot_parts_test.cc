// The simulator's small parts: seeded random streams, the sensor's noise model, axis profiles.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "robots/axis_profile.h"
#include "robots/random_streams.h"
#include "robots/sensor_noise.h"

namespace lama {
namespace {

TEST(RandomStreamTest, SameSeedAndPurposeRepeat) {
  RandomStream a(7, "axis-error");
  RandomStream b(7, "axis-error");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, PurposesAndSeedsAreIndependent) {
  RandomStream a(7, "axis-error");
  RandomStream b(7, "sensor");
  RandomStream c(8, "axis-error");
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 100; ++i) {
    seen.insert(a.NextU64());
    seen.insert(b.NextU64());
    seen.insert(c.NextU64());
  }
  EXPECT_EQ(seen.size(), 300u);
}

TEST(RandomStreamTest, Distributions) {
  RandomStream s(1, "test");
  const int n = 40000;
  double sum = 0;
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double g = s.Gaussian();
    sum += g;
    sq += g * g;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sq / n), 1.0, 0.02);
  for (int i = 0; i < 1000; ++i) {
    const double v = s.Uniform(-0.005, 0.005);
    EXPECT_GE(v, -0.005);
    EXPECT_LT(v, 0.005);
  }
}

TEST(QuantizeTest, RoundsToTheStep) {
  EXPECT_DOUBLE_EQ(Quantize(0.0014, 0.001), 0.001);
  EXPECT_DOUBLE_EQ(Quantize(-0.0016, 0.001), -0.002);
  EXPECT_DOUBLE_EQ(Quantize(2.4300000001, 0.001), 2.43);
  EXPECT_DOUBLE_EQ(Quantize(0.123456, 0.0), 0.123456);
}

ForceSensorModel Model() {
  ForceSensorModel m;
  m.force_range_n = 40;
  m.torque_range_nm = 2;
  m.force_noise_sigma_n = 0.02;
  m.force_bias_n = 0.01;
  m.force_quantum_n = 0.005;
  m.torque_noise_sigma_nm = 0.0005;
  m.torque_quantum_nm = 0.0002;
  return m;
}

TEST(SensorNoiseTest, OffOnlyRoundsAndSaturates) {
  SensorNoise s(Model(), 3, false);
  ForceReading f;
  f.x = 1.2341;
  f.y = -55;
  f.z = 0.0;
  f.r = 0.00031;
  const ForceReading r = s.Sample(f);
  EXPECT_DOUBLE_EQ(r.x, 1.235);
  EXPECT_DOUBLE_EQ(r.y, -40.0);
  EXPECT_DOUBLE_EQ(r.z, 0.0);
  EXPECT_NEAR(r.r, 0.0004, 1e-15);
  EXPECT_EQ(s.bias().x, 0.0);
}

TEST(SensorNoiseTest, OnDrawsABiasAndNoise) {
  SensorNoise s(Model(), 3, true);
  EXPECT_LE(std::abs(s.bias().x), 0.01);
  EXPECT_LE(std::abs(s.bias().z), 0.01);
  EXPECT_NE(s.bias().x, s.bias().y);
  const int n = 20000;
  double sum = 0;
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    const double v = s.Sample(ForceReading{}).x;
    EXPECT_NEAR(v / 0.005, std::round(v / 0.005), 1e-9);  // on the quantum's grid
    sum += v;
    sq += v * v;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, s.bias().x, 0.001);
  EXPECT_NEAR(std::sqrt(sq / n - mean * mean), 0.02, 0.001);
  // The same seed gives the same bias and samples; another seed another bias.
  SensorNoise t(Model(), 3, true);
  EXPECT_EQ(t.bias().x, s.bias().x);
  SensorNoise u(Model(), 4, true);
  EXPECT_NE(u.bias().x, s.bias().x);
}

TEST(AxisProfileTest, TrapezoidReachesTopSpeed) {
  const AxisProfile p(0.0, 1.0, 1.0, 5.0);  // 1 in at 1 in/s, 5 in/s^2
  EXPECT_NEAR(p.duration(), 1.0 / 1.0 + 1.0 / 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.Position(0.0), 0.0);
  EXPECT_DOUBLE_EQ(p.Position(p.duration()), 1.0);
  EXPECT_NEAR(p.Velocity(0.5), 1.0, 1e-12);
  EXPECT_NEAR(p.Position(0.1), 0.5 * 5.0 * 0.01, 1e-12);
  double last = 0;
  for (double t = 0; t <= p.duration(); t += 0.001) {
    EXPECT_GE(p.Position(t), last - 1e-15);
    EXPECT_LE(std::abs(p.Velocity(t)), 1.0 + 1e-12);
    last = p.Position(t);
  }
}

TEST(AxisProfileTest, ShortMovesAreTriangularAndBackwardsWorks) {
  const AxisProfile p(2.0, 1.9, 1.0, 5.0);  // 0.1 in: never reaches 1 in/s
  EXPECT_NEAR(p.duration(), 2 * std::sqrt(0.1 / 5.0), 1e-12);
  EXPECT_NEAR(p.Position(p.duration() / 2), 1.95, 1e-12);
  EXPECT_LT(p.Velocity(p.duration() / 2), 0.0);
  EXPECT_DOUBLE_EQ(p.Position(10.0), 1.9);
  const AxisProfile none(1.0, 1.0, 1.0, 5.0);
  EXPECT_EQ(none.duration(), 0.0);
  EXPECT_EQ(none.Position(0.3), 1.0);
}

}  // namespace
}  // namespace lama
