# expect: gauges.sweep.gain_n_per_count
daq: {}
gauges:
  hp_cone: {gain_n_per_count: 1.0e-3, offset_counts: 0, projected_area_m2: 3.33e-4}
  sweep: {gain_n_per_count: fast, offset_counts: 0}
  vp: {gain_n_per_count: 1.0e-3, offset_counts: 0, projected_area_m2: 1.0e-4}
imu: {}
cart: {}
sensor: {rest_position_m: [1.5, 0.0, -0.2]}
