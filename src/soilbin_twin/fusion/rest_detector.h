// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <vector>

#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion {

/// Half-open run of samples [begin, end) with its first and last stamp.
struct SampleInterval {
  std::size_t begin = 0;  ///< first sample index
  std::size_t end = 0;    ///< one past the last sample index
  double start_s = 0.0;   ///< stamp of the first sample [s]
  double end_s = 0.0;     ///< stamp of the last sample [s]
  double duration() const { return end_s - start_s; }  ///< [s]
  std::size_t size() const { return end - begin; }      ///< sample count
};

/// Finds quiet runs (candidate rests) in time-sorted samples. The statistic follows the
/// stationary tests of VQF and OpenShoe's SHOE detector (docs/FUSION.md §1.5, §1.6), evaluated over
/// a centred window of RestDetectorConfig::window_s with per-sample stamps (irregular steps
/// are fine):
///   quiet(k)  <=>  mean|w| < gyro_threshold_radps
///              and sqrt(trace cov(a)) < accel_std_threshold_mps2
///              and | |mean a| - g | < accel_magnitude_tolerance_mps2.
/// Runs shorter than min_rest_s are dropped. Onset trim: a gentle start of motion passes
/// these tests for a while, so each run keeps only the stretches whose window-mean accel and
/// gyro stay within accel/gyro_deviation_threshold of the run's per-axis median (twice).
/// Each run is then shrunk by margin_s at the ends that touch motion (not at the ends of the
/// recording).
class RestDetector {
 public:
  /// `gravity_mps2`: |g| expected at rest [m/s²] for the magnitude test.
  RestDetector(const RestDetectorConfig& config, double gravity_mps2);

  /// Per-sample quiet flag before run-length filtering.
  std::vector<bool> quietMask(const std::vector<ImuMeasurement>& samples) const;
  /// Quiet runs after duration filtering and margins, in time order.
  std::vector<SampleInterval> detect(const std::vector<ImuMeasurement>& samples) const;

 private:
  RestDetectorConfig config_;
  double gravity_mps2_;
};

}  // namespace soilbin_twin::fusion
