// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/imu_driver_node.h"

#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>

#include <soilbin_twin/ImuRaw.h>

namespace soilbin_twin::bridge {

ImuDriverNode::ImuDriverNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      daq_(drivers::DaqConfig::loadFile(requiredParam(pnh, "daq_config"))),
      params_(ImuDriverParams::loadFile(requiredParam(pnh, "node_config"))),
      model_(daq_.imu, 0),
      link_(nh_, pnh, {"imu", drivers::LcmChannels::kImu, daq_.clock, params_.stale_after_s, params_.diagnostics_period_s},
            mutex_) {
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("data_raw", 200);
  if (daq_.imu.mag_enabled) mag_pub_ = nh_.advertise<sensor_msgs::MagneticField>("mag", 200);
  raw_pub_ = nh_.advertise<ImuRaw>("raw", 200);
  link_.daq().onImu([this](const soilbin_lcm::imu_sample_t& s, double t) { onSample(s, t); });
  link_.start();
  ROS_INFO("imu driver on %s (%.0f Hz, magnetometer %s)", link_.url().c_str(), daq_.imu.rate_hz,
           daq_.imu.mag_enabled ? "on" : "off");
}

void ImuDriverNode::onSample(const soilbin_lcm::imu_sample_t& s, double host_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  ros::Time stamp;
  auto& health = link_.health();
  if (!health.accept(s.boot_id, static_cast<uint32_t>(s.sequence), s.device_time_us, host_s, stamp)) return;
  if (health.restarted())
    ROS_WARN("imu: the DAQ restarted (boot id %ld -> %ld): its sequence and clock are followed from sample %d",
             static_cast<long>(health.previousBootId()), static_cast<long>(s.boot_id), s.sequence);
  ImuRaw raw;
  raw.header.stamp = stamp;
  raw.header.frame_id = params_.frame_id;
  raw.device_time_us = s.device_time_us;
  raw.sequence = static_cast<uint32_t>(s.sequence);
  sensors::ImuRawSample r;
  r.device_time_us = s.device_time_us;
  r.sequence = raw.sequence;
  for (int i = 0; i < 3; ++i) {
    raw.accel_counts[i] = r.accel_counts[i] = s.accel_counts[i];
    raw.gyro_counts[i] = r.gyro_counts[i] = s.gyro_counts[i];
    raw.mag_counts[i] = r.mag_counts[i] = s.mag_counts[i];
  }
  raw.flags = r.flags = static_cast<uint8_t>(s.flags);
  raw_pub_.publish(raw);
  const auto si = model_.toSI(r);
  if (si.accel_saturated || si.gyro_saturated || !si.accel_mps2.allFinite() || !si.gyro_radps.allFinite()) {
    health.countFlagged();
    return;  // never passed on as good data
  }
  sensor_msgs::Imu m;
  m.header = raw.header;
  m.orientation.w = 1.0;
  m.orientation_covariance[0] = -1.0;  // no orientation estimate
  m.angular_velocity.x = si.gyro_radps.x();
  m.angular_velocity.y = si.gyro_radps.y();
  m.angular_velocity.z = si.gyro_radps.z();
  m.linear_acceleration.x = si.accel_mps2.x();
  m.linear_acceleration.y = si.accel_mps2.y();
  m.linear_acceleration.z = si.accel_mps2.z();
  for (int i = 0; i < 9; ++i) {
    m.angular_velocity_covariance[i] = params_.gyro_covariance[i];
    m.linear_acceleration_covariance[i] = params_.accel_covariance[i];
  }
  imu_pub_.publish(m);
  if (daq_.imu.mag_enabled && si.mag_valid) {
    sensor_msgs::MagneticField f;
    f.header = raw.header;
    f.magnetic_field.x = si.mag_tesla.x();
    f.magnetic_field.y = si.mag_tesla.y();
    f.magnetic_field.z = si.mag_tesla.z();
    mag_pub_.publish(f);
  }
}

}  // namespace soilbin_twin::bridge
