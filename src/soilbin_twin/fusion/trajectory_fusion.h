// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/imu_measurement.h"
#include "soilbin_twin/fusion/rest_detector.h"
#include "soilbin_twin/fusion/sample_buffer.h"

namespace soilbin_twin::fusion {

/// The recording cannot be fused at all (no calibration rest, too few samples); the message
/// says what is missing and what was found.
class FusionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bits of FusionResult::flags. Informational bits leave the quality kGood; see quality().
enum QualityFlag : uint32_t {
  kNoFinalRest = 1u << 0,          ///< recording ends moving: end velocity unconstrained
  kGapInMotion = 1u << 1,          ///< a step > max_gap_s inside a motion (bridged linearly)
  kAccelSaturated = 1u << 2,       ///< accelerometer saturated during a motion
  kGyroSaturated = 1u << 3,        ///< gyroscope saturated during a motion (attitude suspect)
  kInvalidSamplesDropped = 1u << 4,///< NaN/inf or impossible samples were dropped
  kClockJumpDropped = 1u << 5,     ///< samples far in the past were dropped
  kReordered = 1u << 6,            ///< out-of-order samples were sorted (informational)
  kDuplicateStamps = 1u << 7,      ///< copies dropped / shared stamps spread (informational)
  kLeadingMotionDropped = 1u << 8, ///< samples before the calibration rest were not used
  kLongMotion = 1u << 9,           ///< a motion longer than max_motion_s (error grows ~T^2.5)
  kEndPositionApplied = 1u << 10,  ///< a known end position was imposed (informational)
  kUnconstrained = 1u << 11,       ///< naive integration was requested (no rest constraints)
  kQuietMotionKept = 1u << 12,     ///< a quiet run was kept as motion: speed too high for rest
  kShortEndRest = 1u << 13,        ///< final rest shorter than pass_end.final_rest_s
  kNoMagneticHeading = 1u << 14,   ///< magnetometer asked for but no valid field at the rest
  kShortCalibrationRest = 1u << 15,///< calibration rest shorter than min_calibration_rest_s
};

/// Overall verdict derived from the flags.
enum class FusionQuality {
  kGood,           ///< rest → motion → rest, clean input
  kDegraded,       ///< result usable, but saturation, gaps in motion, dropped samples, a long
                   ///< motion, or a calibration or final rest too short to trust
  kUnconstrained,  ///< no final rest (or naive): velocity drift not removed, error grows fast
};

/// One output sample. Frames: `bin`-like output frame, z up; position of the sensor origin.
struct TrajectoryPoint {
  double time_s = 0.0;                                     ///< sample stamp [s]
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< [m], output frame
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< [m/s], output frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< q_output_sensor
  double position_std_m = 0.0;  ///< per-axis standard deviation from the smoother [m]
  bool at_rest = false;         ///< sample lies in an accepted rest
};

/// Result of one fusion run.
struct FusionResult {
  std::vector<TrajectoryPoint> points;  ///< from the start of the calibration rest on
  std::vector<SampleInterval> rests;    ///< accepted rests (indices into `points`)
  std::vector<SampleInterval> motions;  ///< the runs between rests (and after the last one)
  /// Quiet runs pooled into the calibration rest (`rests[0..calibration_rests)`): the first
  /// ones, separated by twitches shorter than rest_detector.min_motion_s.
  std::size_t calibration_rests = 1;
  double calibration_rest_s = 0.0;  ///< total duration of those runs [s]
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  ///< calibration-rest bias
  double gravity_mps2 = 0.0;  ///< |mean accel| over the calibration rest [m/s²]
  /// Turn about z applied to put the horizontal magnetic field on +y (before
  /// FrameConfig::initial_yaw_rad) [rad]; 0 when the magnetometer is not used.
  double magnetic_heading_rad = 0.0;
  /// Per rest: tilt between the attitude carried into the rest (gyro plus earlier corrections)
  /// and the rest's mean accelerometer, before this rest corrects it [rad]. With
  /// TiltCorrection::kNone it is the pure gyro-only tilt drift; with TiltCorrection::kFit it is
  /// the tilt of the gyro-only attitude (the data the fit uses).
  std::vector<double> rest_tilt_rad;
  uint32_t flags = 0;         ///< QualityFlag bits
  InputStats input;           ///< what the input checks found
  std::vector<std::string> notes;  ///< one readable sentence per flag raised

  /// Overall verdict from `flags`.
  FusionQuality quality() const;
  /// True when flag `f` is set.
  bool has(QualityFlag f) const { return (flags & f) != 0u; }
  /// Positions only, in order (for metrics and nav_msgs/Path).
  std::vector<Eigen::Vector3d> positions() const;
  /// Last position minus first position [m].
  Eigen::Vector3d displacement() const;
};

/// Options of one compute() call.
struct ComputeOptions {
  /// Known end position of the sensor in the output frame [m] (the paper's manual end
  /// point); the smoother then meets it (within SmootherConfig::end_position_std_m).
  std::optional<Eigen::Vector3d> end_position_m;
  /// false: naive double integration with the same calibration (bias, |g|, gyro-only
  /// attitude from the calibration rest), no zero-velocity updates after it, no re-levelling.
  /// For comparisons only.
  bool use_rest_constraints = true;
};

/// Rest → motion → rest trajectory of the IMU (issue #3, docs/FUSION.md §5):
///  1. input checks and sorting (SampleBuffer);
///  2. quiet runs (RestDetector); the calibration rest is the first group of quiet runs that
///     are only twitches apart (motions shorter than min_motion_s) and last at least
///     min_initial_rest_s together: the mean gyro over their still samples is the bias, their
///     mean specific force gives |g|; the first run gives the initial tilt; heading from the
///     sensor x axis, or from the magnetometer if enabled;
///  3. later quiet runs are rests only if the dead-reckoned speed on entry is low and the
///     accelerometer agrees with the gyro attitude (or they are long), so a slow steady drag
///     is not taken for a rest;
///  4. attitude from the gyro only (bias per rest, interpolated through motions); at every
///     rest the mean accelerometer re-levels it and the tilt correction is spread linearly
///     over the preceding motion (or, with TiltCorrection::kFit, one smooth fit of the tilt
///     measured at every rest): the accelerometer is never used while moving;
///  5. earth-frame acceleration q a - |g| z, smoothed (KinematicSmoother) with zero-velocity
///     updates over every rest and the optional known end position.
///
/// Live use: call addSample() as samples arrive (any order within reorder_window_s) and
/// compute() at the run's end event, or at any time for a provisional path (flagged
/// kNoFinalRest while moving). Offline use: fuse() on a whole recording.
class TrajectoryFusion {
 public:
  /// Throws core::ConfigError when the config is invalid.
  explicit TrajectoryFusion(const FusionConfig& config);

  /// Store one sample (never throws for bad data; the status says why it was refused).
  SampleStatus addSample(const ImuMeasurement& sample);
  /// Samples stored so far.
  std::size_t sampleCount() const { return buffer_.size(); }
  /// Forget every sample (start of a new run).
  void reset() { buffer_.clear(); }

  /// Fuse every sample received so far, O(n) in the samples (about 2-3 ms per 10 s run on
  /// one core). Throws FusionError when there is no calibration rest or too few samples.
  FusionResult compute(const ComputeOptions& options = {}) const;

  /// Offline: fuse a whole recording (samples in any order; bad ones are dropped and flagged).
  static FusionResult fuse(const std::vector<ImuMeasurement>& samples, const FusionConfig& config,
                           const ComputeOptions& options = {});

  /// The validated configuration in use.
  const FusionConfig& config() const { return config_; }

 private:
  FusionConfig config_;
  SampleBuffer buffer_;
};

/// Readable text of each bit set in `flags`, e.g. "no final rest: ...".
std::vector<std::string> describeFlags(uint32_t flags);

}  // namespace soilbin_twin::fusion
