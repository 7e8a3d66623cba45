// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin_twin/sensors/imu_model.h"

namespace soilbin_twin::sensors {
namespace {

ImuModelConfig noiseless() {
  ImuModelConfig c;
  c.accel_noise_density_mps2_per_sqrt_hz = c.accel_bias_std_mps2 = c.accel_bias_walk_mps2_per_sqrt_s = 0.0;
  c.accel_scale_error_std = c.gyro_noise_density_dps_per_sqrt_hz = c.gyro_bias_std_dps = 0.0;
  c.gyro_bias_walk_dps_per_sqrt_s = c.gyro_scale_error_std = 0.0;
  return c;
}

TEST(ImuModel, NoiselessRoundTripIsWithinHalfAnLsb) {
  ImuModel m(noiseless(), 1);
  const Eigen::Vector3d f(0.123, -4.567, 9.80665), w(0.01, -0.5, 1.2);
  const auto si = m.toSI(m.measure(0.0, f, w, Eigen::Vector3d::Zero()));
  EXPECT_LE((si.accel_mps2 - f).cwiseAbs().maxCoeff(), 0.5 * 9.80665e-3 + 1e-12);
  EXPECT_LE((si.gyro_radps - w).cwiseAbs().maxCoeff(), 0.5 / 900.0 + 1e-12);
  EXPECT_FALSE(si.accel_saturated);
  EXPECT_FALSE(si.mag_valid);  // magnetometer off by default
}

TEST(ImuModel, PaperRangesSaturateAndFlag) {
  ImuModel m(noiseless(), 1);
  const auto raw = m.measure(0.0, Eigen::Vector3d(25.0, 0, 0), Eigen::Vector3d(0, 0, 3.0), Eigen::Vector3d::Zero());
  EXPECT_TRUE(raw.flags & kAccelSaturated);
  EXPECT_TRUE(raw.flags & kGyroSaturated);  // 3 rad/s > 125 deg/s
  const auto si = m.toSI(raw);
  EXPECT_TRUE(si.accel_saturated && si.gyro_saturated);
  EXPECT_NEAR(si.accel_mps2.x(), 19.62, 0.01);
  EXPECT_EQ(m.measure(0.0, Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).flags & kAccelSaturated,
            kAccelSaturated);  // NaN never passes as a good value
}

TEST(ImuModel, WhiteNoiseMatchesTheDensity) {
  ImuModelConfig c = noiseless();
  c.accel_noise_density_mps2_per_sqrt_hz = 1.47e-3;
  c.accel_lsb_mps2 = 1e-5;  // fine quantisation so that the noise is measured, not the LSB
  ImuModel m(c, 3);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double a = m.toSI(m.measure(k / 150.0, Eigen::Vector3d(0, 0, 9.81), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero())).accel_mps2.z();
    sum += a;
    sum2 += a * a;
  }
  const double var = sum2 / n - (sum / n) * (sum / n);
  const double expected = 1.47e-3 * std::sqrt(150.0 / 2.0);
  EXPECT_NEAR(std::sqrt(var), expected, 0.03 * expected);
}

TEST(ImuModel, BiasIsFixedPerSeedAndDiffersBetweenSeeds) {
  ImuModelConfig c;
  ImuModel a(c, 5), b(c, 5), d(c, 6);
  EXPECT_TRUE(a.gyroBias().isApprox(b.gyroBias()));
  EXPECT_FALSE(a.gyroBias().isApprox(d.gyroBias()));
  EXPECT_LT(a.gyroBias().norm(), 5.0 * 0.3 * M_PI / 180.0 * std::sqrt(3.0));
}

TEST(ImuModelConfig, LoadsOptionalKeysAndRejectsBadOnes) {
  auto ok = core::ConfigNode::loadString("imu: {rate_hz: 200.0, mag_enabled: true}\n", "imu.yaml");
  const auto c = ImuModelConfig::load(ok.child("imu"));
  EXPECT_DOUBLE_EQ(c.rate_hz, 200.0);
  EXPECT_TRUE(c.mag_enabled);
  EXPECT_DOUBLE_EQ(c.accel_range_mps2, 19.62);
  auto bad = core::ConfigNode::loadString("imu: {rate_hz: -5}\n", "imu.yaml");
  EXPECT_THROW(ImuModelConfig::load(bad.child("imu")), core::ConfigError);
  auto tiny = core::ConfigNode::loadString("imu: {accel_range_mps2: 1.0, accel_lsb_mps2: 1.0}\n", "imu.yaml");
  EXPECT_THROW(ImuModelConfig::load(tiny.child("imu")), core::ConfigError);
}

}  // namespace
}  // namespace soilbin_twin::sensors
