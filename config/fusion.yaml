# SPDX-License-Identifier: MIT
# IMU trajectory fusion (soilbin_twin::fusion::FusionConfig, docs/FUSION.md §5). Every key is
# optional; the values below are the defaults. Numbers use "1.0e-4" (rosparam's YAML 1.1
# reads 1e-4 as text).
fusion:
  nominal_gravity_mps2: 9.80665     # |g| for the rest detector before calibration [m/s²], [9.7, 9.9]
  max_motion_s: 10.0                # a longer motion is flagged kLongMotion [s], > 0 (error grows ~T^2.5)
  input:
    accel_range_mps2: 19.62         # accelerometer full scale (±2 g, BNO055) [m/s²]; 0 = unknown
    gyro_range_radps: 2.181661565   # gyroscope full scale (125 °/s) [rad/s]; 0 = unknown
    saturation_fraction: 0.98       # an axis at >= this fraction of full scale is saturated, [0.5, 1]
    max_gap_s: 0.05                 # a longer sample step is a gap (flagged inside a motion) [s], > 0
    reorder_window_s: 0.5           # later samples older than this are a clock jump, dropped [s], >= 0
    max_plausible_accel_mps2: 1000.0  # larger |accel| is an impossible sample, dropped [m/s²], > 0
    max_plausible_gyro_radps: 100.0   # larger |gyro| is an impossible sample, dropped [rad/s], > 0
  rest_detector:                    # quiet = all three tests pass over a centred window
    window_s: 0.1                   # statistics window [s], > 0, >= input.max_gap_s
    gyro_threshold_radps: 0.05235987756   # mean |gyro| below this (3 °/s) [rad/s], > 0
    accel_std_threshold_mps2: 0.15  # sqrt(trace cov(accel)) below this [m/s²], > 0
    accel_magnitude_tolerance_mps2: 0.5  # | |mean accel| - g | below this [m/s²], > 0
    min_rest_s: 0.1                 # shorter quiet runs are motion [s], > 0
    margin_s: 0.05                  # trimmed from rest ends next to motion [s], >= 0, 2x < min_rest_s + window_s
    min_initial_rest_s: 0.5         # the calibration rest must last this long [s], > 0
    min_motion_s: 0.5               # a shorter gap between quiet runs before the first longer motion is a twitch: the runs on both sides calibrate together [s], >= 0
    min_calibration_rest_s: 1.0     # a shorter calibration rest is flagged (gyro bias suspect; the comparison leaves the trajectory out) [s], > 0
    max_entry_speed_mps: 0.2        # a quiet run is a rest only if the dead-reckoned speed is below this [m/s]
    long_rest_s: 2.0                # ... or if it lasts this long [s], > 0
    max_rest_tilt_rad: 0.03490658504  # ... and its accelerometer agrees with the gyro attitude within 2° [rad]
    accel_deviation_threshold_mps2: 0.05  # onset trim: window-mean accel off the run's still mean [m/s²], > 0
    gyro_deviation_threshold_radps: 0.03  # onset trim: window-mean gyro off the run's still mean [rad/s], > 0
    calibration_gyro_threshold_radps: 0.05235987756  # bias and |g| use rest samples below this [rad/s]
  attitude:
    gyro_bias: per_rest             # none | initial_rest | per_rest (mean gyro per rest, linear between)
    tilt_correction: per_rest       # none | per_rest (re-level at rests, spread linearly over the motion) | fit
    min_bias_rest_s: 0.5            # a rest gives a bias estimate if at least this long [s], > 0
    min_level_rest_s: 0.05          # a rest this long re-levels fully [s], > 0
    level_time_constant_s: 0.01     # shorter rests remove 1 - exp(-d / this) of their tilt [s], > 0
    tilt_fit_order: 2               # fit only: degree in time of the one tilt correction, 1-4
    long_rest_tilt_std_rad: 8.726646259971648e-4   # fit only: tilt std at a rest >= min_level_rest_s (0.05°) [rad], > 0
    short_rest_tilt_std_rad: 0.017453292519943295  # fit only: tilt std at a shorter rest (1°, a foot's stance) [rad], > 0
    use_magnetometer: false         # heading from the field at the calibration rest (y = magnetic north)
  smoother:
    accel_error_density_mps2_per_sqrt_hz: 0.02  # earth-frame acceleration error, for the reported std, > 0
    zupt_velocity_std_mps: 1.0e-4   # zero-velocity update at rest [m/s], > 0
    end_position_std_m: 1.0e-6      # known end position, when given [m], > 0
  pass_end:                         # one source for the pass recorder, the fusion node and soilbin fuse
    final_rest_s: 1.0               # the sensor's rest after its last motion that the fusion needs; shorter is flagged [s], [0.1, 30]
    max_wait_s: 10.0                # the recorder keeps a pass open after END at most this long for that rest [s], [0.1, 120], >= final_rest_s
  frame:
    initial_position_m: [1.5, 0.0, -0.2]  # sensor start in the bin frame: middle of the 3 m section, 0.2 m deep [m]
    initial_yaw_rad: 0.0            # output x = sensor x at start (horizontal) turned by this [rad], [-pi, pi]
