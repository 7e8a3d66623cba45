// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::sensors {

/// Flag bits of ImuRawSample::flags (the same bits travel in the LCM imu_sample_t).
enum ImuFlags : uint8_t {
  kAccelSaturated = 1u << 0,
  kGyroSaturated = 1u << 1,
  kMagValid = 1u << 2,  ///< set only when the magnetometer is enabled
  kMagSaturated = 1u << 3,
};

/// MARG/IMU model of the buried displacement sensor (BNO055-like, as in the paper §2.3:
/// accelerometer ±19.62 m/s² at 1 mg/LSB, gyroscope ±125 °/s at 900 LSB per rad/s,
/// magnetometer 16 LSB/µT, off by default near the steel tool; 150 Hz).
/// Noise densities default to the BNO055 data sheet (accelerometer 150 µg/√Hz,
/// gyroscope 0.014 °/s/√Hz); the white-noise standard deviation per sample is
/// density·sqrt(rate_hz / 2) (one-sided density over the Nyquist band).
struct ImuModelConfig {
  double rate_hz = 150.0;                      ///< sample rate [Hz]
  double accel_range_mps2 = 19.62;             ///< ± full scale [m/s²]
  double accel_lsb_mps2 = 9.80665e-3;          ///< one count [m/s²] (1 mg)
  double accel_noise_density_mps2_per_sqrt_hz = 1.47e-3;  ///< white noise
  double accel_bias_std_mps2 = 0.03;           ///< turn-on bias, per axis (std) [m/s²]
  double accel_bias_walk_mps2_per_sqrt_s = 1.0e-4;  ///< bias random walk
  double accel_scale_error_std = 0.003;        ///< per-axis scale error (std, fraction)
  double gyro_range_dps = 125.0;               ///< ± full scale [°/s]
  double gyro_lsb_radps = 1.0 / 900.0;         ///< one count [rad/s]
  double gyro_noise_density_dps_per_sqrt_hz = 0.014;
  double gyro_bias_std_dps = 0.3;              ///< turn-on bias, per axis (std) [°/s]
  double gyro_bias_walk_dps_per_sqrt_s = 2.0e-3;
  double gyro_scale_error_std = 0.003;
  bool mag_enabled = false;                    ///< magnetometer off by default (paper)
  double mag_range_tesla = 1.3e-3;             ///< ± full scale [T]
  double mag_lsb_tesla = 6.25e-8;              ///< one count [T] (1/16 µT)
  double mag_noise_std_tesla = 3.0e-7;         ///< white noise per sample [T]

  /// Read the keys of an `imu:` map (every key optional; defaults above).
  static ImuModelConfig load(const core::ConfigNode& node);
  /// Every problem found, empty when valid.
  std::vector<std::string> validate() const;
};

/// Raw IMU sample in device counts, as the sensor MCU sends it.
struct ImuRawSample {
  int64_t device_time_us = 0;
  uint32_t sequence = 0;
  std::array<int32_t, 3> accel_counts{};
  std::array<int32_t, 3> gyro_counts{};
  std::array<int32_t, 3> mag_counts{};
  uint8_t flags = 0;
};

/// IMU sample in SI units (sensor frame).
struct ImuSample {
  double time_s = 0.0;
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< specific force [m/s²]
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate [rad/s]
  Eigen::Vector3d mag_tesla = Eigen::Vector3d::Zero();   ///< magnetic field [T]
  bool accel_saturated = false;
  bool gyro_saturated = false;
  bool mag_valid = false;
};

/// Sensor model used in both directions: `measure()` turns the true motion into counts
/// (virtual bin), `toSI()` turns counts into SI with the nominal calibration (driver).
class ImuModel {
 public:
  ImuModel(const ImuModelConfig& config, uint64_t seed);

  /// One sample. Inputs in the sensor frame: specific force f = R_ws^T (a_w − g_w)
  /// [m/s²] (reads +9.81 on the up axis at rest), angular rate [rad/s], field [T].
  /// Successive calls advance the bias random walks by 1 / rate_hz.
  ImuRawSample measure(double time_s, const Eigen::Vector3d& specific_force_mps2,
                       const Eigen::Vector3d& angular_rate_radps,
                       const Eigen::Vector3d& mag_field_tesla);

  /// Counts to SI with the nominal scale (no knowledge of the true bias or scale error).
  ImuSample toSI(const ImuRawSample& raw) const;

  const ImuModelConfig& config() const { return config_; }
  const Eigen::Vector3d& accelBias() const { return accel_bias_mps2_; }
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_radps_; }

 private:
  int32_t quantise(double value, double lsb, double range, bool& saturated) const;

  ImuModelConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d accel_bias_mps2_, gyro_bias_radps_;
  Eigen::Vector3d accel_scale_, gyro_scale_;
  uint32_t sequence_ = 0;
};

}  // namespace soilbin_twin::sensors
