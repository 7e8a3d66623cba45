// SPDX-License-Identifier: MIT
#include "soilbin_twin/sensors/strain_gauge_model.h"

#include <cmath>
#include <stdexcept>

namespace soilbin_twin::sensors {

StrainGaugeConfig StrainGaugeConfig::load(const core::ConfigNode& n) {
  using core::Range;
  StrainGaugeConfig c;
  c.gain_n_per_count = n.number("gain_n_per_count", Range{0.0, 1.0e6, true, false});
  c.offset_counts = n.number("offset_counts", Range::closed(-2.0e9, 2.0e9));
  c.adc_bits = static_cast<int>(n.integer("adc_bits", c.adc_bits, Range::closed(8, 32)));
  c.noise_std_n = n.number("noise_std_n", c.noise_std_n, Range::closed(0.0, 1.0e4));
  for (const auto& p : c.validate()) throw n.error("", p);
  return c;
}

std::vector<std::string> StrainGaugeConfig::validate() const {
  std::vector<std::string> problems;
  if (!(gain_n_per_count > 0.0)) problems.push_back("gain_n_per_count must be > 0");
  if (adc_bits < 8 || adc_bits > 32) problems.push_back("adc_bits must be in [8, 32]");
  else if (offset_counts < minCounts() || offset_counts > maxCounts())
    problems.push_back("offset_counts lies outside the ADC range");
  if (!(noise_std_n >= 0.0)) problems.push_back("noise_std_n must be >= 0");
  return problems;
}

StrainGaugeModel::StrainGaugeModel(const StrainGaugeConfig& config, uint64_t seed)
    : config_(config), rng_(seed) {
  auto problems = config_.validate();
  if (!problems.empty()) throw core::ConfigError("StrainGaugeConfig: " + problems.front());
}

int32_t StrainGaugeModel::measure(double force_n) {
  const double noisy = force_n + config_.noise_std_n * normal_(rng_);
  double counts = std::round(config_.offset_counts + noisy / config_.gain_n_per_count);
  if (!(counts >= static_cast<double>(config_.minCounts())))  // also NaN
    counts = static_cast<double>(std::isnan(counts) ? config_.maxCounts() : config_.minCounts());
  if (counts > static_cast<double>(config_.maxCounts()))
    counts = static_cast<double>(config_.maxCounts());
  return static_cast<int32_t>(counts);
}

GaugeReading StrainGaugeModel::toSI(int32_t counts) const {
  GaugeReading r;
  r.saturated = counts >= config_.maxCounts() || counts <= config_.minCounts();
  r.force_n = config_.gain_n_per_count * (counts - config_.offset_counts) - tare_n_;
  return r;
}

void StrainGaugeModel::tare(const std::vector<int32_t>& samples) {
  if (samples.empty()) throw std::invalid_argument("strain gauge tare: no samples in the tare window");
  double sum = 0.0;
  for (int32_t c : samples) sum += config_.gain_n_per_count * (c - config_.offset_counts);
  tare_n_ = sum / static_cast<double>(samples.size());
}

}  // namespace soilbin_twin::sensors
