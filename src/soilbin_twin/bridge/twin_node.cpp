// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/twin_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <soilbin_twin/MetricArray.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/fusion/pass_trajectory.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/twin/measured_pass.h"

namespace soilbin_twin::bridge {

namespace {

double rangedParam(const ros::NodeHandle& pnh, const std::string& name, double value, double lo, double hi,
                   const char* unit) {
  pnh.param(name, value, value);
  if (!(value >= lo && value <= hi))
    throw std::runtime_error("parameter '" + pnh.resolveName(name) + "' = " + std::to_string(value) +
                             " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "] " + unit);
  return value;
}

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& child, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = "bin";
  t.child_frame_id = child;
  t.transform.translation.x = p.x();
  t.transform.translation.y = p.y();
  t.transform.translation.z = p.z();
  t.transform.rotation.w = q.w();
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  return t;
}

Metric metric(const std::string& name, double measured, double simulated, const std::string& unit,
              const std::string& window) {
  Metric m;
  m.name = name;
  m.measured = measured;
  m.simulated = simulated;
  m.error = std::isfinite(measured) && std::abs(measured) > 0 ? 100.0 * (simulated - measured) / measured
                                                                : std::numeric_limits<double>::quiet_NaN();
  m.unit = unit;
  m.window = window;
  return m;
}

double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Count of `samples` with a time inside [start, end].
template <class Samples>
std::size_t inPass(const Samples& samples, double start_s, double end_s) {
  return static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [&](const auto& s) {
    return s.time_s >= start_s && s.time_s <= end_s;
  }));
}

/// The signals of `s` that fall into group `g` (hp, sweep, vp, trajectory), the others empty;
/// pass and trajectory samples limited to cart positions in [x_lo, x_hi].
compare::PassSignals onlyGroup(const compare::PassSignals& s, const std::string& g, double x_lo, double x_hi) {
  compare::PassSignals o;
  const auto cut = [&](const std::vector<double>& x, const auto& y, std::vector<double>& ox, auto& oy) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] >= x_lo && x[i] <= x_hi) {
        ox.push_back(x[i]);
        oy.push_back(y[i]);
      }
  };
  if (g == "hp") cut(s.hp_x_m, s.hp_cpr_pa, o.hp_x_m, o.hp_cpr_pa);
  if (g == "sweep") cut(s.sweep_x_m, s.sweep_force_n, o.sweep_x_m, o.sweep_force_n);
  if (g == "vp") o.vp = s.vp;
  if (g == "trajectory") cut(s.sensor_cart_x_m, s.sensor_position_m, o.sensor_cart_x_m, o.sensor_position_m);
  return o;
}

void addGroup(compare::PassSignals& to, const compare::PassSignals& g) {
  to.hp_x_m.insert(to.hp_x_m.end(), g.hp_x_m.begin(), g.hp_x_m.end());
  to.hp_cpr_pa.insert(to.hp_cpr_pa.end(), g.hp_cpr_pa.begin(), g.hp_cpr_pa.end());
  to.sweep_x_m.insert(to.sweep_x_m.end(), g.sweep_x_m.begin(), g.sweep_x_m.end());
  to.sweep_force_n.insert(to.sweep_force_n.end(), g.sweep_force_n.begin(), g.sweep_force_n.end());
  to.vp.insert(to.vp.end(), g.vp.begin(), g.vp.end());
  to.sensor_cart_x_m.insert(to.sensor_cart_x_m.end(), g.sensor_cart_x_m.begin(), g.sensor_cart_x_m.end());
  to.sensor_position_m.insert(to.sensor_position_m.end(), g.sensor_position_m.begin(), g.sensor_position_m.end());
}

}  // namespace

void checkPassForTwin(const core::PassRecord& pass, const std::string& tool, const PassTopics& topics) {
  const auto [start, end] = pass.passBounds();  // throws: no START/END on /run/events
  const auto missing = [&](const std::string& topic, const std::string& why) {
    return std::runtime_error(pass.source + ": no " + topic + " samples in pass " + std::to_string(start.pass_id) +
                              " (" + why + ")");
  };
  if (inPass(pass.cart, start.time_s, end.time_s) == 0)
    throw missing(topics.cart, "the cart motion the twin's tool follows");
  if (tool == "hp" && inPass(pass.hp_cone, start.time_s, end.time_s) == 0)
    throw missing(topics.hp_cone, "the HP cone gauge the twin's cone force is compared with");
  if (tool == "sweep" && inPass(pass.sweep, start.time_s, end.time_s) == 0)
    throw missing(topics.sweep, "the sweep gauge the twin's draught force is compared with");
  if (tool == "vp" && inPass(pass.vp, start.time_s, end.time_s) == 0)
    throw missing(topics.vp, "the vertical penetrometer gauge the twin's cone force is compared with");
}

core::PassRecord readTwinPass(const std::string& bag, const std::string& tool) {
  core::PassRecord rec = readPassBag(bag);
  checkPassForTwin(rec, tool);
  return rec;
}

Metric toMetricMsg(const compare::Metric& m) {
  Metric o;
  o.name = m.name;
  o.measured = m.measured;
  o.simulated = m.simulated;
  o.error = m.error;
  o.unit = m.unit;
  o.window = m.window;
  return o;
}

std::vector<compare::Metric> comparisonSoFar(const compare::PassSignals& measured, const core::TruthRun& twin_so_far,
                                             double covered_from_m, double covered_to_m,
                                             const compare::CompareConfig& config,
                                             std::vector<std::string>* skipped) {
  std::vector<compare::Metric> out;
  const auto skip = [&](const std::string& what) {
    if (skipped) skipped->push_back(what);
  };
  compare::PassSignals sim;
  try {
    // a horizontal pass compares what the cart has covered; a VP pass its finished pushes
    const bool covered = twin_so_far.x().size() >= 2 && covered_to_m > covered_from_m;
    if (!covered && twin_so_far.vpPoints().empty()) {
      skip("all: the twin has not covered any of the pass yet");
      return out;
    }
    sim = compare::PassSignals::fromTruthRun(twin_so_far, config.hp_cone_area_m2, config.vp_cone_area_m2);
  } catch (const std::exception& e) {
    skip(std::string("all: ") + e.what());
    return out;
  }
  const double lo = covered_from_m, hi = covered_to_m;
  compare::PassSignals m_all, s_all;
  for (const std::string g : {"hp", "sweep", "vp", "trajectory"}) {
    const auto m = onlyGroup(measured, g, lo, hi);
    const auto s = onlyGroup(sim, g, lo, hi);
    const bool m_has = m.hasHp() || m.hasSweep() || m.hasVp() || m.hasTrajectory();
    const bool s_has = s.hasHp() || s.hasSweep() || s.hasVp() || s.hasTrajectory();
    if (!m_has || !s_has) {
      if (m_has != s_has) skip(g + ": only the " + (m_has ? "measurement" : "twin") + " has it so far");
      continue;
    }
    try {
      compare::computePaperMetrics(m, s, config);
      compare::resolveResiduals(m, s, config);
      addGroup(m_all, m);
      addGroup(s_all, s);
    } catch (const std::exception& e) {
      skip(g + ": " + e.what());
    }
  }
  try {
    if (!(m_all.hasHp() || m_all.hasSweep() || m_all.hasVp() || m_all.hasTrajectory())) return out;
    out = compare::computePaperMetrics(m_all, s_all, config).metrics;
    const auto r = compare::resolveResiduals(m_all, s_all, config);
    out.insert(out.end(), r.metrics.begin(), r.metrics.end());
  } catch (const std::exception& e) {  // each group passed alone; keep the node alive anyway
    out.clear();
    skip(std::string("all: ") + e.what());
  }
  return out;
}

MetricArray errorHistoryMsg(const compare::ModelLedger& ledger) {
  // (name, window) pairs in order of first appearance; names held with several windows.
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::string, std::set<std::string>> windows;
  for (const auto& v : ledger.versions())
    for (const auto& m : v.metrics) {
      if (std::find(keys.begin(), keys.end(), std::make_pair(m.name, m.window)) == keys.end())
        keys.emplace_back(m.name, m.window);
      windows[m.name].insert(m.window);
    }
  MetricArray a;  // header.stamp is left to the publisher
  a.header.frame_id = "bin";
  a.model_version = static_cast<int>(ledger.versions().size());
  for (const auto& [name, window] : keys) {
    const std::string shown = windows[name].size() > 1 ? name + "@" + window : name;
    for (const auto& [id, error] : ledger.errorHistory(name, window)) {
      const auto* v = ledger.find(id);
      for (const auto& m : v->metrics)
        if (m.name == name && m.window == window) {
          Metric x = toMetricMsg(m);
          x.name = shown;
          x.window = id;
          x.error = error;
          a.metrics.push_back(x);
          break;
        }
    }
  }
  return a;
}

TwinNode::TwinNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
  try {
    start(nh, pnh);
  } catch (const std::exception& e) {
    // Log here, while the node handles live: once they are destroyed ros::shutdown() has
    // closed the console, and runNode's own message would be lost.
    ROS_FATAL("twin: refusing to start: %s", e.what());
    throw;
  }
}

void TwinNode::start(ros::NodeHandle nh, ros::NodeHandle pnh) {
  started_ = ros::Time::now();
  pnh.param("live", live_, false);
  const std::string bag = live_ ? std::string() : requiredParam(pnh, "bag");
  const std::string scenario = requiredParam(pnh, "scenario");
  pnh.param<std::string>("out", out_, "");
  std::string fusion_config;
  pnh.param<std::string>("fusion_config", fusion_config, "");
  if (!fusion_config.empty()) fusion_config_ = fusion::FusionConfig::loadFile(fusion_config);
  pnh.param("require_trajectory", require_trajectory_, false);
  snapshot_period_s_ = rangedParam(pnh, "snapshot_period_s", 0.5, 0.05, 60.0, "s");
  progress_period_s_ = rangedParam(pnh, "progress_period_s", 5.0, 0.1, 600.0, "s");
  hp_cone_area_m2_ = rangedParam(pnh, "hp_cone_area_m2", 3.33e-4, 1e-6, 1.0, "m^2");
  pnh.param("exit_when_done", exit_when_done_, false);
  std::string compare_path, ledger_path;
  pnh.param<std::string>("compare_config", compare_path, "");
  pnh.param<std::string>("ledger", ledger_path, "");
  // Empty: the built-in defaults, which are the values of config/compare.yaml.
  compare_config_ = compare_path.empty() ? compare::CompareConfig() : compare::CompareConfig::loadFile(compare_path);
  TwinMarkerConfig mc;
  pnh.param("max_particles_shown", mc.max_particles_shown, mc.max_particles_shown);
  pnh.param("speed_scale_mps", mc.speed_scale_mps, mc.speed_scale_mps);
  pnh.param("tracer_half_width_m", mc.tracer_half_width_m, mc.tracer_half_width_m);
  pnh.param("section_view", mc.section_view, mc.section_view);
  pnh.param("section_y_m", mc.section_y_m, mc.section_y_m);
  markers_ = std::make_unique<TwinMarkers>(mc);

  config_ = twin::TwinConfig::loadFile(scenario);
  mesh_files_ = config_.measured_meshes;
  measured_mesh_count_ = static_cast<int>(config_.measured_meshes.size());
  mesh_files_.insert(mesh_files_.end(), config_.other_meshes.begin(), config_.other_meshes.end());
  particles_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/twin/particles", 1, true);
  tools_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/twin/tools", 1, true);
  path_pub_ = nh.advertise<nav_msgs::Path>("/twin/sensor_path", 1, true);
  metrics_pub_ = nh.advertise<MetricArray>("/twin/metrics", 1, true);
  if (!ledger_path.empty()) {
    if (!std::ifstream(ledger_path))
      throw std::runtime_error("parameter '" + pnh.resolveName("ledger") + "': cannot read " + ledger_path);
    const auto ledger = compare::ModelLedger::open(ledger_path);
    history_pub_ = nh.advertise<MetricArray>("/twin/error_history", 1, true);
    auto h = errorHistoryMsg(ledger);
    h.header.stamp = ros::Time::now();
    history_pub_.publish(h);
    ROS_INFO("twin: error history of %zu model versions (%zu entries) from %s on /twin/error_history",
             ledger.versions().size(), h.metrics.size(), ledger_path.c_str());
  }
  if (live_) {
    // Live: collect the pass between its run events; the fusion node publishes /fusion/path.
    subs_.push_back(nh.subscribe("/run/events", 20, &TwinNode::onEvent, this));
    subs_.push_back(nh.subscribe("/cart/state", 2000, &TwinNode::onCart, this));
    subs_.push_back(nh.subscribe("/hp/cone/resistance", 2000, &TwinNode::onCone, this));
    subs_.push_back(nh.subscribe("/sweep/force", 2000, &TwinNode::onSweep, this));
    subs_.push_back(nh.subscribe("/vp/resistance", 2000, &TwinNode::onVp, this));
    if (fusion_config_) {
      subs_.push_back(nh.subscribe("/sensor/imu/data_raw", 4000, &TwinNode::onImu, this));
      subs_.push_back(nh.subscribe("/sensor/imu/raw", 4000, &TwinNode::onImuRaw, this));
    }
    ROS_INFO("twin: live, waiting for a pass on /run/events (scenario %s)", scenario.c_str());
    return;
  }
  measured_ = readTwinPass(bag, config_.tool);
  ROS_INFO("twin: %s with %s (bed cache %s); preparing the bed", bag.c_str(), scenario.c_str(),
           config_.bed_cache_dir.c_str());
  prepareReplay();
  if (fusion_config_) measured_path_pub_ = nh.advertise<nav_msgs::Path>("/fusion/path", 1, true);
  prepareComparison();
  worker_ = std::thread([this] { run(); });
}

void TwinNode::prepareReplay() {
  replay_ = std::make_unique<twin::TwinReplay>(config_, measured_, dem::loadSceneConfig(config_.scene_file));
  replay_->prepare();
  const int tracers = markers_->markTracers(*replay_);
  ROS_INFO("twin: bed of %d spheres ready (bulk density %.0f kg/m^3, coordination %.2f), %d tracers",
           replay_->simulation().sphereCount(), replay_->bed().bulk_density_kg_per_m3,
           replay_->bed().coordination_number, tracers);
  if (replay_->sensorClump() >= 0)
    sensor_start_bin_ = replay_->toBin(replay_->simulation().clumpState(replay_->sensorClump()).position);
  x_first_m_ = replay_->progress().cart_bin_x_m;
  sensor_path_ = nav_msgs::Path();
  sensor_path_.header.frame_id = "bin";
  force_sum_n_ = 0.0;
  force_rows_ = 0;
}

void TwinNode::onEvent(const RunEvent::ConstPtr& e) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  const core::PassRecord::Event ev{e->header.stamp.toSec(), e->type, e->pass_id, e->tool, e->reason,
                                   e->speed_mps, e->distance_m, e->depth_m};
  if (e->type == RunEvent::START) {
    if (busy_) {
      ROS_WARN("twin: pass %d started while the twin still replays the previous one; it is not replayed", e->pass_id);
      return;
    }
    live_pass_ = core::PassRecord();
    live_pass_.source = "live pass " + std::to_string(e->pass_id);
    live_pass_.events.push_back(ev);
    in_pass_ = true;
    collecting_imu_ = true;
    live_raw_imu_s_.clear();
  } else if (e->type == RunEvent::END && !in_pass_) {
    // a latched END of a pass that ended before this node started is no news
    if (e->header.stamp >= started_)
      ROS_WARN("twin: END of pass %d (%s) with no pass open: its START was missed (the node started during the "
               "pass, or the event was lost); the pass is not replayed", e->pass_id, e->reason.c_str());
  } else if (e->type == RunEvent::END && in_pass_) {
    in_pass_ = false;
    live_pass_.events.push_back(ev);
    const double first_cart_s = live_pass_.cart.empty() ? ev.time_s : live_pass_.cart.front().time_s;
    if (first_cart_s - live_pass_.events.front().time_s > 0.5) {
      ROS_WARN("twin: pass %d is not replayed: the node joined it %.1f s after its START (latched), so the cart "
               "motion before that is missing", e->pass_id, first_cart_s - live_pass_.events.front().time_s);
      collecting_imu_ = false;
      return;
    }
    if (worker_.joinable()) worker_.join();  // the previous replay has finished (busy_ false)
    busy_ = true;
    worker_ = std::thread([this] {
      try {
        waitForFinalRest();
        {
          std::lock_guard<std::mutex> lock(live_mutex_);
          measured_ = live_pass_;
        }
        checkPassForTwin(measured_, config_.tool);
        prepareReplay();
        prepareComparison();
        run();
      } catch (const std::exception& ex) {
        ROS_ERROR("twin: %s not replayed: %s", measured_.source.c_str(), ex.what());
      }
      busy_ = false;
    });
  }
}

void TwinNode::onCart(const CartState::ConstPtr& c) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (in_pass_)
    live_pass_.cart.push_back({c->header.stamp.toSec(), c->position_m, c->velocity_mps, c->tool_depth_m,
                               c->vp_depth_m, c->vp_point});
}

void TwinNode::onCone(const PenetrationResistance::ConstPtr& r) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (in_pass_)
    live_pass_.hp_cone.push_back({r->header.stamp.toSec(), r->force_n, r->depth_m, r->displacement_m,
                                  r->resistance_pa, static_cast<bool>(r->valid)});
}

void TwinNode::onVp(const PenetrationResistance::ConstPtr& r) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (in_pass_)
    live_pass_.vp.push_back({r->header.stamp.toSec(), r->force_n, r->depth_m, r->displacement_m, r->resistance_pa,
                             static_cast<bool>(r->valid)});
}

void TwinNode::onImu(const sensor_msgs::Imu::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (!collecting_imu_) return;
  core::PassRecord::ImuSample s;
  s.time_s = m->header.stamp.toSec();
  s.accel_mps2 = {m->linear_acceleration.x, m->linear_acceleration.y, m->linear_acceleration.z};
  s.gyro_radps = {m->angular_velocity.x, m->angular_velocity.y, m->angular_velocity.z};
  live_pass_.imu.push_back(s);
}

void TwinNode::onImuRaw(const ImuRaw::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (collecting_imu_) live_raw_imu_s_.push_back(m->header.stamp.toSec());
}

void TwinNode::waitForFinalRest() {
  if (!fusion_config_) return;
  const auto& pe = fusion_config_->pass_end;
  const double deadline = wallNow() + pe.max_wait_s;
  for (;;) {
    double rest_s = 0.0;
    {
      std::lock_guard<std::mutex> lock(live_mutex_);
      if (live_pass_.imu.empty()) break;  // no sensor in this pass
      rest_s = fusion::trailingRestS(fusion::passImuSamples(live_pass_), *fusion_config_);
      if (rest_s >= pe.final_rest_s) break;
    }
    if (wallNow() >= deadline) {
      ROS_WARN("twin: the sensor did not rest for %.1f s within %.1f s after END (final rest %.2f s)", pe.final_rest_s,
               pe.max_wait_s, rest_s);
      break;
    }
    ros::WallDuration(0.1).sleep();
  }
  std::lock_guard<std::mutex> lock(live_mutex_);
  collecting_imu_ = false;
  live_pass_.markDroppedImu(std::move(live_raw_imu_s_));
  live_raw_imu_s_.clear();
}

void TwinNode::onSweep(const geometry_msgs::WrenchStamped::ConstPtr& w) {
  std::lock_guard<std::mutex> lock(live_mutex_);
  if (in_pass_) live_pass_.sweep.push_back({w->header.stamp.toSec(), -w->wrench.force.x, 0.0, 0.0, 0.0, true});
}

TwinNode::~TwinNode() {
  if (worker_.joinable()) worker_.join();
}

void TwinNode::prepareComparison() {
  measured_signals_.reset();
  skipped_logged_.clear();
  try {
    const auto use = require_trajectory_ ? twin::TrajectoryUse::kRequired : twin::TrajectoryUse::kIfTrusted;
    auto m = twin::measuredPass(measured_, nullptr, compare_config_, fusion_config_ ? &*fusion_config_ : nullptr, use);
    if (m.fused && !live_) {
      measured_path_pub_.publish(toPath(*m.fused, "bin"));
      ROS_INFO("twin: measured sensor path fused from %zu IMU samples (%zu points) on /fusion/path",
               measured_.imu.size(), m.fused->points.size());
    }
    if (fusion_config_)
      for (const auto& r : m.signals.trajectory_left_out)
        ROS_WARN("twin: the measured sensor trajectory is left out of the comparison: %s", r.c_str());
    measured_signals_ = std::make_unique<compare::PassSignals>(std::move(m.signals));
  } catch (const twin::UntrustedTrajectoryError&) {
    throw;  // the user asked for the trajectory: refuse the pass
  } catch (const std::exception& e) {
    ROS_WARN("twin: no comparison metrics: the measured signals of %s cannot be compared: %s",
             measured_.source.c_str(), e.what());
  }
}

double TwinNode::measuredForceMean(const std::vector<core::PassRecord::ForceSample>& gauge, double x_from_m,
                                  double x_to_m) const {
  const auto& c = measured_.cart;
  double sum = 0.0;
  int n = 0;
  size_t j = 0;
  for (const auto& f : gauge) {
    if (!f.valid) continue;
    while (j + 1 < c.size() && c[j + 1].time_s < f.time_s) ++j;
    if (j + 1 >= c.size() || c[j].time_s > f.time_s) continue;
    const double a = (f.time_s - c[j].time_s) / std::max(1e-12, c[j + 1].time_s - c[j].time_s);
    const double x = c[j].position_m + a * (c[j + 1].position_m - c[j].position_m);
    if (x >= x_from_m && x <= x_to_m) {
      sum += f.force_n;
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

void TwinNode::run() {
  double next_snapshot = 0.0, next_progress = wallNow() + progress_period_s_;
  bool done = false;
  try {
    while (ros::ok()) {
      if (!done) {
        done = !replay_->advance();
        if (!done) {
          // Force on the measured meshes, resisting the +x motion (as in the run record).
          const auto& sim = replay_->simulation();
          double f = 0.0;
          for (int k = 0; k < measured_mesh_count_; ++k) f += -sim.meshForce(replay_->toolMeshes()[k]).x();
          force_sum_n_ += f;
          ++force_rows_;
          if (replay_->sensorClump() >= 0) {
            const auto s = sim.clumpState(replay_->sensorClump());
            geometry_msgs::PoseStamped p;
            p.header.frame_id = "bin";
            p.header.stamp = ros::Time::now();
            const Eigen::Vector3d q = replay_->toBin(s.position);
            p.pose.position.x = q.x();
            p.pose.position.y = q.y();
            p.pose.position.z = q.z();
            p.pose.orientation.w = s.orientation.w();
            p.pose.orientation.x = s.orientation.x();
            p.pose.orientation.y = s.orientation.y();
            p.pose.orientation.z = s.orientation.z();
            sensor_path_.poses.push_back(p);
          }
        }
        const auto pr = replay_->progress();
        if (done || wallNow() >= next_progress) {
          ROS_INFO("twin: %s", twin::describe(pr).c_str());
          next_progress = wallNow() + progress_period_s_;
        }
        if (done) {
          if (!out_.empty()) {
            const auto run = replay_->record();
            run.save(out_);
            ROS_INFO("twin: run record %s (%zu rows, %zu VP points)", out_.c_str(), run.x().size(),
                     run.vpPoints().size());
          }
          publishSnapshot(true);
          if (live_) return;  // latched topics keep the result; wait for the next pass
          if (exit_when_done_) {
            ros::shutdown();
            return;
          }
        }
      }
      if (wallNow() >= next_snapshot) {
        publishSnapshot(done);
        next_snapshot = wallNow() + snapshot_period_s_;
      }
      if (done) ros::WallDuration(0.1).sleep();
    }
  } catch (const std::exception& e) {
    if (live_) throw;
    ROS_FATAL("twin: replay failed: %s", e.what());
    failed_ = true;
    ros::shutdown();
  }
}

void TwinNode::publishSnapshot(bool final_result) {
  const ros::Time stamp = ros::Time::now();
  particles_pub_.publish(markers_->particles(*replay_, stamp));
  tools_pub_.publish(markers_->tools(*replay_, mesh_files_, stamp));
  sensor_path_.header.stamp = stamp;
  path_pub_.publish(sensor_path_);
  const auto& sim = replay_->simulation();
  const auto& meshes = replay_->toolMeshes();
  if (!meshes.empty()) {
    const auto& k = sim.meshKinematics(meshes.front());
    tf_.sendTransform(transform(stamp, "tool_twin", replay_->toBin(k.position), k.orientation));
  }
  Eigen::Vector3d sensor_now = sensor_start_bin_;
  if (replay_->sensorClump() >= 0) {
    const auto s = sim.clumpState(replay_->sensorClump());
    sensor_now = replay_->toBin(s.position);
    tf_.sendTransform(transform(stamp, "sensor_twin", sensor_now, s.orientation));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double x_now = replay_->progress().cart_bin_x_m;
  const std::string window = final_result ? "whole" : "so_far";
  MetricArray a;
  a.header.stamp = stamp;
  a.header.frame_id = "bin";
  a.model_version = 0;
  // the horizontal tool's mean force (the VP's comparison is its CPR-depth curve, below)
  if (force_rows_ > 0 && config_.tool == "hp") {
    const double f_twin = force_sum_n_ / force_rows_;
    const double f_meas = measuredForceMean(measured_.hp_cone, x_first_m_, x_now);
    a.metrics.push_back(metric("hp_cone_force_mean", f_meas, f_twin, "N", window));
    a.metrics.push_back(metric("hp_cpr_mean", f_meas / hp_cone_area_m2_, f_twin / hp_cone_area_m2_, "Pa", window));
  } else if (force_rows_ > 0 && config_.tool == "sweep") {
    a.metrics.push_back(metric("sweep_force_mean", measuredForceMean(measured_.sweep, x_first_m_, x_now),
                               force_sum_n_ / force_rows_, "N", window));
  }
  a.metrics.push_back(metric("sensor_displacement", nan, (sensor_now - sensor_start_bin_).norm(), "m", window));
  a.metrics.push_back(metric("bulk_density", nan, replay_->bed().bulk_density_kg_per_m3, "kg/m^3", "bed"));
  a.metrics.push_back(metric("coordination_number", nan, sim.coordinationNumber(), "", "now"));
  a.metrics.push_back(metric("replay_progress", nan, 100.0 * replay_->progress().fraction, "%", "now"));
  if (measured_signals_ && !measured_signals_->trajectory_left_out.empty()) {
    std::string why;
    for (const auto& r : measured_signals_->trajectory_left_out) why += (why.empty() ? "" : "; ") + r;
    a.metrics.push_back(metric("trajectory_left_out", nan, nan, "", why));
  }
  if (measured_signals_) {
    std::vector<std::string> skipped;
    try {  // record() of the rows so far; comparisonSoFar() itself never throws
      for (const auto& m : comparisonSoFar(*measured_signals_, replay_->record(), x_first_m_, x_now, compare_config_,
                                            &skipped))
        a.metrics.push_back(toMetricMsg(m));
    } catch (const std::exception& e) {
      skipped.push_back(std::string("all: ") + e.what());
    }
    std::string line;
    for (const auto& s : skipped) line += (line.empty() ? "" : "; ") + s;
    if (line != skipped_logged_ && !line.empty()) ROS_INFO("twin: comparison metrics not yet available: %s", line.c_str());
    skipped_logged_ = line;
  }
  metrics_pub_.publish(a);
}

}  // namespace soilbin_twin::bridge
