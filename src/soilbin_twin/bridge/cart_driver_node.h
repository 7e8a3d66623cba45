// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/RunPass.h>

#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/bridge/stream_health.h"
#include "soilbin_twin/drivers/daq_config.h"
#include "soilbin_twin/drivers/lcm_daq.h"

namespace soilbin_twin::bridge {

/// The cart: LCM cart state → `state` (CartState) and TF bin → cart → hp_cone / sweep /
/// vp_cone; services `run_pass` (RunPass: refused with the reason outside the limits of
/// config/daq.yaml), `stop`, `estop`, `reset` (std_srvs/Trigger); `/run/events`
/// (RunEvent START / END with the stop reason / MARK for each vertical push); the host
/// heartbeat the DAQ needs to keep moving.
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
  void sendHeartbeat(const ros::WallTimerEvent&);
  void publishTf(const ros::WallTimerEvent&);
  void publishDiagnostics(const ros::WallTimerEvent&);
  void publishEvent(uint8_t type, const ros::Time& stamp, const std::string& reason);

  ros::NodeHandle nh_;
  drivers::DaqConfig daq_;
  CartDriverParams params_;
  StreamHealth health_;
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
  ros::Publisher state_pub_, event_pub_, diag_pub_;
  ros::ServiceServer run_srv_, stop_srv_, estop_srv_, reset_srv_;
  ros::WallTimer heartbeat_timer_, tf_timer_, diag_timer_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<drivers::LcmDaq> daq_io_;
  std::mutex lcm_write_mutex_;
  std::atomic<bool> running_{true};
  std::thread lcm_thread_;
};

}  // namespace soilbin_twin::bridge
