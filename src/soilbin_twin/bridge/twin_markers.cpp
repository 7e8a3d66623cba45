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

int TwinMarkers::markTracers(const twin::TwinReplay& replay) {
  const auto& sim = replay.simulation();
  const auto& p = sim.positions();
  const auto& ids = sim.ids();
  const auto& clump = sim.sphereClump();
  int max_id = 0;
  for (int id : ids) max_id = std::max(max_id, id);
  tracer_by_id_.assign(max_id + 1, false);
  if (replay.sensorClump() < 0) return 0;
  const Eigen::Vector3d s = sim.clumpState(replay.sensorClump()).position;
  int n = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (clump[i] >= 0) continue;
    if (std::abs(p[i].x() - s.x()) <= config_.tracer_half_width_m &&
        std::abs(p[i].y() - s.y()) <= config_.tracer_half_width_m && p[i].z() > s.z()) {
      tracer_by_id_[ids[i]] = true;
      ++n;
    }
  }
  return n;
}

visualization_msgs::MarkerArray TwinMarkers::particles(const twin::TwinReplay& replay, const ros::Time& stamp) const {
  const auto& sim = replay.simulation();
  const auto& p = sim.positions();
  const auto& v = sim.velocities();
  const auto& r = sim.radii();
  const auto& ids = sim.ids();
  const auto& clump = sim.sphereClump();
  double mean_r = 0.0;
  for (double x : r) mean_r += x;
  mean_r = r.empty() ? 0.005 : mean_r / r.size();
  auto soil = sphereList(config_.frame_id, stamp, "soil", 2.0 * mean_r);
  auto tracers = sphereList(config_.frame_id, stamp, "tracers", 2.0 * mean_r);
  tracers.color = rgba(1.0f, 0.9f, 0.0f);
  auto sensor = sphereList(config_.frame_id, stamp, "sensor", 2.0 * mean_r);
  sensor.color = rgba(0.6f, 0.3f, 0.0f);
  const int soil_count = static_cast<int>(std::count(clump.begin(), clump.end(), -1));
  const int stride = std::max(1, (soil_count + config_.max_particles_shown - 1) / config_.max_particles_shown);
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d q = replay.toBin(p[i]);
    if (clump[i] >= 0) {
      sensor.points.push_back(point(q));
    } else if (config_.section_view && q.y() < config_.section_y_m) {
      continue;
    } else if (ids[i] < static_cast<int>(tracer_by_id_.size()) && tracer_by_id_[ids[i]]) {
      tracers.points.push_back(point(q));
    } else if (ids[i] % stride == 0) {
      soil.points.push_back(point(q));
      soil.colors.push_back(speedColour(v[i].norm() / config_.speed_scale_mps));
    }
  }
  visualization_msgs::MarkerArray a;
  for (auto* m : {&soil, &tracers, &sensor}) {
    if (m->points.empty()) m->action = visualization_msgs::Marker::DELETE;
    a.markers.push_back(*m);
  }
  return a;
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
    visualization_msgs::Marker m;
    m.header.frame_id = config_.frame_id;
    m.header.stamp = stamp;
    m.ns = "tools";
    m.id = static_cast<int>(k);
    m.type = visualization_msgs::Marker::MESH_RESOURCE;
    m.action = visualization_msgs::Marker::ADD;
    m.mesh_resource = meshResource(mesh_files[k]);
    m.pose.position = point(replay.toBin(kin.position));
    m.pose.orientation.w = kin.orientation.w();
    m.pose.orientation.x = kin.orientation.x();
    m.pose.orientation.y = kin.orientation.y();
    m.pose.orientation.z = kin.orientation.z();
    m.scale.x = m.scale.y = m.scale.z = 1.0;  // STL in metres
    m.color = k == 0 ? rgba(0.62f, 0.72f, 1.0f) : rgba(0.5f, 0.6f, 0.85f);  // steel blue: off the speed scale
    a.markers.push_back(m);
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
