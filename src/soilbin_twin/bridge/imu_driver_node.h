// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/bridge/stream_health.h"
#include "soilbin_twin/drivers/daq_config.h"
#include "soilbin_twin/drivers/lcm_daq.h"
#include "soilbin_twin/sensors/imu_model.h"

namespace soilbin_twin::bridge {

/// Buried MARG/IMU: LCM samples → `data_raw` (sensor_msgs/Imu, no orientation:
/// orientation_covariance[0] = −1), `mag` (sensor_msgs/MagneticField, only when the
/// magnetometer is enabled) and `raw` (ImuRaw). Saturated samples are published on
/// `raw` only and counted in /diagnostics.
class ImuDriverNode {
 public:
  ImuDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~ImuDriverNode();

 private:
  void onSample(const soilbin_lcm::imu_sample_t& s, double host_s);
  void publishDiagnostics(const ros::WallTimerEvent&);

  ros::NodeHandle nh_;
  drivers::DaqConfig daq_;
  ImuDriverParams params_;
  sensors::ImuModel model_;
  StreamHealth health_;
  std::mutex mutex_;
  ros::Publisher imu_pub_, mag_pub_, raw_pub_, diag_pub_;
  ros::WallTimer diag_timer_;
  std::unique_ptr<drivers::LcmDaq> daq_io_;
  std::atomic<bool> running_{true};
  std::thread lcm_thread_;
};

}  // namespace soilbin_twin::bridge
