// SPDX-License-Identifier: MIT
#pragma once

#include <nav_msgs/Path.h>
#include <sensor_msgs/Imu.h>

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "soilbin_twin/fusion/trajectory_fusion.h"

namespace soilbin_twin::bridge {

fusion::ImuMeasurement toImuMeasurement(const sensor_msgs::Imu& m);
/// nav_msgs/Path of a fusion result (stamps from the samples, orientation q_bin_sensor).
nav_msgs::Path toPath(const fusion::FusionResult& r, const std::string& frame_id);
/// nav_msgs/Path of positions and orientations with stamps.
nav_msgs::Path toPath(const std::vector<double>& stamps_s, const std::vector<Eigen::Vector3d>& positions,
                      const std::vector<Eigen::Quaterniond>& orientations, const std::string& frame_id);

}  // namespace soilbin_twin::bridge
