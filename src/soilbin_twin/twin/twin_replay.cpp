// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/twin_replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/effects/registry.h"
#include "soilbin_twin/dem/motion_profile.h"
#include "soilbin_twin/dem/triangle_mesh.h"
#include "soilbin_twin/twin/base_parameters.h"

namespace soilbin_twin::twin {
namespace {

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool toolInPass(const std::string& scenario_tool, const std::string& pass_tool) {
  if (scenario_tool == "hp") return pass_tool == "hp" || pass_tool == "hp_sweep";
  if (scenario_tool == "sweep") return pass_tool == "sweep" || pass_tool == "hp_sweep";
  return scenario_tool == "vp" && pass_tool == "vp";
}

/// The settled bed of the scene's base model, then (when any effect is on, the replay has its
/// own time step, or `replay_materials` is given: the scene's with a base candidate's changes,
/// base_parameters.h) the same bed in an engine with the effects, that step and those
/// materials: the checkpoint of the base model loaded into it; the replay runs on
/// dem::sceneThreads() threads.
std::unique_ptr<dem::Simulation> loadBed(const dem::SceneConfig& scene, const std::string& cache_dir,
                                         dem::BedReport* report, double replay_time_step_s,
                                         const dem::MaterialTable* replay_materials) {
  dem::SceneConfig base = scene;
  base.effects.clear();
  auto sim = dem::loadOrDepositBed(base, cache_dir, report);
  const int threads = dem::sceneThreads(scene);  // a small bed replays on fewer threads than it deposited
  if (scene.effects.empty() && replay_time_step_s <= 0 && !replay_materials && dem::resolvedThreads(sim->config()) == threads)
    return sim;
  dem::SimulationConfig engine = sim->config();
  engine.threads = threads;
  if (replay_time_step_s > 0) engine.time_step_s = replay_time_step_s;
  sim.reset();
  auto with = std::make_unique<dem::Simulation>(replay_materials ? *replay_materials : scene.materials, engine,
                                                scene.makeEffects());
  with->loadCheckpoint(dem::bedCachePath(base, cache_dir), dem::bedConfigKey(base));
  return with;
}

/// The bed with the sensor trenched and placed by the scene's base model, cached next to the
/// bed (`trench_<key>.ckpt` + `.yaml` with the report), keyed by the bed's configuration and
/// the sensor section; then loaded into an engine with the scene's effects (and
/// `replay_materials`, as in loadBed()). The effects and a changed base act from here on: the replay's first centimetres (the ramp window) let the bed adjust.
struct TrenchedBed {
  std::unique_ptr<dem::Simulation> sim;
  dem::BedReport after;
  int clump = -1;
};

/// The axis-aligned bounding box of a mesh in its body frame (origin at the tool tip).
Eigen::AlignedBox3d meshBounds(const dem::TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices()) box.extend(v);
  return box;
}

/// Removes the particles inside the (radius-inflated) bounding box of `mesh` placed at
/// `position`: free spheres, and soil clumps (a paper_clump bed) with an element inside, but
/// never clump `keep` (the sensor), whose index `*keep` follows the removals; returns the
/// box's width in y [m].
double clearFootprint(dem::Simulation& sim, const dem::TriangleMesh& mesh, const Eigen::Vector3d& position, int* keep) {
  const Eigen::AlignedBox3d bounds = meshBounds(mesh);
  const Eigen::Vector3d lo = bounds.min() + position, hi = bounds.max() + position;
  auto inside = [&](const Eigen::Vector3d& p, double r) {
    return (p.array() > lo.array() - r).all() && (p.array() < hi.array() + r).all();
  };
  sim.removeSpheres(inside);
  std::vector<char> hit(sim.clumpCount(), 0);
  for (int i = 0; i < sim.sphereCount(); ++i) {
    const int c = sim.sphereClump()[i];
    if (c >= 0 && c != *keep && inside(sim.positions()[i], sim.radii()[i])) hit[c] = 1;
  }
  if (*keep >= 0) *keep -= static_cast<int>(std::count(hit.begin(), hit.begin() + *keep, 1));
  sim.removeClumps(hit);
  return hi.y() - lo.y();
}

uint64_t fnv1a(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

TrenchedBed loadTrenchedBed(const dem::SceneConfig& scene, const std::string& cache_dir, double replay_time_step_s,
                            const dem::MaterialTable* replay_materials) {
  dem::SceneConfig base = scene;
  base.effects.clear();
  std::ostringstream text;
  text.precision(17);
  const auto& s = base.sensor;
  text << dem::bedConfigText(base, {s.material}) << "\nsensor " << s.material << " " << s.mass_kg << " " << s.center_xy_m.transpose() << " "
       << s.depth_m << " " << s.trench_length_m;
  for (const auto& e : s.spheres) text << " " << e.offset_m.transpose() << " " << e.radius_m;
  // a long bed settles only the trench's zone (dem::trenchAndPlace)
  if (dem::trenchSettlesItsZone(base)) text << " settled in its zone";
  const uint64_t key = fnv1a(text.str());
  char name[64];
  std::snprintf(name, sizeof(name), "/trench_%016llx", static_cast<unsigned long long>(key));
  const std::string ckpt = cache_dir + name + ".ckpt", meta = cache_dir + name + ".yaml";
  TrenchedBed out;
  auto bed = dem::loadOrDepositBed(base, cache_dir);  // also gives the replay's engine settings
  dem::SimulationConfig engine = bed->config();
  if (!std::filesystem::exists(ckpt) || !std::filesystem::exists(meta)) {
    auto sim = std::move(bed);
    const auto trench = dem::trenchAndPlace(base, *sim);
    // unique names, then renamed: parallel replays never read a half-written file
    const std::string tmp = ckpt + ".tmp." + std::to_string(::getpid());
    const std::string meta_tmp = meta + ".tmp." + std::to_string(::getpid());
    sim->saveCheckpoint(tmp, key);
    std::ofstream m(meta_tmp);
    m.precision(17);
    const auto& a = trench.after;
    m << "clump: " << trench.clump << "\nspheres: " << a.spheres << "\nbodies: " << a.bodies
      << "\nsurface_height_m: " << a.surface_height_m << "\nbulk_density_kg_per_m3: " << a.bulk_density_kg_per_m3
      << "\ncore_bulk_density_kg_per_m3: " << a.core_bulk_density_kg_per_m3
      << "\ncoordination_number: " << a.coordination_number << "\nsettled: " << (a.settled ? "true" : "false") << "\n";
    if (!m) throw std::runtime_error("cannot write the trenched-bed report " + meta_tmp);
    m.close();
    std::filesystem::rename(tmp, ckpt);
    std::filesystem::rename(meta_tmp, meta);
  }
  auto m = core::ConfigNode::loadFile(meta);
  out.clump = static_cast<int>(m.integer("clump", core::Range::closed(0, 1e9)));
  out.after.spheres = static_cast<int>(m.integer("spheres", core::Range::closed(0, 1e9)));
  out.after.bodies = static_cast<int>(m.integer("bodies", core::Range::closed(0, 1e9)));
  out.after.surface_height_m = m.number("surface_height_m", core::Range::closed(0, 100));
  out.after.bulk_density_kg_per_m3 = m.number("bulk_density_kg_per_m3", core::Range::closed(0, 1e5));
  out.after.core_bulk_density_kg_per_m3 = m.number("core_bulk_density_kg_per_m3", core::Range::closed(0, 1e5));
  out.after.coordination_number = m.number("coordination_number", core::Range::closed(0, 100));
  out.after.settled = m.boolean("settled");
  out.after.from_cache = true;
  m.finish();
  bed.reset();
  if (replay_time_step_s > 0) engine.time_step_s = replay_time_step_s;  // the trench is dug at the bed's step
  engine.threads = dem::sceneThreads(scene);  // the replay's team; the trench was dug with the bed's
  out.sim = std::make_unique<dem::Simulation>(replay_materials ? *replay_materials : scene.materials, engine,
                                              scene.makeEffects());
  out.sim->loadCheckpoint(ckpt, key);
  return out;
}

/// Refuses an active region that does not hold every tool mesh, or that covers the whole bed.
void checkActiveRegion(const TwinConfig& config, const dem::SceneConfig& scene) {
  const TwinActiveRegion& a = config.active_region;
  const std::string where = config.source + ": twin.active_region.";
  auto mm = [](double v_m) {  // lengths to the millimetre
    char text[32];
    std::snprintf(text, sizeof(text), "%.3f", v_m);
    return std::string(text);
  };
  // The region must hold every tool mesh (their origin is the tool tip) with a particle's
  // radius to spare: a tool touching frozen soil would push into a rigid wall.
  const double r = scene.bed.radius_max_m;
  const auto files = config.toolMeshFiles();
  for (const auto& f : files) {
    const Eigen::AlignedBox3d bounds = meshBounds(dem::TriangleMesh::readStl(f));
    const Eigen::Vector3d lo = bounds.min(), hi = bounds.max();
    auto refuse = [&](const std::string& key, double value, double needed, const std::string& extent) {
      throw std::runtime_error(where + key + " = " + core::formatNumber(value) + " leaves part of " + f +
                               " outside the region: the mesh " + extent + "; allowed: " + key + " >= " +
                               mm(needed) + " (mesh extent plus one particle radius, " +
                               core::formatNumber(r) + " m)");
    };
    if (hi.x() + r > a.ahead_m) refuse("ahead_m", a.ahead_m, hi.x() + r, "reaches " + mm(hi.x()) + " m ahead of the tool tip");
    if (-lo.x() + r > a.behind_m) refuse("behind_m", a.behind_m, -lo.x() + r, "reaches " + mm(-lo.x()) + " m behind the tool tip");
    const double half = std::max(hi.y(), -lo.y());
    if (half + r > a.half_width_m) refuse("half_width_m", a.half_width_m, half + r, "is " + mm(2 * half) + " m wide");
    if (-lo.z() + r > a.below_m) refuse("below_m", a.below_m, -lo.z() + r, "reaches " + mm(-lo.z()) + " m below the tool tip");
  }
  // A region as large as the bed approximates nothing: the bed is too small for it.
  const Eigen::Vector3d box = scene.bed.box_m;
  const double length = a.ahead_m + a.behind_m + 2 * a.wake_margin_m, width = 2 * (a.half_width_m + a.wake_margin_m);
  if (length >= box.x() && width >= box.y())
    throw std::runtime_error(config.source + ": twin.active_region: the region (" + mm(length) + " x " + mm(width) +
                             " m with its wake margin) covers the whole " + core::formatNumber(box.x()) + " x " +
                             core::formatNumber(box.y()) + " m bed of " + config.scene_file +
                             ": the bed is too small for the active region; remove twin.active_region or use a longer bed");
}

}  // namespace

TwinReplay::TwinReplay(TwinConfig config, core::PassRecord measured, dem::SceneConfig scene, TwinModel model)
    : config_(std::move(config)), model_(std::move(model)), measured_(std::move(measured)), scene_(std::move(scene)) {
  if (model_.bed_seed) scene_.bed.seed = *model_.bed_seed;
  if (model_.threads) scene_.simulation.threads = *model_.threads;
  if (!model_.base_changes.empty()) {  // the bed stays the scene's; the replay runs with the changed base
    dem::SceneConfig changed = scene_;
    applyBaseChanges(changed, model_.base_changes);
    replay_materials_ = changed.materials;
  }
  scene_.effects.insert(scene_.effects.end(), model_.effects.begin(), model_.effects.end());
  const auto [start, end] = measured_.passBounds();
  if (!toolInPass(config_.tool, start.tool))
    throw std::runtime_error(measured_.source + ": pass " + std::to_string(start.pass_id) + " used tool '" +
                             start.tool + "', but scenario " + config_.source + " replays '" + config_.tool + "'");
  if (measured_.cart.size() < 10)
    throw std::runtime_error(measured_.source + ": too few /cart/state samples (" +
                             std::to_string(measured_.cart.size()) + ") to replay the cart motion");
  tool_depth_m_ = config_.tool_depth_override_m >= 0 ? config_.tool_depth_override_m : start.depth_m;
  // Does the tool fit the bed? (again after deposition, against the settled surface)
  const double fill = scene_.bed.fill_height_m;
  for (const auto& f : config_.measured_meshes) {
    const Eigen::AlignedBox3d bounds = meshBounds(dem::TriangleMesh::readStl(f));
    const double width = bounds.sizes().y();
    if (width > scene_.bed.box_m.y())
      throw std::runtime_error(f + " is " + core::formatNumber(width) + " m wide: it does not fit the " +
                               core::formatNumber(scene_.bed.box_m.y()) + " m wide bed of " + config_.scene_file);
  }
  if (config_.tool != "vp" && scene_.bed.particle_count == 0 && tool_depth_m_ >= fill - 0.02)
    throw std::runtime_error("tool depth " + core::formatNumber(tool_depth_m_) + " m does not fit the bed of " +
                             config_.scene_file + " (filled to " + core::formatNumber(fill) +
                             " m; at least 0.02 m of soil must stay below the tool)");
  if (config_.active_region.enabled) checkActiveRegion(config_, scene_);
  if (config_.tool == "vp") {
    findVpPoints();
    return;
  }
  const PassCrossing crossing = passCrossing(config_, scene_, measured_);
  t_enter_ = crossing.t_enter_s;
  t_leave_ = crossing.t_leave_s;
  x_enter_ = crossing.x_enter_m;
}

PassCrossing passCrossing(const TwinConfig& config, const dem::SceneConfig& scene, const core::PassRecord& measured) {
  const auto [start, end] = measured.passBounds();
  // Pass times at which the tool tip enters and leaves the usable part of the box.
  const double x_in = config.box_start_bin_x_m + config.tool_start_box_x_m;
  const double x_out = config.box_start_bin_x_m + scene.bed.box_m.x() - config.tool_end_margin_m;
  PassCrossing c;
  bool entered = false;
  for (const auto& s : measured.cart) {
    if (s.time_s < start.time_s || s.time_s > end.time_s) continue;
    if (!entered && s.position_m >= x_in) {
      entered = true;
      c.t_enter_s = s.time_s;
      c.x_enter_m = s.position_m;
    }
    if (entered) c.t_leave_s = s.time_s;
    if (entered && s.position_m >= x_out) break;
  }
  if (!entered || c.t_leave_s - c.t_enter_s < 10 * config.output_period_s)
    throw std::runtime_error(measured.source + ": the pass does not cross the DEM box (tool must travel bin x " +
                             std::to_string(x_in) + " .. " + std::to_string(x_out) + " m; scenario " +
                             config.source + ")");
  return c;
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
  const double wall_prepare = wallNow();
  std::error_code ec;
  std::filesystem::create_directories(config_.bed_cache_dir, ec);
  if (ec) throw std::runtime_error("bed cache folder '" + config_.bed_cache_dir + "' cannot be made: " + ec.message());
  if (config_.tool == "hp" && config_.place_sensor) {
    if (!scene_.sensor.enabled)
      throw std::runtime_error(config_.scene_file + ": the HP scenario places the sensor, but the scene has no sensor section");
    auto trenched = loadTrenchedBed(scene_, config_.bed_cache_dir, config_.replay_time_step_s,
                                    replay_materials_ ? &*replay_materials_ : nullptr);
    sim_ = std::move(trenched.sim);
    sensor_clump_ = trenched.clump;
    bed_ = trenched.after;
  } else {
    sim_ = loadBed(scene_, config_.bed_cache_dir, &bed_, config_.replay_time_step_s,
                   replay_materials_ ? &*replay_materials_ : nullptr);
  }
  const double surface = bed_.surface_height_m;
  if (config_.tool == "vp") {
    prepareVpMotion(surface);
    prepare_wall_s_ = wall_start_s_ - wall_prepare;
    return;
  }
  if (tool_depth_m_ >= surface - 0.02)
    throw std::runtime_error("tool depth " + std::to_string(tool_depth_m_) + " m does not fit the bed of " +
                             config_.scene_file + " (surface at " + std::to_string(surface) +
                             " m above the floor; at least 0.02 m of soil must stay below the tool)");
  box_to_bin_ = Eigen::Vector3d(config_.box_start_bin_x_m, -scene_.bed.box_m.y() / 2, -surface);
  tool_start_box_ = Eigen::Vector3d(config_.tool_start_box_x_m, scene_.bed.box_m.y() / 2, surface - tool_depth_m_);
  const int material = scene_.materials.index(scene_.bed.wall_material);
  // Place the meshes, clearing the particles inside their (inflated) bounding boxes.
  measured_mesh_count_ = static_cast<int>(config_.measured_meshes.size());
  for (const auto& f : config_.toolMeshFiles()) {
    dem::TriangleMesh mesh = dem::TriangleMesh::readStl(f);
    const double width = clearFootprint(*sim_, mesh, tool_start_box_, &sensor_clump_);
    if (width > scene_.bed.box_m.y())
      throw std::runtime_error(f + " is " + std::to_string(width) + " m wide: it does not fit the " +
                               std::to_string(scene_.bed.box_m.y()) + " m wide bed of " + config_.scene_file);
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
  applyActiveRegion();
  wall_start_s_ = wallNow();
  prepare_wall_s_ = wall_start_s_ - wall_prepare;
  rows_.clear();
}

void TwinReplay::applyActiveRegion() {
  const TwinActiveRegion& a = config_.active_region;
  if (!a.enabled) return;
  const Eigen::Vector3d box = scene_.bed.box_m;
  dem::ActiveRegion region;
  region.enabled = true;
  region.follow_mesh = tool_meshes_.front();
  region.box_min_m = Eigen::Vector3d(-a.behind_m, -a.half_width_m, -a.below_m);
  region.box_max_m = Eigen::Vector3d(a.ahead_m, a.half_width_m, box.z() + 1.0);  // up through the bed's top
  region.wake_margin_m = a.wake_margin_m;
  region.refreeze_below_speed_mps = a.refreeze_below_speed_mps;
  region.wake_neighbor_speed_mps = a.wake_neighbor_speed_mps;
  sim_->setActiveRegion(region);
}

void TwinReplay::sampleActiveSpheres(int64_t steps) {
  steps_ += steps;
  sphere_steps_ += static_cast<double>(steps) * sim_->sphereCount();
  active_sphere_steps_ += static_cast<double>(steps) * static_cast<double>(sim_->stats().active_spheres);
}

bool TwinReplay::advance() {
  if (!sim_) throw std::logic_error("TwinReplay::advance() before prepare()");
  if (config_.tool == "vp") return advanceVp();
  const double pass_t = t_enter_ + (sim_->time() - sim_t0_);
  if (pass_t >= t_leave_) return false;
  const int64_t n = std::max<int64_t>(1, std::llround(config_.output_period_s / sim_->timeStep()));
  sim_->step(n);
  sampleActiveSpheres(n);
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
  p.total_s = config_.tool == "vp" ? sim_t_end_ - sim_t0_ : t_leave_ - t_enter_;
  p.simulated_s = sim_ ? std::min(p.total_s, sim_->time() - sim_t0_) : 0.0;
  p.fraction = p.total_s > 0 ? std::min(1.0, p.simulated_s / p.total_s) : 0.0;
  const double wall = wallNow() - wall_start_s_;
  p.real_time_factor = wall > 0 ? p.simulated_s / wall : 0.0;
  p.eta_s = p.real_time_factor > 0 ? std::max(0.0, p.total_s - p.simulated_s) / p.real_time_factor : 0.0;
  p.cart_bin_x_m = rows_.empty() ? x_enter_ : rows_.back().cart_x_m;
  if (sim_) {
    p.active_spheres = sim_->stats().active_spheres;
    p.spheres = sim_->sphereCount();
  }
  p.prepare_wall_s = prepare_wall_s_;
  p.replay_wall_s = wall;
  p.steps = steps_;
  p.sphere_steps = sphere_steps_;
  p.active_sphere_steps = active_sphere_steps_;
  return p;
}

std::string describe(const TwinProgress& p) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "simulated %.3f / %.3f s (%5.1f %%)  cart x %.3f m  real-time factor %.4f  ETA %.0f s  active %lld / %lld spheres",
                p.simulated_s, p.total_s, 100.0 * p.fraction, p.cart_bin_x_m, p.real_time_factor, p.eta_s,
                static_cast<long long>(p.active_spheres), static_cast<long long>(p.spheres));
  return line;
}

core::TruthRun TwinReplay::record() const {
  core::TruthRun run;
  run.source = "dem_twin";
  run.description = "DEM twin of " + measured_.source + " with " + config_.source;
  run.tool_depth_m = tool_depth_m_;
  run.metadata["bulk_density_kg_per_m3"] = bed_.bulk_density_kg_per_m3;
  run.metadata["bed_surface_m"] = bed_.surface_height_m;
  run.metadata["core_bulk_density_kg_per_m3"] = bed_.core_bulk_density_kg_per_m3;
  run.metadata["coordination_number"] = bed_.coordination_number;
  run.metadata["spheres"] = bed_.spheres;
  run.metadata["bodies"] = bed_.bodies;  // free spheres + clumps (a clump bed: fewer bodies than spheres)
  run.metadata["time_step_s"] = sim_ ? sim_->timeStep() : 0.0;
  run.metadata["box_start_bin_x_m"] = config_.box_start_bin_x_m;
  // Every sphere integrated unless the scenario has an active region (then the mean over the run).
  run.metadata["simulated_spheres"] = sim_ ? sim_->sphereCount() : 0;  // after the tool's footprint, clump elements included
  run.metadata["mean_active_spheres"] = steps_ > 0 ? active_sphere_steps_ / steps_ : run.metadata["simulated_spheres"];
  if (config_.active_region.enabled) {
    const auto& a = config_.active_region;
    run.metadata["active_region_ahead_m"] = a.ahead_m;
    run.metadata["active_region_behind_m"] = a.behind_m;
    run.metadata["active_region_half_width_m"] = a.half_width_m;
    run.metadata["active_region_below_m"] = a.below_m;
    run.metadata["active_region_refreeze_below_speed_mps"] = a.refreeze_below_speed_mps;
    run.metadata["active_region_wake_neighbor_speed_mps"] = a.wake_neighbor_speed_mps;
  }
  if (config_.tool == "vp") {
    // VP force for the measuring cone: the same CPR on vp_record_cone_area_m2.
    run.metadata["vp_push_speed_mps"] = config_.vp_push_speed_mps;
    run.metadata["vp_record_cone_area_m2"] = config_.vp_record_cone_area_m2;
    const double scale = config_.vp_record_cone_area_m2 / config_.vp_cone_area_m2;
    for (const auto& v : vp_) {
      core::TruthRun::VpPoint pt;
      pt.x_m = v.bin_x_m;
      pt.y_m = 0.0;
      for (size_t k = 0; k < v.depth_m.size(); ++k) {
        if (!pt.depth_m.empty() && v.depth_m[k] <= pt.depth_m.back()) continue;
        pt.depth_m.push_back(v.depth_m[k]);
        pt.force_n.push_back(std::max(0.0, v.force_n[k]) * scale);
      }
      if (pt.depth_m.size() >= 2) run.addVpPoint(std::move(pt));
    }
    return run;
  }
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

void TwinReplay::findVpPoints() {
  // Each VP point: the cart position while vp_point = k, and the deepest push measured there.
  std::map<int, VpPush> points;
  std::map<int, int> samples;
  for (const auto& c : measured_.cart) {
    if (c.vp_point < 0) continue;
    auto& v = points[c.vp_point];
    v.bin_x_m += c.position_m;
    ++samples[c.vp_point];
    v.max_depth_m = std::max(v.max_depth_m, c.vp_depth_m);
  }
  if (points.empty())
    throw std::runtime_error(measured_.source + ": no vertical-penetrometer points (no /cart/state sample with vp_point >= 0)");
  const double lo = config_.box_start_bin_x_m + config_.vp_wall_margin_m;
  const double hi = config_.box_start_bin_x_m + scene_.bed.box_m.x() - config_.vp_wall_margin_m;
  std::string outside;
  for (auto& [k, v] : points) {
    v.bin_x_m /= samples[k];
    if (config_.vp_max_depth_m >= 0) v.max_depth_m = std::min(v.max_depth_m, config_.vp_max_depth_m);
    if (v.bin_x_m >= lo && v.bin_x_m <= hi && v.max_depth_m > 0.01) {
      v.box_x_m = v.bin_x_m - config_.box_start_bin_x_m;
      vp_.push_back(v);
    } else {
      outside += (outside.empty() ? "" : ", ") + core::formatNumber(v.bin_x_m);
    }
  }
  if (vp_.empty())
    throw std::runtime_error(measured_.source + ": none of the VP points (bin x " + outside + " m) lies inside the DEM box of " +
                             config_.source + " (bin x " + core::formatNumber(lo) + " .. " + core::formatNumber(hi) + " m)");
}

void TwinReplay::prepareVpMotion(double surface) {
  // The cone tip starts 5 mm above the surface, goes down at the push speed to the point's
  // depth (leaving 0.02 m of soil above the floor), comes back up at 4x the speed, and
  // moves above the surface to the next point.
  constexpr double kAbove = 0.005;
  const double v = config_.vp_push_speed_mps;
  box_to_bin_ = Eigen::Vector3d(config_.box_start_bin_x_m, -scene_.bed.box_m.y() / 2, -surface);
  const double y = scene_.bed.box_m.y() / 2;
  sim_t0_ = sim_->time();
  double t = sim_t0_;
  std::vector<dem::MotionProfile::Waypoint> w;
  for (auto& p : vp_) {
    p.max_depth_m = std::min(p.max_depth_m, surface - 0.02);
    if (p.max_depth_m <= 0.01)
      throw std::runtime_error("VP depth does not fit the bed of " + config_.scene_file + " (surface " +
                               core::formatNumber(surface) + " m above the floor)");
    const Eigen::Vector3d top(p.box_x_m, y, surface + kAbove);
    if (!w.empty()) t += 0.05;  // transit above the surface
    p.t_top_s = t;
    w.push_back({t, top});
    t += (p.max_depth_m + kAbove) / v;
    p.t_bottom_s = t;
    w.push_back({t, top - Eigen::Vector3d(0, 0, p.max_depth_m + kAbove)});
    p.t_out_s = t + (p.max_depth_m + kAbove) / (4 * v);
    if (&p != &vp_.back()) {  // the last push ends at its bottom: nothing is measured on the way up
      t = p.t_out_s;
      w.push_back({t, top});
    }
  }
  sim_t_end_ = t;
  const dem::MotionProfile profile(w);
  const int material = scene_.materials.index(scene_.bed.wall_material);
  measured_mesh_count_ = static_cast<int>(config_.measured_meshes.size());
  for (const auto& f : config_.toolMeshFiles()) {
    dem::TriangleMesh mesh = dem::TriangleMesh::readStl(f);
    dem::BodyKinematics k = profile.at(sim_t0_);
    // Particles standing above the mean surface where the cone starts would be caught
    // inside it: clear its start pose's footprint, as for the HP.
    clearFootprint(*sim_, mesh, k.position, &sensor_clump_);
    const int m = sim_->addMesh(mesh, material, k);
    sim_->setMeshMotion(m, [profile](double time) { return profile.at(time); });
    tool_meshes_.push_back(m);
  }
  applyActiveRegion();
  wall_start_s_ = wallNow();
}

bool TwinReplay::advanceVp() {
  if (sim_->time() >= sim_t_end_) return false;
  const int64_t n = std::max<int64_t>(1, std::llround(config_.output_period_s / sim_->timeStep()));
  sim_->step(n);
  sampleActiveSpheres(n);
  const double t = sim_->time();
  for (auto& p : vp_) {
    if (t < p.t_top_s || t > p.t_bottom_s) continue;
    const double depth = (t - p.t_top_s) * config_.vp_push_speed_mps - 0.005;
    if (depth <= 0) break;
    double force = 0.0;
    for (int k = 0; k < measured_mesh_count_; ++k) force += sim_->meshForce(tool_meshes_[k]).z();  // soil pushes up
    p.depth_m.push_back(depth);
    p.force_n.push_back(force);
    break;
  }
  return true;
}

core::TruthRun replayPass(const TwinConfig& config, const core::PassRecord& measured,
                          const std::function<void(const TwinProgress&)>& progress, double progress_period_s,
                          const TwinModel& model) {
  TwinReplay r(config, measured, dem::loadSceneConfig(config.scene_file), model);
  r.prepare();
  double next = wallNow() + progress_period_s;
  try {
    while (r.advance()) {
      if (progress && wallNow() >= next) {
        progress(r.progress());
        next = wallNow() + progress_period_s;
      }
    }
  } catch (const dem::BlowUpError& e) {
    core::TruthRun partial = r.record();
    partial.metadata["blow_up_time_s"] = e.time_s;
    partial.metadata["blow_up_step"] = static_cast<double>(e.step);
    throw ReplayBlowUp(e, std::move(partial));
  }
  if (progress) progress(r.progress());
  return r.record();
}

}  // namespace soilbin_twin::twin
