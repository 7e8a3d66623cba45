// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <mutex>
#include <vector>

#include <sensor_msgs/Imu.h>
#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/fusion/trajectory_fusion.h"

namespace soilbin_twin::bridge {

/// Trajectory of the buried sensor from its IMU: subscribes `/sensor/imu/data_raw` and
/// `/run/events`; each START begins a new run, END computes the final path. Publishes
/// `/fusion/path` (nav_msgs/Path, frame `bin`), `/fusion/pose` (PoseStamped) and TF
/// `bin → sensor_measured`; while a pass runs, a provisional path every
/// `provisional_period_s` (flagged by the fusion as kNoFinalRest). The final path is
/// computed once the sensor has rested for `pass_end.final_rest_s` after END, or
/// `pass_end.max_wait_s` after END (both by the sample stamps, so also on a replayed bag; the
/// setting of config/fusion.yaml that the pass recorder and `soilbin fuse` use), because the
/// sensor's rest after the cart stops is what removes the velocity drift; if the samples stop
/// earlier, 2 s of wall time after the last one. Private params: `config`
/// (config/fusion.yaml), `provisional_period_s` (default 1.0, 0 = off).
/// Works the same live and on a bag played by replay.launch.
class FusionNode {
 public:
  FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& m);
  void onEvent(const RunEvent::ConstPtr& e);
  void onTimer(const ros::WallTimerEvent&);
  void computeAndPublish(bool final_result);

  fusion::TrajectoryFusion fusion_;
  std::mutex mutex_;
  bool in_pass_ = false;
  bool final_pending_ = false;
  double final_at_s_ = 0.0;        // sample stamp of END + max_wait_s: compute even without the rest
  ros::WallTime final_deadline_;   // wall-time fallback, moved on by every sample
  std::vector<fusion::ImuMeasurement> samples_;  // of the pass, for the final-rest check
  double provisional_period_s_ = 1.0;
  ros::WallTime next_provisional_;
  ros::Publisher path_pub_, pose_pub_;
  ros::Subscriber imu_sub_, event_sub_;
  ros::WallTimer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace soilbin_twin::bridge
