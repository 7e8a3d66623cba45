// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/sample_buffer.h"

#include <algorithm>
#include <cmath>

namespace soilbin_twin::fusion {

SampleBuffer::SampleBuffer(const InputConfig& config) : config_(config) {}

void SampleBuffer::clear() {
  samples_.clear();
  stats_ = InputStats{};
  newest_time_s_ = 0.0;
}

SampleStatus SampleBuffer::add(const ImuMeasurement& s) {
  ++stats_.received;
  if (!std::isfinite(s.time_s) || !s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) {
    ++stats_.non_finite;
    return SampleStatus::kRejectedNonFinite;
  }
  if (s.accel_mps2.norm() > config_.max_plausible_accel_mps2 ||
      s.gyro_radps.norm() > config_.max_plausible_gyro_radps) {
    ++stats_.implausible;
    return SampleStatus::kRejectedImplausible;
  }
  if (!samples_.empty()) {
    if (s.time_s < newest_time_s_ - config_.reorder_window_s) {
      ++stats_.clock_jumps;
      return SampleStatus::kRejectedClockJump;
    }
    if (s.time_s < samples_.back().time_s) ++stats_.out_of_order;
  }
  if (samples_.empty() || s.time_s > newest_time_s_) newest_time_s_ = s.time_s;
  samples_.push_back(s);
  if (samples_.back().mag_valid && !samples_.back().mag_tesla.allFinite())
    samples_.back().mag_valid = false;  // keep the inertial part, drop the bad field
  return SampleStatus::kAccepted;
}

std::vector<ImuMeasurement> SampleBuffer::sorted(InputStats* stats) const {
  InputStats st = stats_;
  std::vector<ImuMeasurement> in = samples_;
  std::stable_sort(in.begin(), in.end(), [](const ImuMeasurement& a, const ImuMeasurement& b) {
    return a.time_s < b.time_s;
  });
  // 1. Exact copies (same stamp and same values, e.g. a message recorded twice) are dropped.
  std::vector<ImuMeasurement> uniq;
  uniq.reserve(in.size());
  for (const auto& m : in) {
    bool copy = false;
    for (std::size_t b = uniq.size(); b-- > 0 && uniq[b].time_s == m.time_s;)
      if (uniq[b].accel_mps2 == m.accel_mps2 && uniq[b].gyro_radps == m.gyro_radps) copy = true;
    if (copy) {
      ++st.duplicates;
      continue;
    }
    uniq.push_back(m);
  }
  // 2. A run of m different samples sharing one stamp t (a driver that stamps late) is spread
  //    evenly over the step to the next stamp: t + j (t_next - t) / m. A run at the end of the
  //    recording, or before a gap, is spread with the median step instead.
  std::vector<double> steps;
  for (std::size_t k = 1; k < uniq.size(); ++k)
    if (uniq[k].time_s > uniq[k - 1].time_s) steps.push_back(uniq[k].time_s - uniq[k - 1].time_s);
  double median_step = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                     steps.end());
    median_step = steps[steps.size() / 2];
  }
  std::vector<ImuMeasurement> out;
  out.reserve(uniq.size());
  std::size_t i = 0;
  while (i < uniq.size()) {
    std::size_t j = i + 1;
    while (j < uniq.size() && uniq[j].time_s == uniq[i].time_s) ++j;
    const std::size_t m = j - i;
    double step = median_step;
    if (j < uniq.size() && uniq[j].time_s - uniq[i].time_s <= config_.max_gap_s)
      step = uniq[j].time_s - uniq[i].time_s;
    if (m > 1) {
      st.restamped += m - 1;
      // Keep the spread inside the step to the next sample so the order is preserved.
      if (j < uniq.size()) step = std::min(step, uniq[j].time_s - uniq[i].time_s);
    }
    for (std::size_t k = i; k < j; ++k) {
      ImuMeasurement s = uniq[k];
      s.time_s = uniq[i].time_s + static_cast<double>(k - i) * step / static_cast<double>(m);
      // Saturation from values: any axis at or beyond the configured fraction of full scale.
      if (config_.accel_range_mps2 > 0.0 &&
          s.accel_mps2.cwiseAbs().maxCoeff() >= config_.saturation_fraction * config_.accel_range_mps2)
        s.accel_saturated = true;
      if (config_.gyro_range_radps > 0.0 &&
          s.gyro_radps.cwiseAbs().maxCoeff() >= config_.saturation_fraction * config_.gyro_range_radps)
        s.gyro_saturated = true;
      if (s.accel_saturated) ++st.accel_saturated;
      if (s.gyro_saturated) ++st.gyro_saturated;
      if (!out.empty()) {
        const double d = s.time_s - out.back().time_s;
        st.max_step_s = std::max(st.max_step_s, d);
        if (d > config_.max_gap_s) ++st.gaps;
      }
      out.push_back(s);
    }
    i = j;
  }
  st.used = out.size();
  if (stats) *stats = st;
  return out;
}

}  // namespace soilbin_twin::fusion
