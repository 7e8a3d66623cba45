# IMU driver of the buried displacement sensor. Orientation is not estimated here
# (orientation_covariance[0] = -1 in sensor_msgs/Imu); see the fusion node.
imu_driver:
  frame_id: sensor_imu
  # White-noise variance per sample: (density * sqrt(rate/2))^2, BNO055 at 150 Hz.
  accel_variance_diagonal_m2_per_s4: [1.7e-4, 1.7e-4, 1.7e-4]
  gyro_variance_diagonal_rad2_per_s2: [4.5e-6, 4.5e-6, 4.5e-6]
  diagnostics_period_s: 1.0
  stale_after_s: 0.5           # no sample this long: the stream is stale, /diagnostics ERROR at once, [0.05, 10]
