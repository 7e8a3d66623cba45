// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/cart_driver_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>

#include <chrono>

#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/sensors/cart_model.h"

namespace soilbin_twin::bridge {

CartDriverNode::CartDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      daq_(drivers::DaqConfig::loadFile(requiredParam(pnh, "daq_config"))),
      params_(CartDriverParams::loadFile(requiredParam(pnh, "node_config"))),
      health_("cart", daq_.clock) {
  state_pub_ = nh_.advertise<CartState>("state", 100);
  // latched: a node that starts during a pass still learns of the pass in progress
  event_pub_ = ros::NodeHandle().advertise<RunEvent>("/run/events", 20, /*latch=*/true);
  diag_pub_ = ros::NodeHandle().advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  std::string url = drivers::kDefaultLcmUrl;
  pnh.param("lcm_url", url, url);
  daq_io_ = std::make_unique<drivers::LcmDaq>(url);
  daq_io_->onCartState([this](const soilbin_lcm::cart_state_t& s, double t) { onState(s, t); });
  run_srv_ = nh_.advertiseService("run_pass", &CartDriverNode::onRunPass, this);
  stop_srv_ = nh_.advertiseService("stop", &CartDriverNode::onStop, this);
  estop_srv_ = nh_.advertiseService("estop", &CartDriverNode::onEstop, this);
  reset_srv_ = nh_.advertiseService("reset", &CartDriverNode::onReset, this);
  heartbeat_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / daq_.heartbeat_rate_hz),
                                         &CartDriverNode::sendHeartbeat, this);
  tf_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / params_.tf_rate_hz), &CartDriverNode::publishTf, this);
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(params_.diagnostics_period_s),
                                    &CartDriverNode::publishDiagnostics, this);
  lcm_thread_ = std::thread([this] {
    while (running_) daq_io_->read(0.1);
  });
  ROS_INFO("cart driver on %s: speed [%.2f, %.2f] m/s, pass <= %.2f m, depth [%.2f, %.2f] m", url.c_str(),
           daq_.cart.min_speed_mps, daq_.cart.max_speed_mps, daq_.cart.measuring_section_length_m,
           daq_.cart.min_tool_depth_m, daq_.cart.max_tool_depth_m);
}

CartDriverNode::~CartDriverNode() {
  running_ = false;
  if (lcm_thread_.joinable()) lcm_thread_.join();
}

void CartDriverNode::publishEvent(uint8_t type, const ros::Time& stamp, const std::string& reason) {
  RunEvent e;
  e.header.stamp = stamp;
  e.header.frame_id = "bin";
  e.type = type;
  e.pass_id = state_.pass_id;
  e.tool = state_.tool;
  e.speed_mps = last_request_.speed_mps;
  e.distance_m = last_request_.distance_m;
  e.depth_m = state_.tool_depth_m;
  e.reason = reason;
  event_pub_.publish(e);
}

void CartDriverNode::onState(const soilbin_lcm::cart_state_t& s, double host_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  ros::Time stamp;
  if (!health_.accept(static_cast<uint32_t>(s.sequence), s.device_time_us, host_s, stamp)) return;
  CartState m;
  m.header.stamp = stamp;
  m.header.frame_id = "bin";
  m.position_m = s.encoder_ticks / daq_.cart.encoder_ticks_per_m;
  m.velocity_mps = s.velocity_mps;
  m.tool_depth_m = s.tool_depth_m;
  m.vp_depth_m = s.vertical_encoder_ticks / daq_.cart.vertical_ticks_per_m;
  m.tool = s.tool;
  m.encoder_ticks = s.encoder_ticks;
  m.vertical_encoder_ticks = s.vertical_encoder_ticks;
  m.phase = static_cast<uint8_t>(s.phase);
  m.stop_reason = sensors::toString(static_cast<sensors::StopReason>(s.stop_reason));
  m.limit_start = s.limit_start;
  m.limit_end = s.limit_end;
  m.estop = s.estop;
  m.pass_id = s.pass_id;
  m.vp_point = s.vp_point;
  if (!std::isfinite(m.velocity_mps)) {
    health_.countFlagged();
    return;
  }
  state_ = m;
  have_state_ = true;
  state_pub_.publish(m);
  // Run events from the DAQ's own pass bookkeeping.
  if (last_pass_id_ < 0) last_pass_id_ = s.pass_id;  // passes before we started are not ours
  if (s.pass_id > last_pass_id_) {
    last_pass_id_ = s.pass_id;
    pass_open_ = true;
    last_vp_point_ = -1;
    publishEvent(RunEvent::START, stamp, "");
  }
  if (pass_open_ && s.vp_point != last_vp_point_) {
    if (last_vp_point_ >= 0) publishEvent(RunEvent::MARK, stamp, "vp_push_end " + std::to_string(last_vp_point_));
    if (s.vp_point >= 0) publishEvent(RunEvent::MARK, stamp, "vp_push_start " + std::to_string(s.vp_point));
    last_vp_point_ = s.vp_point;
  }
  if (pass_open_ && m.phase == CartState::PHASE_STOPPED) {
    pass_open_ = false;
    publishEvent(RunEvent::END, stamp, m.stop_reason);
  }
  state_changed_.notify_all();
}

void CartDriverNode::sendCommand(int8_t command, const std::string& tool, double speed, double distance,
                                 double depth) {
  soilbin_lcm::cart_command_t c;
  c.host_time_us = static_cast<int64_t>(drivers::wallTimeS() * 1e6);
  c.sequence = ++command_sequence_;
  c.command = command;
  c.tool = tool;
  c.speed_mps = speed;
  c.pass_length_m = distance;
  c.tool_depth_m = depth;
  std::lock_guard<std::mutex> lock(lcm_write_mutex_);
  daq_io_->write(c);
}

bool CartDriverNode::onRunPass(RunPass::Request& req, RunPass::Response& res) {
  sensors::PassRequest p{req.tool, req.speed_mps, req.distance_m, req.depth_m};
  res.accepted = false;
  res.reason = sensors::checkPassRequest(p, daq_.cart);
  std::unique_lock<std::mutex> lock(mutex_);
  if (res.reason.empty() && !have_state_) res.reason = "no cart state from the DAQ yet (is it running?)";
  if (res.reason.empty() && state_.estop) res.reason = "e-stop is latched; call the reset service first";
  if (res.reason.empty() && (state_.phase == CartState::PHASE_RUNNING || state_.phase == CartState::PHASE_STOPPING))
    res.reason = "a pass is running";
  if (!res.reason.empty()) {
    ROS_WARN("run_pass refused: %s", res.reason.c_str());
    return true;
  }
  const int32_t previous = state_.pass_id;
  last_request_ = req;
  lock.unlock();
  sendCommand(soilbin_lcm::cart_command_t::START, req.tool, req.speed_mps, req.distance_m, req.depth_m);
  lock.lock();
  res.command_sequence = command_sequence_;
  const bool started = state_changed_.wait_for(
      lock, std::chrono::duration<double>(params_.start_timeout_s), [&] { return state_.pass_id > previous; });
  res.accepted = started;
  res.reason = started ? "started pass " + std::to_string(state_.pass_id)
                       : "the DAQ did not start the pass within " + std::to_string(params_.start_timeout_s) + " s";
  ROS_INFO("run_pass %s %.3f m/s %.3f m %.3f m: %s", req.tool.c_str(), req.speed_mps, req.distance_m, req.depth_m,
           res.reason.c_str());
  return true;
}

bool CartDriverNode::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  sendCommand(soilbin_lcm::cart_command_t::STOP, "", 0, 0, 0);
  res.success = true;
  res.message = "stop sent";
  return true;
}

bool CartDriverNode::onEstop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  sendCommand(soilbin_lcm::cart_command_t::ESTOP, "", 0, 0, 0);
  res.success = true;
  res.message = "e-stop sent";
  ROS_WARN("e-stop sent to the cart");
  return true;
}

bool CartDriverNode::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  sendCommand(soilbin_lcm::cart_command_t::RESET, "", 0, 0, 0);
  res.success = true;
  res.message = "reset sent";
  return true;
}

void CartDriverNode::sendHeartbeat(const ros::WallTimerEvent&) {
  soilbin_lcm::heartbeat_t hb;
  hb.time_us = static_cast<int64_t>(drivers::wallTimeS() * 1e6);
  hb.sequence = ++heartbeat_sequence_;
  hb.source = "cart_driver";
  std::lock_guard<std::mutex> lock(lcm_write_mutex_);
  daq_io_->writeHostHeartbeat(hb);
}

void CartDriverNode::publishTf(const ros::WallTimerEvent&) {
  CartState s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_state_) return;
    s = state_;
  }
  const ros::Time stamp = ros::Time::now();
  auto make = [&](const std::string& parent, const std::string& child, double x, double y, double z) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform.translation.x = x;
    t.transform.translation.y = y;
    t.transform.translation.z = z;
    t.transform.rotation.w = 1.0;
    return t;
  };
  std::vector<geometry_msgs::TransformStamped> tfs;
  tfs.push_back(make("bin", "cart", s.position_m, 0.0, 0.0));
  const auto& h = params_.hp_cone_offset_m;
  const auto& w = params_.sweep_offset_m;
  const auto& v = params_.vp_cone_offset_m;
  tfs.push_back(make("cart", "hp_cone", h.x(), h.y(), h.z() - s.tool_depth_m));
  tfs.push_back(make("cart", "sweep", w.x(), w.y(), w.z() - s.tool_depth_m));
  tfs.push_back(make("cart", "vp_cone", v.x(), v.y(), v.z() - s.vp_depth_m));
  tf_.sendTransform(tfs);
}

void CartDriverNode::publishDiagnostics(const ros::WallTimerEvent&) {
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  a.status.push_back(health_.status(daq_io_->url()));
  diag_pub_.publish(a);
}

}  // namespace soilbin_twin::bridge
