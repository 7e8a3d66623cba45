gauge_driver:
  tare_window_s: -1.0
