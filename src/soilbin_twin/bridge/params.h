// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

#include <ros/node_handle.h>

namespace soilbin_twin::bridge {

/// config/gauge_driver.yaml
struct GaugeDriverParams {
  double tare_window_s = 0.5;       ///< samples before the pass start averaged for the tare [s]
  double diagnostics_period_s = 1.0;
  double stale_after_s = 0.5;       ///< a stream silent this long is stale: /diagnostics ERROR at once [s]
  static GaugeDriverParams loadFile(const std::string& path);
};

/// config/imu_driver.yaml
struct ImuDriverParams {
  std::string frame_id = "sensor_imu";
  std::array<double, 9> accel_covariance{};  ///< row-major [m²/s⁴]
  std::array<double, 9> gyro_covariance{};   ///< row-major [rad²/s²]
  double diagnostics_period_s = 1.0;
  double stale_after_s = 0.5;  ///< a stream silent this long is stale: /diagnostics ERROR at once [s]
  static ImuDriverParams loadFile(const std::string& path);
};

/// config/cart_driver.yaml
struct CartDriverParams {
  double start_timeout_s = 1.0;  ///< the DAQ must report the new pass within this [s]
  double tf_rate_hz = 50.0;
  /// Tool reference points in the cart frame at zero depth [m]; the driver lowers them by
  /// the tool depth (bin frame z = 0 at the soil surface).
  Eigen::Vector3d hp_cone_offset_m{0.0, 0.0, 0.0};
  Eigen::Vector3d sweep_offset_m{0.0, -0.35, 0.0};
  Eigen::Vector3d vp_cone_offset_m{0.0, 0.35, 0.0};
  double diagnostics_period_s = 1.0;
  double stale_after_s = 0.5;     ///< cart state silent this long: /diagnostics ERROR at once [s]
  /// Cart state silent this long: the DAQ is lost; a pass in progress ends with
  /// END(daq_lost) and the driver sends STOP [s] (>= stale_after_s).
  double daq_lost_after_s = 1.0;
  static CartDriverParams loadFile(const std::string& path);
};

/// Private parameter `name` that must be set (throws std::runtime_error naming it).
std::string requiredParam(const ros::NodeHandle& pnh, const std::string& name);

}  // namespace soilbin_twin::bridge
