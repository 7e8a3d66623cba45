// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

namespace soilbin_twin::fusion {

/// One IMU sample as the fusion consumes it, in SI units and the sensor frame.
///
/// Conventions: `accel_mps2` is the specific force f = R_ws^T (a_w - g_w), so a sensor at
/// rest reads +|g| along its up axis; `gyro_radps` is the body angular rate of the sensor
/// frame with respect to the world, expressed in the sensor frame. The magnetometer is
/// optional (off near the steel tool, docs/FUSION.md §5): when AttitudeConfig::use_magnetometer is
/// set, valid samples of the calibration rest fix the initial heading.
struct ImuMeasurement {
  double time_s = 0.0;                                   ///< sample time [s], any origin
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< specific force [m/s²]
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate [rad/s]
  Eigen::Vector3d mag_tesla = Eigen::Vector3d::Zero();   ///< magnetic field [T], sensor frame
  bool mag_valid = false;        ///< mag_tesla holds a measurement
  bool accel_saturated = false;  ///< the driver saw an accelerometer axis at full scale
  bool gyro_saturated = false;   ///< the driver saw a gyroscope axis at full scale
};

}  // namespace soilbin_twin::fusion
