// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>

#include <deque>
#include <mutex>
#include <string>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/bridge/driver_link.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/drivers/daq_config.h"
#include "soilbin_twin/sensors/strain_gauge_model.h"

namespace soilbin_twin::bridge {

/// One strain gauge (private param `gauge`: hp_cone, sweep or vp): LCM samples →
/// `force` (geometry_msgs/WrenchStamped, the soil's force on the tool in the tool
/// frame), `resistance` (PenetrationResistance, cones only), `raw` (GaugeRaw).
/// Tares at each RunEvent START over the preceding tare window. A restarted DAQ (new boot
/// id) is followed from its first sample; silence, restarts and undecodable packets are in
/// /diagnostics (DriverLink).
class GaugeDriverNode {
 public:
  GaugeDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onSample(const soilbin_lcm::strain_gauge_sample_t& s, double host_s);
  void onRunEvent(const RunEvent::ConstPtr& e);
  void onCartState(const CartState::ConstPtr& s);

  ros::NodeHandle nh_;
  int channel_ = 0;
  std::string frame_id_;
  drivers::DaqConfig daq_;
  GaugeDriverParams params_;
  sensors::StrainGaugeModel model_;
  std::mutex mutex_;
  std::deque<std::pair<ros::Time, int32_t>> recent_;  // for the tare
  /// Recent cart states: the displacement of a gauge sample is the cart position at the
  /// sample's own stamp (interpolated; extrapolated with the velocity past the newest),
  /// not whatever state arrived last, which lags under load.
  std::deque<CartState> cart_history_;
  CartState cartAt(const ros::Time& stamp) const;
  ros::Publisher force_pub_, resistance_pub_, raw_pub_;
  ros::Subscriber event_sub_, cart_sub_;
  DriverLink link_;  // last: its reading thread stops before the members it calls are gone
};

}  // namespace soilbin_twin::bridge
