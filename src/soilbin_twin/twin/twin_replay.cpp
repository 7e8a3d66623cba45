// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/twin_replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "soilbin_twin/dem/motion_profile.h"
#include "soilbin_twin/dem/triangle_mesh.h"

namespace soilbin_twin::twin {
namespace {

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool toolInPass(const std::string& scenario_tool, const std::string& pass_tool) {
  if (scenario_tool == "hp") return pass_tool == "hp" || pass_tool == "hp_sweep";
  if (scenario_tool == "sweep") return pass_tool == "sweep" || pass_tool == "hp_sweep";
  return false;
}

}  // namespace

TwinReplay::TwinReplay(TwinConfig config, core::PassRecord measured, dem::SceneConfig scene)
    : config_(std::move(config)), measured_(std::move(measured)), scene_(std::move(scene)) {
  const auto [start, end] = measured_.passBounds();
  if (!toolInPass(config_.tool, start.tool))
    throw std::runtime_error(measured_.source + ": pass " + std::to_string(start.pass_id) + " used tool '" +
                             start.tool + "', but scenario " + config_.source + " replays '" + config_.tool + "'");
  if (measured_.cart.size() < 10)
    throw std::runtime_error(measured_.source + ": too few /cart/state samples (" +
                             std::to_string(measured_.cart.size()) + ") to replay the cart motion");
  tool_depth_m_ = config_.tool_depth_override_m >= 0 ? config_.tool_depth_override_m : start.depth_m;
  // Pass times at which the tool tip enters and leaves the usable part of the box.
  const double x_in = config_.box_start_bin_x_m + config_.tool_start_box_x_m;
  const double x_out = config_.box_start_bin_x_m + scene_.bed.box_m.x() - config_.tool_end_margin_m;
  bool entered = false;
  for (const auto& c : measured_.cart) {
    if (c.time_s < start.time_s || c.time_s > end.time_s) continue;
    if (!entered && c.position_m >= x_in) {
      entered = true;
      t_enter_ = c.time_s;
      x_enter_ = c.position_m;
    }
    if (entered) t_leave_ = c.time_s;
    if (entered && c.position_m >= x_out) break;
  }
  if (!entered || t_leave_ - t_enter_ < 10 * config_.output_period_s)
    throw std::runtime_error(measured_.source + ": the pass does not cross the DEM box (tool must travel bin x " +
                             std::to_string(x_in) + " .. " + std::to_string(x_out) + " m; scenario " +
                             config_.source + ")");
}

double TwinReplay::cartXAt(double t) const {
  const auto& c = measured_.cart;
  auto it = std::lower_bound(c.begin(), c.end(), t,
                             [](const core::PassRecord::CartSample& s, double v) { return s.time_s < v; });
  if (it == c.begin()) return c.front().position_m;
  if (it == c.end()) return c.back().position_m;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = (t - a.time_s) / std::max(1e-12, b.time_s - a.time_s);
  return a.position_m + f * (b.position_m - a.position_m);
}

void TwinReplay::prepare() {
  std::error_code ec;
  std::filesystem::create_directories(config_.bed_cache_dir, ec);
  if (ec) throw std::runtime_error("bed cache folder '" + config_.bed_cache_dir + "' cannot be made: " + ec.message());
  sim_ = dem::loadOrDepositBed(scene_, config_.bed_cache_dir, &bed_);
  if (config_.tool == "hp" && config_.place_sensor) {
    if (!scene_.sensor.enabled)
      throw std::runtime_error(config_.scene_file + ": the HP scenario places the sensor, but the scene has no sensor section");
    const auto trench = dem::trenchAndPlace(scene_, *sim_);
    sensor_clump_ = trench.clump;
    bed_ = trench.after;
  }
  const double surface = bed_.surface_height_m;
  if (tool_depth_m_ >= surface - 0.02)
    throw std::runtime_error("tool depth " + std::to_string(tool_depth_m_) + " m does not fit the bed of " +
                             config_.scene_file + " (surface at " + std::to_string(surface) +
                             " m above the floor; at least 0.02 m of soil must stay below the tool)");
  box_to_bin_ = Eigen::Vector3d(config_.box_start_bin_x_m, -scene_.bed.box_m.y() / 2, -surface);
  tool_start_box_ = Eigen::Vector3d(config_.tool_start_box_x_m, scene_.bed.box_m.y() / 2, surface - tool_depth_m_);
  const int material = scene_.materials.index(scene_.bed.wall_material);
  // Place the meshes, clearing the particles inside their (inflated) bounding boxes.
  std::vector<std::string> files = config_.measured_meshes;
  files.insert(files.end(), config_.other_meshes.begin(), config_.other_meshes.end());
  measured_mesh_count_ = static_cast<int>(config_.measured_meshes.size());
  for (const auto& f : files) {
    dem::TriangleMesh mesh = dem::TriangleMesh::readStl(f);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& v : mesh.vertices()) {
      lo = lo.cwiseMin(v + tool_start_box_);
      hi = hi.cwiseMax(v + tool_start_box_);
    }
    if (hi.y() - lo.y() > scene_.bed.box_m.y())
      throw std::runtime_error(f + " is " + std::to_string(hi.y() - lo.y()) + " m wide: it does not fit the " +
                               std::to_string(scene_.bed.box_m.y()) + " m wide bed of " + config_.scene_file);
    sim_->removeSpheres([&](const Eigen::Vector3d& p, double r) {
      return (p.array() > lo.array() - r).all() && (p.array() < hi.array() + r).all();
    });
    dem::BodyKinematics k;
    k.position = tool_start_box_;
    tool_meshes_.push_back(sim_->addMesh(mesh, material, k));
  }
  // Prescribed motion: the measured cart profile from t_enter_ on, shifted into the box.
  sim_t0_ = sim_->time();
  std::vector<dem::MotionProfile::Waypoint> w;
  for (const auto& c : measured_.cart) {
    if (c.time_s < t_enter_ || c.time_s > t_leave_ + 0.05) continue;
    const double t = sim_t0_ + (c.time_s - t_enter_);
    if (!w.empty() && t <= w.back().time_s) continue;
    w.push_back({t, tool_start_box_ + Eigen::Vector3d(c.position_m - x_enter_, 0, 0)});
  }
  const dem::MotionProfile profile(w);
  for (int m : tool_meshes_) sim_->setMeshMotion(m, [profile](double t) { return profile.at(t); });
  wall_start_s_ = wallNow();
  rows_.clear();
}

bool TwinReplay::advance() {
  if (!sim_) throw std::logic_error("TwinReplay::advance() before prepare()");
  const double pass_t = t_enter_ + (sim_->time() - sim_t0_);
  if (pass_t >= t_leave_) return false;
  const int64_t n = std::max<int64_t>(1, std::llround(config_.output_period_s / sim_->timeStep()));
  sim_->step(n);
  double force = 0.0;
  for (int k = 0; k < measured_mesh_count_; ++k) force += -sim_->meshForce(tool_meshes_[k]).x();  // resists +x
  Row row{cartXAt(t_enter_ + (sim_->time() - sim_t0_)), force, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()};
  if (sensor_clump_ >= 0) {
    const auto s = sim_->clumpState(sensor_clump_);
    row.sensor_p = toBin(s.position);
    row.sensor_q = s.orientation;
  }
  if (rows_.empty() || row.cart_x_m > rows_.back().cart_x_m + 1e-9) rows_.push_back(row);
  return true;
}

TwinProgress TwinReplay::progress() const {
  TwinProgress p;
  p.total_s = t_leave_ - t_enter_;
  p.simulated_s = sim_ ? std::min(p.total_s, sim_->time() - sim_t0_) : 0.0;
  p.fraction = p.total_s > 0 ? std::min(1.0, p.simulated_s / p.total_s) : 0.0;
  const double wall = wallNow() - wall_start_s_;
  p.real_time_factor = wall > 0 ? p.simulated_s / wall : 0.0;
  p.eta_s = p.real_time_factor > 0 ? std::max(0.0, p.total_s - p.simulated_s) / p.real_time_factor : 0.0;
  p.cart_bin_x_m = rows_.empty() ? x_enter_ : rows_.back().cart_x_m;
  return p;
}

core::TruthRun TwinReplay::record() const {
  core::TruthRun run;
  run.source = "dem_twin";
  run.description = "DEM twin of " + measured_.source + " with " + config_.source;
  run.tool_depth_m = tool_depth_m_;
  run.metadata["bulk_density_kg_per_m3"] = bed_.bulk_density_kg_per_m3;
  run.metadata["core_bulk_density_kg_per_m3"] = bed_.core_bulk_density_kg_per_m3;
  run.metadata["coordination_number"] = bed_.coordination_number;
  run.metadata["spheres"] = bed_.spheres;
  run.metadata["time_step_s"] = sim_ ? sim_->timeStep() : 0.0;
  run.metadata["box_start_bin_x_m"] = config_.box_start_bin_x_m;
  std::vector<double> x, f;
  std::vector<Eigen::Vector3d> sensor_p;
  std::vector<Eigen::Quaterniond> sensor_q;
  // A row at rest before the tool reaches the box, so that the record covers the pass from x = 0.
  if (!rows_.empty() && rows_.front().cart_x_m > 1e-6) {
    x.push_back(0.0);
    f.push_back(0.0);
    sensor_p.push_back(rows_.front().sensor_p);
    sensor_q.push_back(rows_.front().sensor_q);
  }
  for (const auto& r : rows_) {
    x.push_back(r.cart_x_m);
    f.push_back(r.force_n);
    sensor_p.push_back(r.sensor_p);
    sensor_q.push_back(r.sensor_q);
  }
  run.setPassColumn("x_m", x);
  run.setPassColumn(config_.tool == "hp" ? "hp_cone_force_n" : "sweep_force_n", f);
  if (sensor_clump_ >= 0) run.setSensorPoses(sensor_p, sensor_q);
  return run;
}

core::TruthRun replayPass(const TwinConfig& config, const core::PassRecord& measured,
                          const std::function<void(const TwinProgress&)>& progress, double progress_period_s) {
  TwinReplay r(config, measured, dem::loadSceneConfig(config.scene_file));
  r.prepare();
  double next = wallNow() + progress_period_s;
  while (r.advance()) {
    if (progress && wallNow() >= next) {
      progress(r.progress());
      next = wallNow() + progress_period_s;
    }
  }
  if (progress) progress(r.progress());
  return r.record();
}

}  // namespace soilbin_twin::twin
