// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion {

/// Quaternion conventions: Hamilton, `q_ws` rotates sensor-frame vectors into the world frame
/// (body with respect to world, docs/STYLE.md §3); the world frame is z up.

/// Unit quaternion of the rotation vector `rotation_rad` (axis * angle [rad]), closed form
/// (OpenShoe's mechanisation, docs/FUSION.md §1.5).
Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_rad);
/// Rotation vector [rad] of a unit quaternion (angle in [0, pi]).
Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q);

/// Orientation q_ws of a sensor at rest whose mean specific force is `mean_accel_mps2`
/// (sensor frame): world z is the measured up direction; world x is the sensor x axis
/// projected on the horizontal (sensor y if x is within 10° of vertical), turned by `yaw_rad`
/// about world z. Throws std::invalid_argument if the vector is zero or not finite.
Eigen::Quaterniond alignToGravity(const Eigen::Vector3d& mean_accel_mps2, double yaw_rad);

/// Smallest rotation that turns the direction of `measured_up` (world frame) onto +z: the
/// tilt correction of a rest. Its axis is horizontal, so it leaves the heading unchanged.
Eigen::Quaterniond levelingCorrection(const Eigen::Vector3d& measured_up);

/// Strapdown attitude from the gyroscope only: q_k = q_{k-1} ⊗ Exp(w̄ dt) with
/// w̄ = (w_{k-1} + w_k)/2 - (b_{k-1} + b_k)/2 and dt from the stamps (trapezoidal rate).
/// `bias_radps` holds one bias per sample (same size as `samples`). Returns one q_ws per sample.
std::vector<Eigen::Quaterniond> integrateGyro(const std::vector<ImuMeasurement>& samples,
                                              const std::vector<Eigen::Vector3d>& bias_radps,
                                              const Eigen::Quaterniond& q0_ws);

}  // namespace soilbin_twin::fusion
