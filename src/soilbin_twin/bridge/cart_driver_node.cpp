// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/cart_driver_node.h"

#include <diagnostic_msgs/KeyValue.h>
#include <geometry_msgs/TransformStamped.h>

#include <chrono>
#include <cstdio>

#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/sensors/cart_model.h"

namespace soilbin_twin::bridge {

CartDriverNode::CartDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      daq_(drivers::DaqConfig::loadFile(requiredParam(pnh, "daq_config"))),
      params_(CartDriverParams::loadFile(requiredParam(pnh, "node_config"))),
      boot_id_(drivers::newBootId()),
      link_(nh_, pnh,
            {"cart", drivers::LcmChannels::kCartState, daq_.clock, params_.stale_after_s, params_.diagnostics_period_s},
            mutex_) {
  state_pub_ = nh_.advertise<CartState>("state", 100);
  // latched: a node that starts during a pass still learns of the pass in progress
  event_pub_ = ros::NodeHandle().advertise<RunEvent>("/run/events", 20, /*latch=*/true);
  link_.daq().onCartState([this](const soilbin_lcm::cart_state_t& s, double t) { onState(s, t); });
  link_.onTick = [this](double now_s) { checkDaq(now_s); };
  link_.moreStatus = [this](std::vector<diagnostic_msgs::DiagnosticStatus>& out) { linkStatus(out); };
  run_srv_ = nh_.advertiseService("run_pass", &CartDriverNode::onRunPass, this);
  stop_srv_ = nh_.advertiseService("stop", &CartDriverNode::onStop, this);
  estop_srv_ = nh_.advertiseService("estop", &CartDriverNode::onEstop, this);
  reset_srv_ = nh_.advertiseService("reset", &CartDriverNode::onReset, this);
  tf_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / params_.tf_rate_hz), &CartDriverNode::publishTf, this);
  link_.start();
  heartbeat_thread_ = std::thread([this] {
    const auto period = std::chrono::duration<double>(1.0 / daq_.heartbeat_rate_hz);
    auto next = std::chrono::steady_clock::now();
    while (running_) {
      sendHeartbeat();
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // after a stall: on from now, no burst
      std::this_thread::sleep_until(next);
    }
  });
  ROS_INFO("cart driver on %s (boot id %ld): speed [%.2f, %.2f] m/s, pass <= %.2f m, depth [%.2f, %.2f] m; the DAQ "
           "counts as lost after %.2f s without cart state", link_.url().c_str(), static_cast<long>(boot_id_),
           daq_.cart.min_speed_mps, daq_.cart.max_speed_mps, daq_.cart.measuring_section_length_m,
           daq_.cart.min_tool_depth_m, daq_.cart.max_tool_depth_m, params_.daq_lost_after_s);
}

CartDriverNode::~CartDriverNode() {
  running_ = false;
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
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
  auto& health = link_.health();
  if (!health.accept(s.boot_id, static_cast<uint32_t>(s.sequence), s.device_time_us, host_s, stamp)) return;
  last_lcm_state_ = s;
  if (health.restarted()) {
    ROS_WARN("cart: the DAQ restarted (boot id %ld -> %ld): its sequence and clock are followed from its first "
             "state; its pass ids start again at %d", static_cast<long>(health.previousBootId()),
             static_cast<long>(s.boot_id), s.pass_id);
    if (pass_open_) {
      pass_open_ = false;
      publishEvent(RunEvent::END, state_.header.stamp, "daq_restarted");
    }
    last_pass_id_ = s.pass_id;  // passes of the new DAQ before this state are not ours
  }
  if (daq_lost_) {
    daq_lost_ = false;
    ROS_WARN("cart: cart state from the DAQ again; passes can be run");
  }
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
    health.countFlagged();
    return;
  }
  state_ = m;
  have_state_ = true;
  state_pub_.publish(m);
  // Run events from the DAQ's own pass bookkeeping.
  if (last_pass_id_ < 0) {
    last_pass_id_ = s.pass_id;  // passes before this driver started are not its own, except:
    const bool moving = m.phase == CartState::PHASE_RUNNING || m.phase == CartState::PHASE_STOPPING;
    if (moving) {  // a pass in progress (this driver was restarted during it): its END is ours
      pass_open_ = true;
      ROS_WARN("cart: pass %d is in progress; this driver publishes its END", s.pass_id);
    } else if (m.phase == CartState::PHASE_STOPPED && m.stop_reason == "heartbeat_lost" && s.pass_id > 0) {
      // The DAQ stopped it because the host fell silent: the driver before this one died during
      // the pass, and its END was never published.
      ROS_WARN("cart: pass %d was stopped by the DAQ (heartbeat_lost) while no cart driver ran; its END is published "
               "now", s.pass_id);
      publishEvent(RunEvent::END, stamp, m.stop_reason);
    }
  }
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
  c.boot_id = boot_id_;
  std::lock_guard<std::mutex> lock(lcm_write_mutex_);
  link_.daq().write(c);
}

bool CartDriverNode::onRunPass(RunPass::Request& req, RunPass::Response& res) {
  sensors::PassRequest p{req.tool, req.speed_mps, req.distance_m, req.depth_m};
  res.accepted = false;
  res.reason = sensors::checkPassRequest(p, daq_.cart);
  std::unique_lock<std::mutex> lock(mutex_);
  if (res.reason.empty() && !have_state_) res.reason = "no cart state from the DAQ yet (is it running?)";
  if (res.reason.empty() && daq_lost_) {
    char why[160];
    std::snprintf(why, sizeof(why), "the DAQ is lost: no cart state for %.1f s (is it running? see /diagnostics)",
                  link_.health().silenceS(drivers::wallTimeS()));
    res.reason = why;
  }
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
  res.pass_id = started ? state_.pass_id : -1;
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

void CartDriverNode::sendHeartbeat() {
  soilbin_lcm::heartbeat_t hb;
  hb.time_us = static_cast<int64_t>(drivers::wallTimeS() * 1e6);
  hb.sequence = ++heartbeat_sequence_;
  hb.source = "cart_driver";
  hb.boot_id = boot_id_;
  std::lock_guard<std::mutex> lock(lcm_write_mutex_);
  link_.daq().writeHostHeartbeat(hb);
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

void CartDriverNode::checkDaq(double now_s) {
  if (!have_state_ || daq_lost_ || link_.health().silenceS(now_s) <= params_.daq_lost_after_s) return;
  daq_lost_ = true;
  ++daq_losses_;
  ROS_ERROR("cart: the DAQ is lost: no cart state for %.2f s%s", link_.health().silenceS(now_s),
            pass_open_ ? "; pass ended (daq_lost), STOP sent" : "");
  if (pass_open_) {
    pass_open_ = false;
    publishEvent(RunEvent::END, state_.header.stamp, "daq_lost");  // stamped with the last state measured
    // If only the way back is broken, the cart must not go on with nobody recording it.
    sendCommand(soilbin_lcm::cart_command_t::STOP, "", 0, 0, 0);
  }
  link_.publishDiagnosticsLocked();
  state_changed_.notify_all();
}

void CartDriverNode::linkStatus(std::vector<diagnostic_msgs::DiagnosticStatus>& out) const {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = "cart DAQ link";
  st.hardware_id = link_.url();
  const auto& s = last_lcm_state_;
  const bool follows_us = have_state_ && s.host_boot_id == boot_id_;
  const bool problems = daq_losses_ > 0 || s.host_restarts > 0 || s.undecodable_packets > 0 ||
                        link_.health().restarts() > 0;
  st.level = daq_lost_                 ? diagnostic_msgs::DiagnosticStatus::ERROR
             : !have_state_            ? diagnostic_msgs::DiagnosticStatus::STALE
             : problems || !follows_us ? diagnostic_msgs::DiagnosticStatus::WARN
                                       : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = daq_lost_     ? "the DAQ is lost (no cart state for more than " + std::to_string(params_.daq_lost_after_s) + " s)"
               : !have_state_ ? "no cart state yet"
               : !follows_us  ? "the DAQ has not yet heard this driver's commands or heartbeat"
               : problems     ? "the link had faults (see the counts)"
                              : "ok";
  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    st.values.push_back(x);
  };
  kv("daq_lost", daq_lost_ ? "true" : "false");
  kv("daq_losses", std::to_string(daq_losses_));
  kv("daq_restarts", std::to_string(link_.health().restarts()));
  kv("daq_boot_id", std::to_string(s.boot_id));
  kv("driver_boot_id", std::to_string(boot_id_));
  kv("daq_follows_driver_boot_id", std::to_string(s.host_boot_id));
  kv("driver_restarts_seen_by_daq", std::to_string(s.host_restarts));
  kv("daq_undecodable_packets", std::to_string(s.undecodable_packets));
  kv("daq_last_accepted_command", std::to_string(s.command_sequence));
  out.push_back(st);
}

}  // namespace soilbin_twin::bridge
