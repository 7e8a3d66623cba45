// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/driver_link.h"

#include <diagnostic_msgs/DiagnosticArray.h>

namespace soilbin_twin::bridge {

DriverLink::DriverLink(ros::NodeHandle& nh, const ros::NodeHandle& pnh, Settings settings, std::mutex& mutex)
    : settings_(std::move(settings)),
      mutex_(mutex),
      health_(settings_.name, settings_.clock, settings_.stale_after_s, settings_.channel) {
  url_ = drivers::kDefaultLcmUrl;
  pnh.param("lcm_url", url_, url_);
  daq_ = std::make_unique<drivers::LcmDaq>(url_);
  const std::string name = settings_.name;
  daq_->onUndecodable([name](const std::string& channel, std::size_t bytes, uint64_t count) {
    ROS_WARN_THROTTLE(10.0, "%s: %lu packet(s) on %s did not decode (latest %zu bytes); dropped and counted in "
                      "/diagnostics (this message at most every 10 s)",
                      name.c_str(), static_cast<unsigned long>(count), channel.c_str(), bytes);
  });
  diag_pub_ = ros::NodeHandle().advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  tick_timer_ = nh.createWallTimer(ros::WallDuration(0.1), &DriverLink::tick, this);
  diag_timer_ = nh.createWallTimer(ros::WallDuration(settings_.diagnostics_period_s), &DriverLink::periodic, this);
}

DriverLink::~DriverLink() {
  tick_timer_.stop();  // waits for a callback in progress
  diag_timer_.stop();
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void DriverLink::start() {
  thread_ = std::thread([this] {
    while (running_) daq_->read(0.1);
  });
}

void DriverLink::publishDiagnosticsLocked() {
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  health_.setUndecodable(daq_->undecodable(settings_.channel));
  a.status.push_back(health_.status(url_, drivers::wallTimeS()));
  if (moreStatus) moreStatus(a.status);
  diag_pub_.publish(a);
}

void DriverLink::tick(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = drivers::wallTimeS();
  if (health_.staleChanged(now)) {
    if (health_.stale(now))
      ROS_ERROR("%s: no sample on %s for %.2f s: the DAQ is lost or stopped", settings_.name.c_str(),
                settings_.channel.c_str(), health_.silenceS(now));
    else
      ROS_INFO("%s: samples on %s again", settings_.name.c_str(), settings_.channel.c_str());
    publishDiagnosticsLocked();
  }
  if (onTick) onTick(now);
}

void DriverLink::periodic(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  publishDiagnosticsLocked();
}

}  // namespace soilbin_twin::bridge
