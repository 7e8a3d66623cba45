// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/twin_markers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace soilbin_twin::bridge {

namespace {

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

visualization_msgs::Marker sphereList(const std::string& frame, const ros::Time& stamp, const std::string& ns,
                                      double diameter_m) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = 0;
  m.type = visualization_msgs::Marker::SPHERE_LIST;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = diameter_m;
  m.color = rgba(1, 1, 1);
  return m;
}

}  // namespace

std::vector<std::string> TwinMarkerConfig::validate() const {
  std::vector<std::string> e;
  if (frame_id.empty()) e.push_back("frame_id must not be empty");
  if (!(max_particles_shown > 0 && max_particles_shown <= 2000000))
    e.push_back("max_particles_shown = " + std::to_string(max_particles_shown) + " is outside [1, 2000000]");
  if (!(speed_scale_mps > 0.0 && speed_scale_mps <= 100.0))
    e.push_back("speed_scale_mps = " + std::to_string(speed_scale_mps) + " is outside (0, 100] m/s");
  if (!(tracer_half_width_m > 0.0 && tracer_half_width_m <= 1.0))
    e.push_back("tracer_half_width_m = " + std::to_string(tracer_half_width_m) + " is outside (0, 1] m");
  if (!(std::abs(section_y_m) <= 10.0))
    e.push_back("section_y_m = " + std::to_string(section_y_m) + " is outside [-10, 10] m");
  return e;
}

std_msgs::ColorRGBA speedColour(double fraction) {
  // Piecewise-linear "jet" scale: blue (0) → cyan (0.25) → green (0.5) → yellow (0.75) → red (1).
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 1.0;
  const auto ramp = [](double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); };
  return rgba(ramp(4.0 * f - 2.0), ramp(f < 0.75 ? 4.0 * f : 4.0 - 4.0 * f), ramp(2.0 - 4.0 * f));
}

TwinMarkers::TwinMarkers(TwinMarkerConfig config) : config_(std::move(config)) {
  const auto e = config_.validate();
  if (!e.empty()) {
    std::string msg = "twin markers:";
    for (const auto& s : e) msg += " " + s + ";";
    throw std::runtime_error(msg);
  }
}

std::vector<bool> tracerMask(const SphereView& spheres, const Eigen::Vector3d& sensor_m, double half_width_m) {
  int max_id = 0;
  for (int id : spheres.id) max_id = std::max(max_id, id);
  std::vector<bool> mask(spheres.id.empty() ? 0 : max_id + 1, false);
  const auto& p = spheres.position_m;
  for (size_t i = 0; i < p.size(); ++i)
    if (spheres.clump[i] < 0 && std::abs(p[i].x() - sensor_m.x()) <= half_width_m &&
        std::abs(p[i].y() - sensor_m.y()) <= half_width_m && p[i].z() > sensor_m.z())
      mask[spheres.id[i]] = true;
  return mask;
}

visualization_msgs::MarkerArray particleMarkers(const TwinMarkerConfig& config, const std::vector<bool>& tracer_by_id,
                                                const SphereView& spheres, const ros::Time& stamp) {
  const auto& p = spheres.position_m;
  const auto& r = spheres.radius_m;
  const auto& ids = spheres.id;
  const auto& clump = spheres.clump;
  double mean_r = 0.0;
  for (double x : r) mean_r += x;
  mean_r = r.empty() ? 0.005 : mean_r / r.size();
  auto soil = sphereList(config.frame_id, stamp, "soil", 2.0 * mean_r);
  auto tracers = sphereList(config.frame_id, stamp, "tracers", 2.0 * mean_r);
  tracers.color = rgba(1.0f, 0.9f, 0.0f);
  auto sensor = sphereList(config.frame_id, stamp, "sensor", 2.0 * mean_r);
  sensor.color = rgba(0.6f, 0.3f, 0.0f);
  const int soil_count = static_cast<int>(std::count(clump.begin(), clump.end(), -1));
  const int stride = std::max(1, (soil_count + config.max_particles_shown - 1) / config.max_particles_shown);
  for (size_t i = 0; i < p.size(); ++i) {
    if (clump[i] >= 0) {
      sensor.points.push_back(point(p[i]));
    } else if (config.section_view && p[i].y() < config.section_y_m) {
      continue;
    } else if (ids[i] >= 0 && ids[i] < static_cast<int>(tracer_by_id.size()) && tracer_by_id[ids[i]]) {
      tracers.points.push_back(point(p[i]));
    } else if (ids[i] % stride == 0) {
      soil.points.push_back(point(p[i]));
      soil.colors.push_back(speedColour(spheres.velocity_mps[i].norm() / config.speed_scale_mps));
    }
  }
  visualization_msgs::MarkerArray a;
  for (auto* m : {&soil, &tracers, &sensor}) {
    if (m->points.empty()) m->action = visualization_msgs::Marker::DELETE;
    a.markers.push_back(*m);
  }
  return a;
}

visualization_msgs::Marker meshMarker(const TwinMarkerConfig& config, int index, const std::string& stl_path,
                                      const Eigen::Vector3d& position_m, const Eigen::Quaterniond& orientation,
                                      const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = config.frame_id;
  m.header.stamp = stamp;
  m.ns = "tools";
  m.id = index;
  m.type = visualization_msgs::Marker::MESH_RESOURCE;
  m.action = visualization_msgs::Marker::ADD;
  m.mesh_resource = TwinMarkers::meshResource(stl_path);
  m.pose.position = point(position_m);
  m.pose.orientation.w = orientation.w();
  m.pose.orientation.x = orientation.x();
  m.pose.orientation.y = orientation.y();
  m.pose.orientation.z = orientation.z();
  m.scale.x = m.scale.y = m.scale.z = 1.0;  // STL in metres
  m.color = index == 0 ? rgba(0.62f, 0.72f, 1.0f) : rgba(0.5f, 0.6f, 0.85f);  // steel blue: off the speed scale
  return m;
}

namespace {

SphereView sphereView(const twin::TwinReplay& replay) {
  const auto& sim = replay.simulation();
  SphereView v;
  for (const auto& p : sim.positions()) v.position_m.push_back(replay.toBin(p));
  v.velocity_mps = sim.velocities();
  v.radius_m = sim.radii();
  v.id = sim.ids();
  v.clump = sim.sphereClump();
  return v;
}

}  // namespace

int TwinMarkers::markTracers(const twin::TwinReplay& replay) {
  tracer_by_id_.clear();
  if (replay.sensorClump() < 0) return 0;
  const Eigen::Vector3d s = replay.toBin(replay.simulation().clumpState(replay.sensorClump()).position);
  tracer_by_id_ = tracerMask(sphereView(replay), s, config_.tracer_half_width_m);
  return static_cast<int>(std::count(tracer_by_id_.begin(), tracer_by_id_.end(), true));
}

visualization_msgs::MarkerArray TwinMarkers::particles(const twin::TwinReplay& replay, const ros::Time& stamp) const {
  return particleMarkers(config_, tracer_by_id_, sphereView(replay), stamp);
}

visualization_msgs::MarkerArray TwinMarkers::tools(const twin::TwinReplay& replay,
                                                   const std::vector<std::string>& mesh_files,
                                                   const ros::Time& stamp) const {
  const auto& meshes = replay.toolMeshes();
  if (mesh_files.size() != meshes.size())
    throw std::logic_error("twin markers: " + std::to_string(mesh_files.size()) + " mesh files for " +
                           std::to_string(meshes.size()) + " tool meshes");
  visualization_msgs::MarkerArray a;
  for (size_t k = 0; k < meshes.size(); ++k) {
    const auto& kin = replay.simulation().meshKinematics(meshes[k]);
    a.markers.push_back(
        meshMarker(config_, static_cast<int>(k), mesh_files[k], replay.toBin(kin.position), kin.orientation, stamp));
  }
  return a;
}

std::string TwinMarkers::meshResource(const std::string& stl_path) {
  namespace fs = std::filesystem;
  const fs::path p = fs::weakly_canonical(fs::absolute(stl_path));
  const fs::path dir = p.parent_path();
  if (dir.filename() == "tools" && dir.parent_path().filename() == "config")
    return "package://soilbin_twin/config/tools/" + p.filename().string();
  return "file://" + p.string();
}

}  // namespace soilbin_twin::bridge
