// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/gauge_driver_node.h"

#include <geometry_msgs/WrenchStamped.h>

#include <soilbin_twin/GaugeRaw.h>
#include <soilbin_twin/PenetrationResistance.h>

namespace soilbin_twin::bridge {
namespace {
drivers::DaqConfig loadDaq(const ros::NodeHandle& pnh) {
  return drivers::DaqConfig::loadFile(requiredParam(pnh, "daq_config"));
}
int channelOf(const ros::NodeHandle& pnh) {
  const std::string g = requiredParam(pnh, "gauge");
  const int ch = drivers::gaugeChannelFromName(g);
  if (ch < 0)
    throw std::runtime_error("parameter '" + pnh.resolveName("gauge") + "' = '" + g +
                             "' is not a gauge; allowed: hp_cone, sweep, vp");
  return ch;
}
}  // namespace

GaugeDriverNode::GaugeDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      channel_(channelOf(pnh)),
      daq_(loadDaq(pnh)),
      params_(GaugeDriverParams::loadFile(requiredParam(pnh, "node_config"))),
      model_(daq_.gauges[channel_], 0),
      link_(nh_, pnh,
            {std::string("gauge ") + drivers::gaugeName(channel_), drivers::LcmChannels::kGauge, daq_.clock,
             params_.stale_after_s, params_.diagnostics_period_s},
            mutex_) {
  frame_id_ = channel_ == drivers::kHpCone ? "hp_cone" : channel_ == drivers::kSweep ? "sweep" : "vp_cone";
  pnh.param("frame_id", frame_id_, frame_id_);
  force_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("force", 100);
  if (channel_ != drivers::kSweep) resistance_pub_ = nh_.advertise<PenetrationResistance>("resistance", 100);
  raw_pub_ = nh_.advertise<GaugeRaw>("raw", 100);
  event_sub_ = ros::NodeHandle().subscribe("/run/events", 10, &GaugeDriverNode::onRunEvent, this);
  cart_sub_ = ros::NodeHandle().subscribe("/cart/state", 10, &GaugeDriverNode::onCartState, this);
  link_.daq().onGauge([this](const soilbin_lcm::strain_gauge_sample_t& s, double t) { onSample(s, t); });
  link_.start();
  ROS_INFO("gauge driver '%s' on %s, tare window %.2f s", drivers::gaugeName(channel_), link_.url().c_str(),
           params_.tare_window_s);
}

void GaugeDriverNode::onSample(const soilbin_lcm::strain_gauge_sample_t& s, double host_s) {
  if (s.channel != channel_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ros::Time stamp;
  auto& health = link_.health();
  if (!health.accept(s.boot_id, static_cast<uint32_t>(s.sequence), s.device_time_us, host_s, stamp)) return;
  if (health.restarted())
    ROS_WARN("gauge %s: the DAQ restarted (boot id %ld -> %ld): its sequence and clock are followed from sample %d",
             drivers::gaugeName(channel_), static_cast<long>(health.previousBootId()), static_cast<long>(s.boot_id),
             s.sequence);
  GaugeRaw raw;
  raw.header.stamp = stamp;
  raw.header.frame_id = frame_id_;
  raw.device_time_us = s.device_time_us;
  raw.sequence = static_cast<uint32_t>(s.sequence);
  raw.channel = s.channel;
  raw.raw_counts = s.raw_counts;
  raw_pub_.publish(raw);
  recent_.emplace_back(stamp, s.raw_counts);
  while (!recent_.empty() && (stamp - recent_.front().first).toSec() > 10.0 * params_.tare_window_s + 1.0)
    recent_.pop_front();

  const auto reading = model_.toSI(s.raw_counts);
  const bool valid = !reading.saturated && std::isfinite(reading.force_n);
  if (!valid) health.countFlagged();
  if (valid) {
    geometry_msgs::WrenchStamped w;
    w.header = raw.header;
    if (channel_ == drivers::kVerticalPenetrometer) w.wrench.force.z = reading.force_n;  // soil pushes up
    else w.wrench.force.x = -reading.force_n;  // soil resists the motion along +x
    force_pub_.publish(w);
  }
  if (channel_ != drivers::kSweep) {
    PenetrationResistance r;
    r.header = raw.header;
    r.force_n = reading.force_n;
    r.projected_area_m2 = daq_.projected_area_m2[channel_];
    r.resistance_pa = reading.force_n / r.projected_area_m2;
    const CartState cart = cartAt(stamp);
    if (channel_ == drivers::kHpCone) {
      r.depth_m = cart.tool_depth_m;
      r.displacement_m = cart.position_m;
    } else {
      r.depth_m = cart.vp_depth_m;
      r.displacement_m = cart.vp_depth_m;
    }
    r.valid = valid;
    resistance_pub_.publish(r);
  }
}

void GaugeDriverNode::onRunEvent(const RunEvent::ConstPtr& e) {
  if (e->type != RunEvent::START) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<int32_t> window;
  for (const auto& [t, c] : recent_)
    if (t <= e->header.stamp && (e->header.stamp - t).toSec() <= params_.tare_window_s) window.push_back(c);
  if (window.empty()) {
    ROS_WARN("gauge %s: no samples in the %.2f s before pass %d started; tare unchanged (%.3f N)",
             drivers::gaugeName(channel_), params_.tare_window_s, e->pass_id, model_.tareN());
    return;
  }
  model_.tare(window);
  ROS_INFO("gauge %s: tare %.3f N from %zu samples (pass %d)", drivers::gaugeName(channel_),
           model_.tareN(), window.size(), e->pass_id);
}

void GaugeDriverNode::onCartState(const CartState::ConstPtr& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  cart_history_.push_back(*s);
  while (cart_history_.size() > 300) cart_history_.pop_front();  // 3 s at 100 Hz
}

CartState GaugeDriverNode::cartAt(const ros::Time& stamp) const {
  if (cart_history_.empty()) return CartState();
  const CartState& newest = cart_history_.back();
  if (stamp >= newest.header.stamp) {  // not arrived yet: move on with the speed, at most 0.1 s
    CartState c = newest;
    c.position_m += c.velocity_mps * std::min(0.1, (stamp - newest.header.stamp).toSec());
    return c;
  }
  for (std::size_t k = cart_history_.size() - 1; k > 0; --k) {
    const CartState& a = cart_history_[k - 1];
    const CartState& b = cart_history_[k];
    if (a.header.stamp <= stamp) {
      const double span = (b.header.stamp - a.header.stamp).toSec();
      const double f = span > 0 ? (stamp - a.header.stamp).toSec() / span : 0.0;
      CartState c = a;
      c.position_m = a.position_m + f * (b.position_m - a.position_m);
      c.vp_depth_m = a.vp_depth_m + f * (b.vp_depth_m - a.vp_depth_m);
      return c;
    }
  }
  return cart_history_.front();
}

}  // namespace soilbin_twin::bridge
