// SPDX-License-Identifier: MIT
#include "soilbin_twin/sensors/imu_model.h"

#include <cmath>

namespace soilbin_twin::sensors {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

ImuModelConfig ImuModelConfig::load(const core::ConfigNode& n) {
  using core::Range;
  ImuModelConfig c;
  c.rate_hz = n.number("rate_hz", c.rate_hz, Range::closed(1.0, 10000.0));
  c.accel_range_mps2 = n.number("accel_range_mps2", c.accel_range_mps2, Range::closed(1.0, 2000.0));
  c.accel_lsb_mps2 = n.number("accel_lsb_mps2", c.accel_lsb_mps2, Range::closed(1e-6, 1.0));
  c.accel_noise_density_mps2_per_sqrt_hz = n.number(
      "accel_noise_density_mps2_per_sqrt_hz", c.accel_noise_density_mps2_per_sqrt_hz,
      Range::closed(0.0, 1.0));
  c.accel_bias_std_mps2 = n.number("accel_bias_std_mps2", c.accel_bias_std_mps2, Range::closed(0.0, 5.0));
  c.accel_bias_walk_mps2_per_sqrt_s = n.number(
      "accel_bias_walk_mps2_per_sqrt_s", c.accel_bias_walk_mps2_per_sqrt_s, Range::closed(0.0, 1.0));
  c.accel_scale_error_std = n.number("accel_scale_error_std", c.accel_scale_error_std, Range::closed(0.0, 0.2));
  c.gyro_range_dps = n.number("gyro_range_dps", c.gyro_range_dps, Range::closed(1.0, 5000.0));
  c.gyro_lsb_radps = n.number("gyro_lsb_radps", c.gyro_lsb_radps, Range::closed(1e-7, 1.0));
  c.gyro_noise_density_dps_per_sqrt_hz = n.number(
      "gyro_noise_density_dps_per_sqrt_hz", c.gyro_noise_density_dps_per_sqrt_hz, Range::closed(0.0, 10.0));
  c.gyro_bias_std_dps = n.number("gyro_bias_std_dps", c.gyro_bias_std_dps, Range::closed(0.0, 100.0));
  c.gyro_bias_walk_dps_per_sqrt_s = n.number(
      "gyro_bias_walk_dps_per_sqrt_s", c.gyro_bias_walk_dps_per_sqrt_s, Range::closed(0.0, 10.0));
  c.gyro_scale_error_std = n.number("gyro_scale_error_std", c.gyro_scale_error_std, Range::closed(0.0, 0.2));
  c.mag_enabled = n.boolean("mag_enabled", c.mag_enabled);
  c.mag_range_tesla = n.number("mag_range_tesla", c.mag_range_tesla, Range::closed(1e-6, 1.0));
  c.mag_lsb_tesla = n.number("mag_lsb_tesla", c.mag_lsb_tesla, Range::closed(1e-12, 1e-3));
  c.mag_noise_std_tesla = n.number("mag_noise_std_tesla", c.mag_noise_std_tesla, Range::closed(0.0, 1e-3));
  for (const auto& p : c.validate()) throw n.error("", p);
  return c;
}

std::vector<std::string> ImuModelConfig::validate() const {
  std::vector<std::string> problems;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) problems.push_back(what);
  };
  check(rate_hz > 0.0, "rate_hz must be > 0");
  check(accel_lsb_mps2 > 0.0 && accel_range_mps2 > accel_lsb_mps2,
        "accel_range_mps2 must exceed accel_lsb_mps2 (> 0)");
  check(gyro_lsb_radps > 0.0 && gyro_range_dps * kDegToRad > gyro_lsb_radps,
        "gyro_range_dps must exceed gyro_lsb_radps (> 0)");
  check(mag_lsb_tesla > 0.0 && mag_range_tesla > mag_lsb_tesla,
        "mag_range_tesla must exceed mag_lsb_tesla (> 0)");
  check(accel_range_mps2 / accel_lsb_mps2 < 2.0e9 && gyro_range_dps * kDegToRad / gyro_lsb_radps < 2.0e9 &&
            mag_range_tesla / mag_lsb_tesla < 2.0e9,
        "range/lsb must fit a 32-bit count");
  check(accel_noise_density_mps2_per_sqrt_hz >= 0 && gyro_noise_density_dps_per_sqrt_hz >= 0 &&
            mag_noise_std_tesla >= 0 && accel_bias_std_mps2 >= 0 && gyro_bias_std_dps >= 0 &&
            accel_bias_walk_mps2_per_sqrt_s >= 0 && gyro_bias_walk_dps_per_sqrt_s >= 0 &&
            accel_scale_error_std >= 0 && gyro_scale_error_std >= 0,
        "noise, bias and scale-error values must be >= 0");
  return problems;
}

ImuModel::ImuModel(const ImuModelConfig& config, uint64_t seed) : config_(config), rng_(seed) {
  auto problems = config_.validate();
  if (!problems.empty()) throw core::ConfigError("ImuModelConfig: " + problems.front());
  for (int i = 0; i < 3; ++i) {
    accel_bias_mps2_[i] = config_.accel_bias_std_mps2 * normal_(rng_);
    gyro_bias_radps_[i] = config_.gyro_bias_std_dps * kDegToRad * normal_(rng_);
    accel_scale_[i] = 1.0 + config_.accel_scale_error_std * normal_(rng_);
    gyro_scale_[i] = 1.0 + config_.gyro_scale_error_std * normal_(rng_);
  }
}

int32_t ImuModel::quantise(double value, double lsb, double range, bool& saturated) const {
  const double full_scale_counts = std::floor(range / lsb);
  double counts = std::round(value / lsb);
  if (!(counts < full_scale_counts)) {  // also catches NaN
    counts = full_scale_counts;
    saturated = true;
  } else if (counts <= -full_scale_counts) {
    counts = -full_scale_counts;
    saturated = true;
  }
  return static_cast<int32_t>(counts);
}

ImuRawSample ImuModel::measure(double time_s, const Eigen::Vector3d& specific_force_mps2,
                               const Eigen::Vector3d& angular_rate_radps,
                               const Eigen::Vector3d& mag_field_tesla) {
  const double dt = 1.0 / config_.rate_hz;
  const double band = std::sqrt(config_.rate_hz / 2.0);
  const double accel_sigma = config_.accel_noise_density_mps2_per_sqrt_hz * band;
  const double gyro_sigma = config_.gyro_noise_density_dps_per_sqrt_hz * kDegToRad * band;
  ImuRawSample raw;
  raw.device_time_us = static_cast<int64_t>(std::llround(time_s * 1e6));
  raw.sequence = sequence_++;
  bool accel_sat = false, gyro_sat = false, mag_sat = false;
  for (int i = 0; i < 3; ++i) {
    accel_bias_mps2_[i] += config_.accel_bias_walk_mps2_per_sqrt_s * std::sqrt(dt) * normal_(rng_);
    gyro_bias_radps_[i] +=
        config_.gyro_bias_walk_dps_per_sqrt_s * kDegToRad * std::sqrt(dt) * normal_(rng_);
    const double a = accel_scale_[i] * specific_force_mps2[i] + accel_bias_mps2_[i] +
                     accel_sigma * normal_(rng_);
    const double w = gyro_scale_[i] * angular_rate_radps[i] + gyro_bias_radps_[i] +
                     gyro_sigma * normal_(rng_);
    raw.accel_counts[i] = quantise(a, config_.accel_lsb_mps2, config_.accel_range_mps2, accel_sat);
    raw.gyro_counts[i] =
        quantise(w, config_.gyro_lsb_radps, config_.gyro_range_dps * kDegToRad, gyro_sat);
    if (config_.mag_enabled) {
      const double m = mag_field_tesla[i] + config_.mag_noise_std_tesla * normal_(rng_);
      raw.mag_counts[i] = quantise(m, config_.mag_lsb_tesla, config_.mag_range_tesla, mag_sat);
    }
  }
  raw.flags = (accel_sat ? kAccelSaturated : 0) | (gyro_sat ? kGyroSaturated : 0) |
              (config_.mag_enabled ? kMagValid : 0) | (mag_sat ? kMagSaturated : 0);
  return raw;
}

ImuSample ImuModel::toSI(const ImuRawSample& raw) const {
  ImuSample s;
  s.time_s = raw.device_time_us * 1e-6;
  const double full_accel = std::floor(config_.accel_range_mps2 / config_.accel_lsb_mps2);
  const double full_gyro = std::floor(config_.gyro_range_dps * kDegToRad / config_.gyro_lsb_radps);
  bool accel_at_limit = false, gyro_at_limit = false;
  for (int i = 0; i < 3; ++i) {
    s.accel_mps2[i] = raw.accel_counts[i] * config_.accel_lsb_mps2;
    s.gyro_radps[i] = raw.gyro_counts[i] * config_.gyro_lsb_radps;
    s.mag_tesla[i] = raw.mag_counts[i] * config_.mag_lsb_tesla;
    accel_at_limit |= std::abs(raw.accel_counts[i]) >= full_accel;
    gyro_at_limit |= std::abs(raw.gyro_counts[i]) >= full_gyro;
  }
  s.accel_saturated = (raw.flags & kAccelSaturated) || accel_at_limit;
  s.gyro_saturated = (raw.flags & kGyroSaturated) || gyro_at_limit;
  s.mag_valid = (raw.flags & kMagValid) && !(raw.flags & kMagSaturated);
  return s;
}

}  // namespace soilbin_twin::sensors
