gauge_driver:
  tare_window_s: 0.5
