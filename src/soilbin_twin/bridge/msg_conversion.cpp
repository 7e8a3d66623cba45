// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/msg_conversion.h"

#include "soilbin_twin/bridge/stream_health.h"

namespace soilbin_twin::bridge {

fusion::ImuMeasurement toImuMeasurement(const sensor_msgs::Imu& m) {
  fusion::ImuMeasurement s;
  s.time_s = m.header.stamp.toSec();
  s.accel_mps2 = {m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z};
  s.gyro_radps = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
  return s;
}

nav_msgs::Path toPath(const std::vector<double>& stamps_s, const std::vector<Eigen::Vector3d>& positions,
                      const std::vector<Eigen::Quaterniond>& orientations, const std::string& frame_id) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame_id;
    p.header.stamp = toRosTime(k < stamps_s.size() ? stamps_s[k] : 0.0);
    p.pose.position.x = positions[k].x();
    p.pose.position.y = positions[k].y();
    p.pose.position.z = positions[k].z();
    const Eigen::Quaterniond q = k < orientations.size() ? orientations[k] : Eigen::Quaterniond::Identity();
    p.pose.orientation.w = q.w();
    p.pose.orientation.x = q.x();
    p.pose.orientation.y = q.y();
    p.pose.orientation.z = q.z();
    path.poses.push_back(p);
  }
  if (!path.poses.empty()) path.header.stamp = path.poses.back().header.stamp;
  return path;
}

nav_msgs::Path toPath(const fusion::FusionResult& r, const std::string& frame_id) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> q;
  for (const auto& x : r.points) {
    t.push_back(x.time_s);
    p.push_back(x.position_m);
    q.push_back(x.orientation);
  }
  return toPath(t, p, q, frame_id);
}

}  // namespace soilbin_twin::bridge
