// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/params.h"

#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::bridge {
using core::ConfigNode;
using core::Range;

namespace {
const Range kRangeStale = Range::closed(0.05, 10.0);
}  // namespace

GaugeDriverParams GaugeDriverParams::loadFile(const std::string& path) {
  auto root = ConfigNode::loadFile(path);
  auto n = root.child("gauge_driver");
  GaugeDriverParams p;
  p.tare_window_s = n.number("tare_window_s", Range{0.0, 60.0, true, false});
  p.diagnostics_period_s = n.number("diagnostics_period_s", p.diagnostics_period_s, Range::closed(0.1, 60.0));
  p.stale_after_s = n.number("stale_after_s", p.stale_after_s, kRangeStale);
  root.finish();
  return p;
}

namespace {
std::array<double, 9> diagonalCovariance(const ConfigNode& n, const std::string& key) {
  auto d = n.numbers(key, 3, Range::nonNegative());
  return {d[0], 0, 0, 0, d[1], 0, 0, 0, d[2]};
}
Eigen::Vector3d vector3(const ConfigNode& n, const std::string& key) {
  auto v = n.numbers(key, 3, Range::closed(-10.0, 10.0));
  return {v[0], v[1], v[2]};
}
}  // namespace

ImuDriverParams ImuDriverParams::loadFile(const std::string& path) {
  auto root = ConfigNode::loadFile(path);
  auto n = root.child("imu_driver");
  ImuDriverParams p;
  p.frame_id = n.text("frame_id");
  p.accel_covariance = diagonalCovariance(n, "accel_variance_diagonal_m2_per_s4");
  p.gyro_covariance = diagonalCovariance(n, "gyro_variance_diagonal_rad2_per_s2");
  p.diagnostics_period_s = n.number("diagnostics_period_s", p.diagnostics_period_s, Range::closed(0.1, 60.0));
  p.stale_after_s = n.number("stale_after_s", p.stale_after_s, kRangeStale);
  root.finish();
  return p;
}

CartDriverParams CartDriverParams::loadFile(const std::string& path) {
  auto root = ConfigNode::loadFile(path);
  auto n = root.child("cart_driver");
  CartDriverParams p;
  p.start_timeout_s = n.number("start_timeout_s", Range{0.0, 30.0, true, false});
  p.tf_rate_hz = n.number("tf_rate_hz", p.tf_rate_hz, Range::closed(1.0, 1000.0));
  p.hp_cone_offset_m = vector3(n, "hp_cone_offset_m");
  p.sweep_offset_m = vector3(n, "sweep_offset_m");
  p.vp_cone_offset_m = vector3(n, "vp_cone_offset_m");
  p.diagnostics_period_s = n.number("diagnostics_period_s", p.diagnostics_period_s, Range::closed(0.1, 60.0));
  p.stale_after_s = n.number("stale_after_s", p.stale_after_s, kRangeStale);
  p.daq_lost_after_s = n.number("daq_lost_after_s", p.daq_lost_after_s, Range::closed(p.stale_after_s, 30.0));
  root.finish();
  return p;
}

std::string requiredParam(const ros::NodeHandle& pnh, const std::string& name) {
  std::string value;
  if (!pnh.getParam(name, value) || value.empty())
    throw std::runtime_error("parameter '" + pnh.resolveName(name) + "' is required (not set)");
  return value;
}

}  // namespace soilbin_twin::bridge
