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
#include <optional>

#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/Imu.h>
#include <soilbin_twin/CartState.h>
#include <soilbin_twin/ImuRaw.h>
#include <soilbin_twin/MetricArray.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/bridge/twin_markers.h"
#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/compare/pass_signals.h"
#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::bridge {

// Core functions of the twin node (no ROS master needed; tested in test/unit/bridge/).

/// Checks that a pass has what a twin of `tool` ("hp", "sweep" or "vp") needs: a complete pass
/// (RunEvent START and its END on `topics.events`), cart samples on `topics.cart` inside it
/// (the motion the tool follows) and samples of the tool's gauge inside it
/// (`topics.hp_cone` for hp, `topics.sweep` for sweep, `topics.vp` for vp: what the twin
/// is compared with).
/// Throws std::runtime_error naming the source and the missing topic.
void checkPassForTwin(const core::PassRecord& pass, const std::string& tool, const PassTopics& topics = {});

/// readPassBag() + checkPassForTwin(): the measured pass of an offline twin.
core::PassRecord readTwinPass(const std::string& bag, const std::string& tool);

/// The comparison metrics (compare::computePaperMetrics + resolveResiduals) of the twin run
/// so far against the measurement, on what overlaps: both sides' HP, sweep and trajectory
/// samples are cut to the cart positions [covered_from_m, covered_to_m] the twin has
/// replayed (its record also holds a rest row at x = 0 that is not a result). Each signal
/// group (hp, sweep, vp, trajectory) is used only when it can be compared on its own; a
/// group that cannot yet (only one side has it, too few samples, no sample in a window)
/// is skipped and named in `skipped`. Never throws.
std::vector<compare::Metric> comparisonSoFar(const compare::PassSignals& measured, const core::TruthRun& twin_so_far,
                                             double covered_from_m, double covered_to_m,
                                             const compare::CompareConfig& config,
                                             std::vector<std::string>* skipped = nullptr);

/// soilbin_twin/Metric from a compare::Metric (1:1).
Metric toMetricMsg(const compare::Metric& m);

/// `/twin/error_history`: every metric of every version of `ledger`, in append order, one
/// Metric per (metric, version) that has it, as ModelLedger::errorHistory() gives them:
/// name = metric name (`name@window` when the ledger holds the name with several windows),
/// window = version id, error = its error [%], measured / simulated / unit from the version.
/// model_version = the number of versions; frame "bin", the stamp left 0 for the publisher.
MetricArray errorHistoryMsg(const compare::ModelLedger& ledger);

/// The DEM twin of a recorded pass (offline mode): reads the bag `~bag`, re-runs the pass
/// in DEM with the scenario `~scenario` (config/twin/*.yaml; the tool follows the measured
/// cart profile) and shows it while it runs. Publishes (frame `bin`, all latched):
/// `/twin/particles` and `/twin/tools` (visualization_msgs/MarkerArray, every
/// `~snapshot_period_s` of wall time), `/twin/sensor_path` (nav_msgs/Path of the sensor
/// clump), TF `bin → tool_twin, sensor_twin`, `/twin/metrics` (soilbin_twin/MetricArray)
/// and, with `~fusion_config`, the measured sensor path fused from the bag's IMU on
/// `/fusion/path` (what the fusion node would publish on the same bag). A measured trajectory
/// the fusion cannot vouch for is left out of the comparison, with a warning and the metric
/// `trajectory_left_out` (window: the reasons) on /twin/metrics, or, with
/// `~require_trajectory`, the node refuses the pass. A progress line
/// (simulated time, % done, real-time factor, ETA) goes to the log every
/// `~progress_period_s`; at the end the run record (core::TruthRun) is written to `~out`.
///
/// Live mode (`~live` true, no `~bag`): the pass is collected from `/run/events`,
/// `/cart/state` and the gauges (`/hp/cone/resistance`, `/sweep/force`, `/vp/resistance`)
/// between START and END (and `/sensor/imu/data_raw` through the final rest after END, with
/// `~fusion_config`) and replayed after END (errors, checkPassForTwin()'s included, are logged
/// and the node waits for the next pass; `~out` is rewritten per pass). An END with no pass
/// open (its START was missed) is reported with its pass id.
///
/// Private params: `bag`, `scenario` (required); `live` (false); `out` (""), `fusion_config` (""),
/// `require_trajectory` (false),
/// `snapshot_period_s` (0.5, [0.05, 60] s), `progress_period_s` (5, [0.1, 600] s),
/// `max_particles_shown` (20000), `speed_scale_mps` (1.0), `tracer_half_width_m` (0.04),
/// `section_view` (true), `section_y_m` (0),
/// `hp_cone_area_m2` (3.33e-4, the paper's cone), `exit_when_done` (false),
/// `compare_config` (config/compare.yaml of the package: the paper's comparison metrics
/// of comparisonSoFar() are added to `/twin/metrics` as the replay covers the pass),
/// `ledger` ("": a `soilbin_model_ledger` YAML whose error history is published latched on
/// `/twin/error_history`, see errorHistoryMsg()).
/// The constructor reads the bag, checks the pass and prepares the bed; any error (bag
/// without the needed topics, no run events, tool not fitting the bed, unstable step)
/// is thrown, so the node refuses to start with that message. A replay that fails later
/// is logged, the node shuts down and failed() is true (main exits non-zero).
class TwinNode {
 public:
  TwinNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TwinNode();
  TwinNode(const TwinNode&) = delete;
  TwinNode& operator=(const TwinNode&) = delete;
  /// True when an offline replay failed after the start (the node has shut down).
  bool failed() const { return failed_; }

 private:
  void start(ros::NodeHandle nh, ros::NodeHandle pnh);
  void prepareReplay();
  void onEvent(const RunEvent::ConstPtr& e);
  void onCart(const CartState::ConstPtr& c);
  void onCone(const PenetrationResistance::ConstPtr& r);
  void onSweep(const geometry_msgs::WrenchStamped::ConstPtr& w);
  void onVp(const PenetrationResistance::ConstPtr& r);
  void onImu(const sensor_msgs::Imu::ConstPtr& m);
  void onImuRaw(const ImuRaw::ConstPtr& m);
  /// Live: after END, keep collecting IMU samples until the sensor has rested for the fusion's
  /// final rest (PassEndConfig) or max_wait_s has passed, as the pass recorder does.
  void waitForFinalRest();
  void run();
  void publishSnapshot(bool final_result);
  /// Mean of the valid samples of `gauge` taken while the cart was in [x_from_m, x_to_m].
  double measuredForceMean(const std::vector<core::PassRecord::ForceSample>& gauge, double x_from_m,
                           double x_to_m) const;
  /// The measured signals of measured_ (twin::measuredPass, with the fused trajectory when a
  /// fusion config is set); publishes the fused path on /fusion/path in offline mode.
  void prepareComparison();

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
  std::atomic<bool> failed_{false};
  compare::CompareConfig compare_config_;
  std::optional<fusion::FusionConfig> fusion_config_;       // empty: no measured trajectory
  bool require_trajectory_ = false;
  bool collecting_imu_ = false;                              // live: in the pass or its final rest
  ros::Time started_;                                        // older latched events are not news
  std::vector<double> live_raw_imu_s_;                       // stamps on /sensor/imu/raw
  std::unique_ptr<compare::PassSignals> measured_signals_;  // null: no comparison metrics
  std::string skipped_logged_;                               // last "skipped" line logged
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
  ros::Publisher particles_pub_, tools_pub_, path_pub_, measured_path_pub_, metrics_pub_, history_pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::thread worker_;
};

}  // namespace soilbin_twin::bridge
