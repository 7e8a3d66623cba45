// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion::testdata {

/// Absolute path of a file under test/data/imu/ of the source tree (test/data/imu/README.md
/// gives each recording's origin and licence).
std::string imuDataPath(const std::string& relative);

/// A BROAD episode (test/data/imu/broad/broad14_episode*.csv.gz, CC BY 4.0): IMU samples plus
/// the optical motion capture (lab frame, z up) at every sample.
struct BroadEpisode {
  std::vector<ImuMeasurement> imu;
  std::vector<Eigen::Vector3d> omc_position_m;
  std::vector<Eigen::Quaterniond> omc_q_ws;  ///< sensor → ENU
};
BroadEpisode loadBroadEpisode(int episode);

/// The loaders read gzip-compressed CSV (`relative` names the .csv.gz file) and throw
/// std::runtime_error naming the file when it is missing, corrupt or short.
///
/// x-io CSV (Gait-Tracking short_walk.csv, Fusion sensor_data.csv): time [s], gyro [°/s],
/// accelerometer [g]; extra columns are ignored.
std::vector<ImuMeasurement> loadXioCsv(const std::string& relative);

/// AirbrakesV2 zplus/zminus: raw rows only (scaledAccel in g, scaledGyro in rad/s, ns stamps).
std::vector<ImuMeasurement> loadAirbrakesCsv(const std::string& relative);

/// Standard gravity used to convert g to m/s² [m/s²].
constexpr double kStandardGravity = 9.80665;

}  // namespace soilbin_twin::fusion::testdata
