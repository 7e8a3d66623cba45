// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/device_clock_mapper.h"

#include <algorithm>
#include <cmath>

namespace soilbin_twin::core {

ClockMapperConfig ClockMapperConfig::load(const ConfigNode& n) {
  ClockMapperConfig c;
  c.window_s = n.number("window_s", c.window_s, Range{0.0, 600.0, true, false});
  c.warmup_s = n.number("warmup_s", c.warmup_s, Range::closed(0.0, 600.0));
  c.max_slew = n.number("max_slew", c.max_slew, Range{0.0, 0.1, true, false});
  c.jump_threshold_s = n.number("jump_threshold_s", c.jump_threshold_s, Range{0.0, 1e6, true, false});
  c.jump_confirm_samples =
      static_cast<int>(n.integer("jump_confirm_samples", c.jump_confirm_samples, Range::closed(1, 1000)));
  return c;
}

std::vector<std::string> ClockMapperConfig::validate() const {
  std::vector<std::string> p;
  if (!(window_s > 0)) p.push_back("window_s must be > 0");
  if (!(max_slew > 0)) p.push_back("max_slew must be > 0");
  if (!(jump_threshold_s > 0)) p.push_back("jump_threshold_s must be > 0");
  if (jump_confirm_samples < 1) p.push_back("jump_confirm_samples must be >= 1");
  return p;
}

DeviceClockMapper::DeviceClockMapper(const ClockMapperConfig& config) : config_(config) {
  auto p = config_.validate();
  if (!p.empty()) throw ConfigError("ClockMapperConfig: " + p.front());
}

void DeviceClockMapper::reset(double device_s, double observed_offset_s) {
  window_.clear();
  window_.emplace_back(device_s, observed_offset_s);
  offset_s_ = observed_offset_s;
  start_device_s_ = device_s;
  last_device_s_ = device_s;
  jump_candidates_ = 0;
  initialised_ = true;
}

double DeviceClockMapper::update(int64_t device_time_us, double host_receive_time_s) {
  const double device_s = device_time_us * 1e-6;
  const double observed = host_receive_time_s - device_s;
  if (!initialised_) {
    reset(device_s, observed);
    return device_s + offset_s_;
  }
  // A clock jump shows as a large persistent change of the observed offset, or as the
  // device clock running backwards.
  const bool jump_like = std::fabs(observed - offset_s_) > config_.jump_threshold_s ||
                         device_s < last_device_s_ - config_.jump_threshold_s;
  if (jump_like) {
    if (++jump_candidates_ >= config_.jump_confirm_samples) {
      ++clock_jumps_;
      reset(device_s, observed);
      return device_s + offset_s_;
    }
    return device_s + offset_s_;  // hold the estimate until the jump is confirmed
  }
  jump_candidates_ = 0;
  if (device_s > last_device_s_) last_device_s_ = device_s;
  window_.emplace_back(device_s, observed);
  while (!window_.empty() && window_.front().first < device_s - config_.window_s)
    window_.pop_front();
  double envelope = observed;
  for (const auto& w : window_) envelope = std::min(envelope, w.second);
  if (device_s - start_device_s_ < config_.warmup_s) {
    offset_s_ = envelope;
  } else {
    const double dt = std::max(0.0, device_s - (window_.size() > 1 ? window_[window_.size() - 2].first : device_s));
    const double max_step = config_.max_slew * std::max(dt, 1e-4);
    offset_s_ += std::clamp(envelope - offset_s_, -max_step, max_step);
  }
  return device_s + offset_s_;
}

double DeviceClockMapper::map(int64_t device_time_us) const {
  return device_time_us * 1e-6 + offset_s_;
}

}  // namespace soilbin_twin::core
