// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <mutex>

#include <nav_msgs/Path.h>
#include <soilbin_twin/CartState.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/bridge/twin_markers.h"
#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::bridge {

/// The DEM twin of a recorded pass (offline mode): reads the bag `~bag`, re-runs the pass
/// in DEM with the scenario `~scenario` (config/twin/*.yaml; the tool follows the measured
/// cart profile) and shows it while it runs. Publishes (frame `bin`, all latched):
/// `/twin/particles` and `/twin/tools` (visualization_msgs/MarkerArray, every
/// `~snapshot_period_s` of wall time), `/twin/sensor_path` (nav_msgs/Path of the sensor
/// clump), TF `bin → tool_twin, sensor_twin`, `/twin/metrics` (soilbin_twin/MetricArray)
/// and, with `~fusion_config`, the measured sensor path fused from the bag's IMU on
/// `/fusion/path` (what the fusion node would publish on the same bag). A progress line
/// (simulated time, % done, real-time factor, ETA) goes to the log every
/// `~progress_period_s`; at the end the run record (core::TruthRun) is written to `~out`.
///
/// Live mode (`~live` true, no `~bag`): the pass is collected from `/run/events`,
/// `/cart/state` and `/hp/cone/resistance` between START and END and replayed after END
/// (errors are logged and the node waits for the next pass; `~out` is rewritten per pass).
///
/// Private params: `bag`, `scenario` (required); `live` (false); `out` (""), `fusion_config` (""),
/// `snapshot_period_s` (0.5, [0.05, 60] s), `progress_period_s` (5, [0.1, 600] s),
/// `max_particles_shown` (20000), `speed_scale_mps` (1.0), `tracer_half_width_m` (0.04),
/// `section_view` (true), `section_y_m` (0),
/// `hp_cone_area_m2` (3.33e-4, the paper's cone), `exit_when_done` (false).
/// The constructor reads the bag, checks the pass and prepares the bed; any error (bag
/// without the needed topics, no run events, tool not fitting the bed, unstable step)
/// is thrown, so the node refuses to start with that message.
class TwinNode {
 public:
  TwinNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TwinNode();
  TwinNode(const TwinNode&) = delete;
  TwinNode& operator=(const TwinNode&) = delete;

 private:
  void start(ros::NodeHandle nh, ros::NodeHandle pnh);
  void prepareReplay();
  void onEvent(const RunEvent::ConstPtr& e);
  void onCart(const CartState::ConstPtr& c);
  void onCone(const PenetrationResistance::ConstPtr& r);
  void run();
  void publishSnapshot(bool final_result);
  void publishMeasuredPath(const std::string& fusion_config);
  double measuredConeForceMean(double x_from_m, double x_to_m) const;

  ros::NodeHandle nh_;
  std::string out_;
  double snapshot_period_s_ = 0.5, progress_period_s_ = 5.0, hp_cone_area_m2_ = 3.33e-4;
  bool exit_when_done_ = false;
  twin::TwinConfig config_;
  core::PassRecord measured_;
  bool live_ = false;
  std::mutex live_mutex_;
  bool in_pass_ = false;
  std::atomic<bool> busy_{false};
  core::PassRecord live_pass_;
  std::vector<ros::Subscriber> subs_;
  std::vector<std::string> mesh_files_;
  int measured_mesh_count_ = 0;  // the first meshes carry the tool's signal
  std::unique_ptr<twin::TwinReplay> replay_;
  std::unique_ptr<TwinMarkers> markers_;
  nav_msgs::Path sensor_path_;
  double force_sum_n_ = 0.0;
  int force_rows_ = 0;
  double x_first_m_ = 0.0;
  Eigen::Vector3d sensor_start_bin_ = Eigen::Vector3d::Zero();
  ros::Publisher particles_pub_, tools_pub_, path_pub_, measured_path_pub_, metrics_pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::thread worker_;
};

}  // namespace soilbin_twin::bridge
