// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion::testdata {

/// Absolute path of a file under shared/data/imu/.
std::string imuDataPath(const std::string& relative);

/// A BROAD episode (shared/data/imu/broad/broad14_episode*.csv, CC BY 4.0): IMU samples plus
/// the optical motion capture (lab frame, z up) at every sample.
struct BroadEpisode {
  std::vector<ImuMeasurement> imu;
  std::vector<Eigen::Vector3d> omc_position_m;
  std::vector<Eigen::Quaterniond> omc_q_ws;  ///< sensor → ENU
};
BroadEpisode loadBroadEpisode(int episode);

/// x-io CSV (Gait-Tracking short_walk.csv, Fusion sensor_data.csv): time [s], gyro [°/s],
/// accelerometer [g]; extra columns are ignored.
std::vector<ImuMeasurement> loadXioCsv(const std::string& relative);

/// AirbrakesV2 zplus/zminus: raw rows only (scaledAccel in g, scaledGyro in rad/s, ns stamps).
std::vector<ImuMeasurement> loadAirbrakesCsv(const std::string& relative);

/// Standard gravity used to convert g to m/s² [m/s²].
constexpr double kStandardGravity = 9.80665;

}  // namespace soilbin_twin::fusion::testdata
