# Cart driver: pass control, cart state, TF bin -> cart -> hp_cone / sweep / vp_cone.
cart_driver:
  start_timeout_s: 1.0          # the DAQ must report the new pass within this, (0, 30]
  tf_rate_hz: 50.0              # dynamic TF rate, [1, 1000]
  # Tool reference points in the cart frame at zero depth [m] (REP-103: x along the
  # bin, y left, z up); each is lowered by its depth. Paper Fig. 3: sweep beside the HP.
  hp_cone_offset_m: [0.0, 0.0, 0.0]
  sweep_offset_m: [0.0, -0.35, 0.0]
  vp_cone_offset_m: [0.0, 0.35, 0.0]
  diagnostics_period_s: 1.0
  stale_after_s: 0.5            # no cart state this long: /diagnostics ERROR at once, [0.05, 10]
  daq_lost_after_s: 1.0         # no cart state this long: the DAQ is lost, a pass in progress ends with
                                # END(daq_lost) and STOP is sent, [stale_after_s, 30]
