// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>

#include <mutex>

#include "soilbin_twin/bridge/driver_link.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/drivers/daq_config.h"
#include "soilbin_twin/sensors/imu_model.h"

namespace soilbin_twin::bridge {

/// Buried MARG/IMU: LCM samples → `data_raw` (sensor_msgs/Imu, no orientation:
/// orientation_covariance[0] = −1), `mag` (sensor_msgs/MagneticField, only when the
/// magnetometer is enabled) and `raw` (ImuRaw). Saturated samples are published on
/// `raw` only and counted in /diagnostics. A restarted DAQ (new boot id) is followed from
/// its first sample; silence, restarts and undecodable packets are in /diagnostics
/// (DriverLink).
class ImuDriverNode {
 public:
  ImuDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onSample(const soilbin_lcm::imu_sample_t& s, double host_s);

  ros::NodeHandle nh_;
  drivers::DaqConfig daq_;
  ImuDriverParams params_;
  sensors::ImuModel model_;
  std::mutex mutex_;
  ros::Publisher imu_pub_, mag_pub_, raw_pub_;
  DriverLink link_;  // last: its reading thread stops before the members it calls are gone
};

}  // namespace soilbin_twin::bridge
