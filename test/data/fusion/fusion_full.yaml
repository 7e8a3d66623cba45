# SPDX-License-Identifier: MIT
# Every key of FusionConfig, none at its default.
fusion:
  nominal_gravity_mps2: 9.81
  max_motion_s: 8.0
  input:
    accel_range_mps2: 39.24
    gyro_range_radps: 4.36
    saturation_fraction: 0.95
    max_gap_s: 0.04
    reorder_window_s: 0.25
    max_plausible_accel_mps2: 500.0
    max_plausible_gyro_radps: 50.0
  rest_detector:
    window_s: 0.2
    gyro_threshold_radps: 0.04
    accel_std_threshold_mps2: 0.1
    accel_magnitude_tolerance_mps2: 0.4
    min_rest_s: 0.2
    margin_s: 0.04
    min_initial_rest_s: 1.0
    max_entry_speed_mps: 0.3
    long_rest_s: 3.0
    max_rest_tilt_rad: 0.05
    accel_deviation_threshold_mps2: 0.08
    gyro_deviation_threshold_radps: 0.02
    calibration_gyro_threshold_radps: 0.03
  attitude:
    gyro_bias: initial_rest
    tilt_correction: none
    min_bias_rest_s: 0.8
    min_level_rest_s: 0.6
    level_time_constant_s: 2.0
    use_magnetometer: true
  smoother:
    accel_error_density_mps2_per_sqrt_hz: 0.03
    zupt_velocity_std_mps: 2.0e-4
    end_position_std_m: 1.0e-5
  frame:
    initial_position_m: [0.5, 0.1, -0.25]
    initial_yaw_rad: 0.1
