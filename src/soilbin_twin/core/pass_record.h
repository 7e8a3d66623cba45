// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace soilbin_twin::core {

/// One recorded pass in plain types (no ROS): what bridge::readPassBag() extracts from
/// a bag, and what the fusion, the twin and the comparison work on. Times are ROS
/// stamps in seconds; positions in the bin frame.
struct PassRecord {
  struct Event {
    double time_s = 0;
    int type = 0;  ///< 0 start, 1 end, 2 mark (RunEvent)
    int pass_id = 0;
    std::string tool, reason;
    double speed_mps = 0, distance_m = 0, depth_m = 0;
  };
  struct CartSample {
    double time_s = 0, position_m = 0, velocity_mps = 0, tool_depth_m = 0, vp_depth_m = 0;
    int vp_point = -1;
  };
  struct ForceSample {
    double time_s = 0, force_n = 0;  ///< magnitude resisting the tool [N]
    double depth_m = 0, displacement_m = 0, resistance_pa = 0;
    bool valid = true;
  };
  struct ImuSample {
    double time_s = 0;
    Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero(), gyro_radps = Eigen::Vector3d::Zero();
  };

  std::string source;  ///< bag path
  std::vector<Event> events;
  std::vector<CartSample> cart;
  std::vector<ForceSample> hp_cone, sweep, vp;
  std::vector<ImuSample> imu;
  /// Stamps of IMU samples the driver held back (saturated or not finite: on the raw topic
  /// but not on the calibrated one) [s].
  std::vector<double> imu_dropped_s;
  std::string config_yaml;  ///< the /run/config message: configuration used for the pass

  /// Fills imu_dropped_s from the stamps of every raw IMU sample received: those without a
  /// calibrated sample of the same stamp in `imu` (the driver gives both the same stamp).
  void markDroppedImu(std::vector<double> raw_stamps_s);

  /// The START and END events of the (first) pass; throws std::runtime_error naming the
  /// source when the record has no complete pass.
  std::pair<Event, Event> passBounds() const;
};

}  // namespace soilbin_twin::core
