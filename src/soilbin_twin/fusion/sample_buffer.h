// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion {

/// What SampleBuffer::add() did with a sample.
enum class SampleStatus {
  kAccepted,            ///< stored (it may still be merged with a duplicate stamp later)
  kRejectedNonFinite,   ///< a NaN or infinite time, acceleration or rate
  kRejectedImplausible, ///< finite but beyond InputConfig::max_plausible_*
  kRejectedClockJump,   ///< older than the newest sample by more than reorder_window_s
};

/// Counts of what the input checks found; the fusion turns them into quality flags.
struct InputStats {
  std::size_t received = 0;         ///< samples offered to add()
  std::size_t non_finite = 0;       ///< rejected: NaN or infinite values
  std::size_t implausible = 0;      ///< rejected: impossible magnitudes
  std::size_t clock_jumps = 0;      ///< rejected: stamp far in the past
  std::size_t out_of_order = 0;     ///< accepted but older than their predecessor (re-sorted)
  std::size_t duplicates = 0;       ///< exact copies (same stamp and values) dropped
  std::size_t restamped = 0;        ///< different samples sharing a stamp, spread in time
  std::size_t gaps = 0;             ///< steps longer than InputConfig::max_gap_s
  double max_step_s = 0.0;          ///< longest step between used samples [s]
  std::size_t accel_saturated = 0;  ///< used samples with an accelerometer axis saturated
  std::size_t gyro_saturated = 0;   ///< used samples with a gyroscope axis saturated
  std::size_t used = 0;             ///< samples after sorting and merging
};

/// Collects samples one by one (live, in arrival order) and hands them back time-sorted:
/// exact copies are dropped, different samples that share a stamp are spread evenly over the
/// step to the next stamp (x-io short_walk.csv has 205 such stamps), and saturation is marked
/// from the configured full scale as well as from the driver's flags.
class SampleBuffer {
 public:
  /// Checks use `config` (full scales, plausibility limits, reorder window, gap length).
  explicit SampleBuffer(const InputConfig& config);

  /// Check and store one sample; never throws for bad data (the status says why).
  SampleStatus add(const ImuMeasurement& sample);
  /// Samples stored so far (before merging).
  std::size_t size() const { return samples_.size(); }
  /// Forget every sample and count.
  void clear();

  /// Time-sorted samples, copies dropped, shared stamps spread; fills `stats` when given.
  std::vector<ImuMeasurement> sorted(InputStats* stats = nullptr) const;
  /// Counts of add() so far (rejections, reordering); sorted() adds the rest.
  const InputStats& rejectionStats() const { return stats_; }

 private:
  InputConfig config_;
  std::vector<ImuMeasurement> samples_;
  InputStats stats_;
  double newest_time_s_ = 0.0;
};

}  // namespace soilbin_twin::fusion
