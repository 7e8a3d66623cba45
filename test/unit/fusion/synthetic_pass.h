// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <random>
#include <vector>

#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::fusion::testdata {

/// One project-like pass of the buried sensor: rest, a drag by the passing tool, rest.
/// Position (world, z up): x = dx mj(u), y = dy mj(u), z = dz mj(u) + (h - dz/2) b(u), with the
/// minimum-jerk step mj(u) = 10u³ - 15u⁴ + 6u⁵ and the bump b(u) = 64 u³ (1-u)³ (peak 1 at
/// u = 1/2), u = (t - t_start) / motion_s; both have zero velocity and acceleration at the ends.
/// Attitude q_ws(t) = Exp(a1 θ1 mj(u)) Exp(a2 θ2 b(u)) q0 (a net turn plus a wobble), so the
/// body rate is exact: ω_w = a1 θ1' + Exp(a1 θ1 mj) a2 θ2', ω_s = q_ws⁻¹ ω_w.
struct PassSpec {
  double rate_hz = 150.0;
  double rest_before_s = 3.0;
  double motion_s = 2.5;
  double rest_after_s = 2.0;
  Eigen::Vector3d displacement_m = Eigen::Vector3d(0.8, 0.05, 0.05);  ///< end - start [m]
  double lift_peak_m = 0.08;  ///< extra height at mid-motion [m]
  Eigen::Vector3d turn_axis = Eigen::Vector3d::UnitY();
  double turn_rad = 0.1;      ///< net rotation at the end [rad]
  Eigen::Vector3d wobble_axis = Eigen::Vector3d::UnitX();
  double wobble_rad = 0.1;    ///< peak back-and-forth rotation [rad]
  Eigen::Quaterniond q0_ws = Eigen::Quaterniond::Identity();  ///< initial attitude
  /// Soil vibration added to the position during the motion: A sin(2π f t') sin²(π u) along
  /// `vibration_axis` (t' from the motion start) [m], [Hz]; 0 = none.
  double vibration_amplitude_m = 0.0;
  double vibration_hz = 15.0;
  Eigen::Vector3d vibration_axis = Eigen::Vector3d(1.0, 0.0, 1.0);
  double gravity_mps2 = 9.80665;
};

/// The truth at one sample.
struct TruthSample {
  double time_s = 0.0;
  Eigen::Vector3d position_m, velocity_mps, accel_mps2;  ///< world frame
  Eigen::Quaterniond q_ws;
  Eigen::Vector3d specific_force_mps2;  ///< sensor frame, +g on the up axis at rest
  Eigen::Vector3d gyro_radps;           ///< sensor frame
};

std::vector<TruthSample> generatePass(const PassSpec& spec);

/// A random pass within the paper's ranges: 0.4-1.1 m forward, 20-140 mm up, 40-70 mm
/// sideways, dragged at a mean 0.3-0.5 m/s, net turn up to 15°, wobble up to 10°, initial tilt
/// up to 20° and any heading.
PassSpec randomPass(std::mt19937& rng);

/// Ideal IMU samples of the truth (no noise): for exact checks.
std::vector<ImuMeasurement> idealImu(const std::vector<TruthSample>& truth);

/// Truth positions relative to the start, in the fusion's output frame: x along the start
/// sensor x axis projected on the horizontal (FrameConfig with yaw 0), origin at the start.
std::vector<Eigen::Vector3d> truthInFusionFrame(const std::vector<TruthSample>& truth);

}  // namespace soilbin_twin::fusion::testdata
