// SPDX-License-Identifier: MIT
#include "soilbin_twin/drivers/daq_config.h"

namespace soilbin_twin::drivers {

const char* gaugeName(int channel) {
  switch (channel) {
    case kHpCone: return "hp_cone";
    case kSweep: return "sweep";
    case kVerticalPenetrometer: return "vp";
  }
  return "unknown";
}

int gaugeChannelFromName(const std::string& name) {
  for (int c = 0; c < 3; ++c)
    if (name == gaugeName(c)) return c;
  return -1;
}

DaqConfig DaqConfig::loadFile(const std::string& path) {
  using core::Range;
  auto root = core::ConfigNode::loadFile(path);
  DaqConfig c;
  auto daq = root.child("daq");
  c.gauge_rate_hz = daq.number("gauge_rate_hz", c.gauge_rate_hz, Range::closed(1.0, 10000.0));
  c.cart_state_rate_hz = daq.number("cart_state_rate_hz", c.cart_state_rate_hz, Range::closed(1.0, 1000.0));
  c.heartbeat_rate_hz = daq.number("heartbeat_rate_hz", c.heartbeat_rate_hz, Range::closed(0.5, 100.0));
  auto gauges = root.child("gauges");
  for (int ch = 0; ch < 3; ++ch) {
    auto g = gauges.child(gaugeName(ch));
    c.gauges[ch] = sensors::StrainGaugeConfig::load(g);
    if (ch != kSweep) c.projected_area_m2[ch] = g.number("projected_area_m2", Range{0.0, 1.0, true, false});
  }
  c.imu = sensors::ImuModelConfig::load(root.child("imu"));
  c.cart = sensors::CartConfig::load(root.child("cart"));
  if (root.has("clock_mapping")) c.clock = core::ClockMapperConfig::load(root.child("clock_mapping"));
  auto sensor = root.child("sensor");
  auto p = sensor.numbers("rest_position_m", 3, Range::closed(-100.0, 100.0));
  c.sensor_rest_position_m = {p[0], p[1], p[2]};
  if (root.has("emulation")) {
    auto e = root.child("emulation");
    c.device_clock_offset_s = e.number("device_clock_offset_s", c.device_clock_offset_s, Range::closed(-1e6, 1e6));
    c.device_clock_drift_ppm = e.number("device_clock_drift_ppm", c.device_clock_drift_ppm, Range::closed(-1000.0, 1000.0));
    c.seed = static_cast<uint64_t>(e.integer("seed", static_cast<int64_t>(c.seed), Range::closed(0, 9.0e15)));
  }
  if (c.heartbeat_rate_hz * c.cart.heartbeat_timeout_s < 2.0)
    throw root.error("daq.heartbeat_rate_hz",
                     "= " + std::to_string(c.heartbeat_rate_hz) +
                         " is too slow for cart.heartbeat_timeout_s = " +
                         std::to_string(c.cart.heartbeat_timeout_s) +
                         " (at least 2 heartbeats per timeout are required)");
  root.finish();
  return c;
}

}  // namespace soilbin_twin::drivers
