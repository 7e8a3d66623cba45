# Cart DAQ of the soil bin: rates, gauge calibrations, IMU model, cart limits.
# Read by the drivers (counts -> SI) and by the virtual bin (SI -> counts), so the two
# directions always use the same models. SI units; units in the key names.
daq:
  gauge_rate_hz: 100.0        # strain-gauge sampling (paper: 100 Hz), 1..10000
  cart_state_rate_hz: 100.0   # cart state messages, 1..1000
  heartbeat_rate_hz: 5.0      # host and DAQ heartbeats, >= 2 per cart.heartbeat_timeout_s

gauges:                       # F [N] = gain_n_per_count * (counts - offset_counts)
  hp_cone:                    # horizontal-penetrometer cone shank
    gain_n_per_count: 1.0e-3  # > 0
    offset_counts: 12000.0    # zero-load reading, inside the ADC range
    adc_bits: 24              # signed ADC, 8..32
    noise_std_n: 0.5          # amplifier noise referred to force, >= 0
    projected_area_m2: 3.33e-4  # 60 deg cone, base 20.6 mm (paper 2.2)
  sweep:                      # sweep draught force
    gain_n_per_count: 2.0e-3
    offset_counts: -8000.0
    adc_bits: 24
    noise_std_n: 2.0
  vp:                         # vertical penetrometer (0-1000 N, 1 N resolution)
    gain_n_per_count: 1.0e-3
    offset_counts: 500.0
    adc_bits: 24
    noise_std_n: 0.5
    projected_area_m2: 1.0e-4   # 60 deg cone, 1 cm^2 (paper 2.5)

imu:                          # buried MARG sensor (BNO055-like, paper 2.3); all keys optional
  rate_hz: 150.0
  accel_range_mps2: 19.62     # +-2 g
  accel_lsb_mps2: 9.80665e-3  # 1 mg per count
  accel_noise_density_mps2_per_sqrt_hz: 1.47e-3   # 150 ug/sqrt(Hz)
  accel_bias_std_mps2: 0.03
  accel_bias_walk_mps2_per_sqrt_s: 1.0e-4
  accel_scale_error_std: 0.003
  gyro_range_dps: 125.0
  gyro_lsb_radps: 1.1111111e-3  # 900 counts per rad/s
  gyro_noise_density_dps_per_sqrt_hz: 0.014
  gyro_bias_std_dps: 0.3
  gyro_bias_walk_dps_per_sqrt_s: 2.0e-3
  gyro_scale_error_std: 0.003
  mag_enabled: false          # off near the steel tool (paper)

cart:
  encoder_ticks_per_m: 1.0e+4
  vertical_ticks_per_m: 1.0e+5
  measuring_section_length_m: 3.0   # the paper's middle 3 m
  min_speed_mps: 0.05
  max_speed_mps: 1.0
  acceleration_mps2: 0.5
  deceleration_mps2: 1.0
  estop_deceleration_mps2: 5.0
  speed_std_mps: 0.043              # paper 2.2: 0.5 m/s mean, 0.043 m/s std
  speed_correlation_time_s: 0.3
  min_tool_depth_m: 0.0
  max_tool_depth_m: 0.35
  vp_max_push_speed_mps: 0.1        # ASABE: 0.03 m/s; paper < 0.02 m/s
  vp_transit_speed_mps: 0.2
  heartbeat_timeout_s: 0.5          # the DAQ stops the cart after this host silence

clock_mapping:                # device clock -> host time (drivers)
  window_s: 2.0
  warmup_s: 1.0
  max_slew: 2.0e-3
  jump_threshold_s: 0.25
  jump_confirm_samples: 5

sensor:
  rest_position_m: [1.5, 0.0, -0.2]   # buried sensor, middle of the section, 0.2 m deep

emulation:                    # virtual bin only
  device_clock_offset_s: 1000.0
  device_clock_drift_ppm: 40.0
  seed: 1
