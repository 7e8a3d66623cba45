# Strain-gauge driver (one instance per gauge; the gauge is chosen in the launch file).
gauge_driver:
  tare_window_s: 0.5          # samples before the pass start averaged as zero load, (0, 60]
  diagnostics_period_s: 1.0   # /diagnostics period, [0.1, 60]
  stale_after_s: 0.5          # no sample this long: the stream is stale, /diagnostics ERROR at once, [0.05, 10]
