// SPDX-License-Identifier: MIT
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "soilbin_twin/bridge/stream_health.h"
#include "soilbin_twin/core/device_clock_mapper.h"
#include "soilbin_twin/drivers/lcm_daq.h"

namespace soilbin_twin::bridge {

/// The LCM side of a driver node, the same for the gauge, IMU and cart drivers: the LcmDaq
/// on the private parameter `lcm_url` and its reading thread, the health of the one stream
/// the driver reads, and /diagnostics: every `diagnostics_period_s`, and at once (checked
/// every 0.1 s) when the stream goes stale or comes back. Packets of the stream's channel
/// that do not decode are counted in the status and logged at most once per 10 s.
///
/// `mutex` is the node's: the driver holds it while it uses health() in its LCM callback,
/// and the link holds it while it reads the health or calls `onTick`.
class DriverLink {
 public:
  struct Settings {
    std::string name;       ///< status name, e.g. "gauge hp_cone"
    std::string channel;    ///< LCM channel of the stream (LcmChannels)
    core::ClockMapperConfig clock;
    double stale_after_s = 0.5;
    double diagnostics_period_s = 1.0;
  };
  DriverLink(ros::NodeHandle& nh, const ros::NodeHandle& pnh, Settings settings, std::mutex& mutex);
  ~DriverLink();

  drivers::LcmDaq& daq() { return *daq_; }
  StreamHealth& health() { return health_; }
  const StreamHealth& health() const { return health_; }
  const std::string& url() const { return url_; }
  /// Starts reading LCM (after the driver has registered its callbacks).
  void start();

  /// Called every 0.1 s with the host time [s], the node's mutex held.
  std::function<void(double now_s)> onTick;
  /// More statuses for the same /diagnostics message (the node's mutex held).
  std::function<void(std::vector<diagnostic_msgs::DiagnosticStatus>&)> moreStatus;
  /// Publishes /diagnostics now; call with the node's mutex held.
  void publishDiagnosticsLocked();

 private:
  void tick(const ros::WallTimerEvent&);
  void periodic(const ros::WallTimerEvent&);

  Settings settings_;
  std::mutex& mutex_;
  StreamHealth health_;
  std::string url_;
  ros::Publisher diag_pub_;
  ros::WallTimer tick_timer_, diag_timer_;
  std::unique_ptr<drivers::LcmDaq> daq_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace soilbin_twin::bridge
