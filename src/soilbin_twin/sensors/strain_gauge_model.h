// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::sensors {

/// Strain-gauge force channel: bridge + amplifier + ADC. Linear calibration
///   F [N] = gain_n_per_count · (counts − offset_counts)
/// (the inverse is used by the virtual bin), amplifier noise referred to force,
/// ADC resolution `adc_bits` (signed two's complement) with saturation at its limits.
struct StrainGaugeConfig {
  double gain_n_per_count = 1.0e-3;  ///< calibration slope [N/count]
  double offset_counts = 0.0;        ///< zero-load reading [counts]
  int adc_bits = 24;                 ///< ADC resolution, signed [bits], 8..32
  double noise_std_n = 0.05;         ///< amplifier white noise referred to force [N]

  static StrainGaugeConfig load(const core::ConfigNode& node);
  std::vector<std::string> validate() const;
  int64_t maxCounts() const { return (int64_t{1} << (adc_bits - 1)) - 1; }
  int64_t minCounts() const { return -(int64_t{1} << (adc_bits - 1)); }
};

/// Result of converting one raw reading.
struct GaugeReading {
  double force_n = 0.0;   ///< calibrated and tared force [N]
  bool saturated = false; ///< the ADC was at a limit: the force is not trustworthy
};

/// Both directions of a strain-gauge channel plus its tare.
class StrainGaugeModel {
 public:
  StrainGaugeModel(const StrainGaugeConfig& config, uint64_t seed);

  /// SI → counts (virtual bin): adds amplifier noise, quantises, saturates.
  int32_t measure(double force_n);
  /// Counts → SI (driver): calibration minus the current tare.
  GaugeReading toSI(int32_t counts) const;

  /// Tare: the mean calibrated force of `samples` becomes the new zero.
  void tare(const std::vector<int32_t>& samples);
  double tareN() const { return tare_n_; }
  const StrainGaugeConfig& config() const { return config_; }

 private:
  StrainGaugeConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double tare_n_ = 0.0;
};

}  // namespace soilbin_twin::sensors
