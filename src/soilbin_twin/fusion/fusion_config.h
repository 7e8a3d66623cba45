// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::fusion {

/// Input checks applied to every sample before the fusion uses it.
struct InputConfig {
  /// Accelerometer full scale [m/s²] (±2 g BNO055-like); 0 = unknown (only driver flags).
  double accel_range_mps2 = 19.62;
  /// Gyroscope full scale [rad/s] (125 °/s); 0 = unknown (only driver flags).
  double gyro_range_radps = 2.181661564992912;
  /// A sample with any axis at or above this fraction of full scale counts as saturated
  /// (98 %, as x-io Fusion's overrange detection, docs/FUSION.md §1.1).
  double saturation_fraction = 0.98;
  /// A step between consecutive samples longer than this is a gap [s]; a gap inside a
  /// motion sets QualityFlag::kGapInMotion (the integration still bridges it linearly).
  double max_gap_s = 0.05;
  /// A sample older than the newest accepted one by more than this is rejected as a clock
  /// jump [s]; smaller reorderings are sorted back into place.
  double reorder_window_s = 0.5;
  /// Finite samples whose |accel| or |gyro| exceed these are physically impossible for the
  /// sensor and are dropped as invalid [m/s²], [rad/s].
  double max_plausible_accel_mps2 = 1000.0;
  double max_plausible_gyro_radps = 100.0;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// Rest (zero-velocity) detector, SHOE/VQF style (docs/FUSION.md §1.5, §1.6): a sample is quiet
/// when, over a centred window, the mean |gyro| is below `gyro_threshold_radps`, the
/// accelerometer spread sqrt(trace(cov(a))) is below `accel_std_threshold_mps2` and
/// | |mean a| - g | is below `accel_magnitude_tolerance_mps2`. Quiet runs shorter than
/// `min_rest_s` are motion; rests are shrunk by `margin_s` at each end (motion widened).
/// A quiet run after a motion is accepted as a rest only when the speed dead-reckoned since
/// the previous rest is below `max_entry_speed_mps` and its accelerometer agrees with the
/// gyro attitude within `max_rest_tilt_rad`, or when it lasts `long_rest_s` or more: a slow
/// steady drag or a steady push is quiet for the accelerometer but not at rest.
struct RestDetectorConfig {
  double window_s = 0.1;                        ///< statistics window [s]
  double gyro_threshold_radps = 0.0523598775598;  ///< 3 °/s (x-io Fusion's stationary test)
  double accel_std_threshold_mps2 = 0.15;       ///< accelerometer spread in the window [m/s²]
  double accel_magnitude_tolerance_mps2 = 0.5;  ///< | |a| - g | [m/s²]
  double min_rest_s = 0.1;                      ///< shortest rest [s]
  double margin_s = 0.05;                       ///< trimmed from each end of a rest [s]
  double min_initial_rest_s = 0.5;              ///< calibration rest needed at the start [s]
  /// A motion shorter than this between quiet runs before the first longer motion is a twitch
  /// [s]: the gyro bias and |g| are then averaged over the quiet runs on both sides (one
  /// calibration rest), so a twitch does not cut the calibration short. The gap is measured
  /// between the detected runs, so it is the twitch widened by about window_s + 2 margin_s
  /// (a 0.24 s twitch leaves a 0.44 s gap with the defaults).
  double min_motion_s = 0.5;
  /// A calibration rest (the pooled quiet runs) shorter than this is flagged
  /// kShortCalibrationRest [s]: its gyro-bias estimate is not to be trusted.
  double min_calibration_rest_s = 1.0;
  double max_entry_speed_mps = 0.2;             ///< dead-reckoned speed limit to enter rest [m/s]
  double long_rest_s = 2.0;                     ///< quiet this long is rest regardless [s]
  /// A shorter quiet run is a rest only if its accelerometer up agrees with the gyro-carried
  /// attitude within this angle [rad] (2°): a steady push tilts the accelerometer, not the gyro.
  double max_rest_tilt_rad = 0.0349065850399;
  /// Onset trim: rest samples whose window-mean accelerometer (gyro) deviates from the mean of
  /// their quiet run by more than this are cut off the run's ends; catches a gentle start of
  /// motion that the spread test misses [m/s²] (≈ 5 mg, 15 σ of a 0.1 s BNO055 mean), [rad/s].
  double accel_deviation_threshold_mps2 = 0.05;
  double gyro_deviation_threshold_radps = 0.03;
  /// Gyro bias and |g| are averaged only over rest samples whose window-mean |gyro| is also
  /// below this [rad/s] (3 °/s); matters when gyro_threshold_radps is set lax (a foot).
  double calibration_gyro_threshold_radps = 0.0523598775598;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// How the gyro bias is modelled over the recording.
enum class GyroBiasModel {
  kNone,         ///< no bias removal (diagnostics only)
  kInitialRest,  ///< mean gyro over the calibration rest, held constant
  kPerRest,      ///< mean gyro over every rest, interpolated linearly through motions
};

/// How the tilt (roll/pitch) is corrected from the accelerometer. Only rests are used: the
/// accelerometer is never trusted while moving (docs/FUSION.md §3: that is worse here).
enum class TiltCorrection {
  kNone,     ///< gyro only after the initial alignment
  kPerRest,  ///< re-level at every rest, spreading the correction linearly over the motion
  /// One smooth correction for the whole recording: the tilt measured at every rest (against
  /// the gyro-only attitude) is fitted by a polynomial in time of degree tilt_fit_order, long
  /// rests (>= min_level_rest_s) with long_rest_tilt_std_rad, shorter ones (a foot's stance,
  /// whose mean accelerometer carries the foot's roll) with short_rest_tilt_std_rad. Many
  /// short, noisy rests then refine the drift between two long rests instead of each
  /// re-levelling the attitude on its own.
  kFit,
};

/// Orientation from the gyroscope.
struct AttitudeConfig {
  GyroBiasModel gyro_bias = GyroBiasModel::kPerRest;
  TiltCorrection tilt_correction = TiltCorrection::kPerRest;
  double min_bias_rest_s = 0.5;  ///< a rest gives a bias estimate only if at least this long [s]
  /// A rest at least this long re-levels the attitude fully [s]. A shorter rest of duration
  /// d removes only the fraction 1 - exp(-d / level_time_constant_s) of the tilt it measures.
  /// A sensor that truly stops can trust every rest (defaults); a foot in stance is still
  /// rolling and its mean accelerometer is not gravity alone (on x-io short_walk.csv full
  /// levelling at 0.2-0.3 s stances leaves a ~1° pitch bias, ~25 mm of height per stride).
  double min_level_rest_s = 0.05;
  double level_time_constant_s = 0.01;  ///< [s], see min_level_rest_s
  /// TiltCorrection::kFit only: degree of the polynomial in time (1-4) of the tilt
  /// correction, from the end of the first rest to the start of the last; limited to the
  /// number of rests minus one (two rests: linear, as kPerRest). 2 models a gyro-bias error
  /// that changes linearly in time (a warming sensor).
  int tilt_fit_order = 2;
  /// TiltCorrection::kFit only: standard deviation of the tilt measured at a rest of at
  /// least min_level_rest_s [rad] (0.05°: the mean of a still rest) ...
  double long_rest_tilt_std_rad = 8.726646259971648e-4;
  /// ... and at a shorter rest [rad] (1°: a foot in stance still rolls).
  double short_rest_tilt_std_rad = 0.017453292519943295;
  /// Heading from the magnetometer at the calibration rest (off by default: the steel tool
  /// distorts the field). When on, output y points to magnetic north (x east), then
  /// FrameConfig::initial_yaw_rad applies; without valid samples kNoMagneticHeading is set.
  bool use_magnetometer = false;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// Rauch-Tung-Striebel smoother of position and velocity (per axis, docs/FUSION.md §1.5) driven by
/// the earth-frame acceleration, with zero-velocity updates at rests and an optional known
/// end position. With white acceleration error and exact zero-velocity updates its velocity
/// correction within a motion is exactly the linear de-drift of x-io Gait-Tracking.
struct SmootherConfig {
  /// White earth-frame acceleration error density [m/s²/√Hz] (noise plus leaked gravity);
  /// sets the reported position uncertainty.
  double accel_error_density_mps2_per_sqrt_hz = 0.02;
  double zupt_velocity_std_mps = 1.0e-4;  ///< zero-velocity update std at rest [m/s]
  double end_position_std_m = 1.0e-6;     ///< known end position std [m]

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// Where the output frame sits: the sensor's start position in the output (bin) frame and
/// the heading. Heading is unobservable without the magnetometer: the output x axis is the
/// sensor x axis at the start projected on the horizontal, then turned by `initial_yaw_rad`
/// about the vertical (z up, REP-103).
struct FrameConfig {
  Eigen::Vector3d initial_position_m = Eigen::Vector3d(1.5, 0.0, -0.2);  ///< middle of the 3 m section, 0.2 m deep (paper) [m]
  double initial_yaw_rad = 0.0;                                          ///< [rad]

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// What the fusion needs at the end of a pass. One source for the pass recorder (how long it
/// keeps a bag open after END), the fusion node (when it computes the final path) and `soilbin
/// fuse` (whether a recording holds it): config/fusion.yaml, key `fusion.pass_end`.
struct PassEndConfig {
  /// The sensor's rest after its last motion that removes the velocity drift [s]: a final rest
  /// shorter than this is flagged kShortEndRest.
  double final_rest_s = 1.0;
  /// The recorder keeps a pass open after END at most this long, waiting for that rest [s];
  /// when it does not come, the END event in the bag carries the reason.
  double max_wait_s = 10.0;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
};

/// All parameters of TrajectoryFusion (config/fusion.yaml, key `fusion`).
struct FusionConfig {
  double nominal_gravity_mps2 = 9.80665;  ///< |g| used before calibration [m/s²]
  double max_motion_s = 10.0;  ///< a longer motion sets QualityFlag::kLongMotion [s]
  InputConfig input;
  RestDetectorConfig rest;
  AttitudeConfig attitude;
  SmootherConfig smoother;
  FrameConfig frame;
  PassEndConfig pass_end;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
  /// Throws core::ConfigError listing every problem when validate() is not empty.
  void validateOrThrow(const std::string& source) const;

  /// Read the map under `fusion:` (every key optional, defaults above); does not call finish().
  static FusionConfig load(const core::ConfigNode& fusion_node);
  /// Read a file whose root has the key `fusion`; strict (unknown keys are errors), validated.
  static FusionConfig loadFile(const std::string& path);
};

}  // namespace soilbin_twin::fusion
