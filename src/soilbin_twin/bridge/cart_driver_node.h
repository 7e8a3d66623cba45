// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/RunPass.h>

#include "soilbin_twin/bridge/driver_link.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/drivers/daq_config.h"

namespace soilbin_twin::bridge {

/// The cart: LCM cart state → `state` (CartState) and TF bin → cart → hp_cone / sweep /
/// vp_cone; services `run_pass` (RunPass: refused with the reason outside the limits of
/// config/daq.yaml), `stop`, `estop`, `reset` (std_srvs/Trigger); `/run/events`
/// (RunEvent START / END with the stop reason / MARK for each vertical push); the host
/// heartbeat the DAQ needs to keep moving.
///
/// Faults (README "Faults and recovery"): no cart state for `daq_lost_after_s` is a lost DAQ:
/// a pass in progress ends with END(daq_lost), STOP is sent and run_pass is refused until
/// the state is back. A restarted DAQ (new boot id) is followed from its first message; a
/// pass it interrupted ends with END(daq_restarted). Commands and heartbeats carry this
/// driver's own boot id, so a DAQ follows a restarted driver's sequence from its start.
/// The status "cart DAQ link" in /diagnostics counts both kinds of restart, the losses and
/// the packets the DAQ could not decode.
class CartDriverNode {
 public:
  CartDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~CartDriverNode();

 private:
  void onState(const soilbin_lcm::cart_state_t& s, double host_s);
  bool onRunPass(RunPass::Request& req, RunPass::Response& res);
  bool onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool onEstop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  void sendCommand(int8_t command, const std::string& tool, double speed, double distance, double depth);
  void sendHeartbeat();
  void publishTf(const ros::WallTimerEvent&);
  void publishEvent(uint8_t type, const ros::Time& stamp, const std::string& reason);
  /// Every 0.1 s (mutex_ held): declares the DAQ lost after daq_lost_after_s of silence.
  void checkDaq(double now_s);
  void linkStatus(std::vector<diagnostic_msgs::DiagnosticStatus>& out) const;

  ros::NodeHandle nh_;
  drivers::DaqConfig daq_;
  CartDriverParams params_;
  const int64_t boot_id_;  // of this driver, in every command and heartbeat
  std::mutex mutex_;
  std::condition_variable state_changed_;
  CartState state_;
  bool have_state_ = false;
  int32_t last_pass_id_ = -1;  // pass id of the last START event published
  bool pass_open_ = false;
  int8_t last_vp_point_ = -1;
  RunPass::Request last_request_;
  int32_t command_sequence_ = 0;
  int32_t heartbeat_sequence_ = 0;
  bool daq_lost_ = false;
  int daq_losses_ = 0;
  soilbin_lcm::cart_state_t last_lcm_state_{};  // the DAQ's own link counts
  ros::Publisher state_pub_, event_pub_;
  ros::ServiceServer run_srv_, stop_srv_, estop_srv_, reset_srv_;
  ros::WallTimer tf_timer_;
  tf2_ros::TransformBroadcaster tf_;
  std::mutex lcm_write_mutex_;
  DriverLink link_;  // its reading thread stops before the members it calls are gone
  // The host heartbeat has its own thread: a service call that blocks the ROS spinner (run_pass
  // waits for the DAQ) must never make the DAQ stop the cart for a silent host.
  std::atomic<bool> running_{true};
  std::thread heartbeat_thread_;
};

}  // namespace soilbin_twin::bridge
