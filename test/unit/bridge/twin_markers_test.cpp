// SPDX-License-Identifier: MIT
// The twin's rviz markers as plain functions (no ROS master, no DEM): the speed colour
// scale, decimation of the soil spheres, the tracer layer and its colour, the section view
// and the tool mesh marker with its package:// resource.
#include <gtest/gtest.h>

#include <filesystem>

#include "soilbin_twin/bridge/twin_markers.h"

namespace soilbin_twin::bridge {
namespace {

void expectColour(const std_msgs::ColorRGBA& c, float r, float g, float b) {
  EXPECT_FLOAT_EQ(c.r, r);
  EXPECT_FLOAT_EQ(c.g, g);
  EXPECT_FLOAT_EQ(c.b, b);
  EXPECT_FLOAT_EQ(c.a, 1.0f);
}

const visualization_msgs::Marker& byNs(const visualization_msgs::MarkerArray& a, const std::string& ns) {
  for (const auto& m : a.markers)
    if (m.ns == ns) return m;
  throw std::runtime_error("no marker namespace " + ns);
}

/// `n` soil spheres (ids 0..n-1) on a line at y = +0.01, at rest, radius 5 mm.
SphereView soilLine(int n) {
  SphereView v;
  for (int i = 0; i < n; ++i) {
    v.position_m.emplace_back(0.01 * i, 0.01, -0.05);
    v.velocity_mps.emplace_back(0, 0, 0);
    v.radius_m.push_back(0.005);
    v.id.push_back(i);
    v.clump.push_back(-1);
  }
  return v;
}

TEST(TwinMarkers, SpeedColourIsThePaperJetScale) {
  expectColour(speedColour(0.0), 0, 0, 1);     // at rest: blue
  expectColour(speedColour(0.25), 0, 1, 1);    // cyan
  expectColour(speedColour(0.5), 0, 1, 0);     // green
  expectColour(speedColour(0.75), 1, 1, 0);    // yellow
  expectColour(speedColour(1.0), 1, 0, 0);     // speed_scale and faster: red
  expectColour(speedColour(-3.0), 0, 0, 1);    // clamped
  expectColour(speedColour(7.0), 1, 0, 0);
  expectColour(speedColour(std::nan("")), 1, 0, 0);  // a blown-up sphere stands out
  const auto mid = speedColour(0.125);                // blue → cyan: green ramps up
  EXPECT_FLOAT_EQ(mid.g, 0.5f);
  EXPECT_FLOAT_EQ(mid.b, 1.0f);
}

TEST(TwinMarkers, SoilSpheresColouredBySpeedOverTheScale) {
  TwinMarkerConfig c;
  c.speed_scale_mps = 0.5;
  auto v = soilLine(3);
  v.velocity_mps[1] = {0.0, 0.0, 0.25};  // half the scale: green
  v.velocity_mps[2] = {0.3, 0.4, 0.0};   // 0.5 m/s: red
  const auto a = particleMarkers(c, {}, v, ros::Time(1.0));
  const auto& soil = byNs(a, "soil");
  EXPECT_EQ(soil.type, visualization_msgs::Marker::SPHERE_LIST);
  EXPECT_EQ(soil.header.frame_id, "bin");
  EXPECT_DOUBLE_EQ(soil.scale.x, 0.01);  // diameter of the mean radius
  ASSERT_EQ(soil.points.size(), 3u);
  ASSERT_EQ(soil.colors.size(), 3u);
  expectColour(soil.colors[0], 0, 0, 1);
  expectColour(soil.colors[1], 0, 1, 0);
  expectColour(soil.colors[2], 1, 0, 0);
  // No tracers and no sensor: those lists are deleted, not left stale in rviz.
  EXPECT_EQ(byNs(a, "tracers").action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(byNs(a, "sensor").action, visualization_msgs::Marker::DELETE);
}

TEST(TwinMarkers, DecimationKeepsEveryStrideThIdUpToTheLimit) {
  TwinMarkerConfig c;
  c.max_particles_shown = 100;
  const auto v = soilLine(1000);  // stride ceil(1000 / 100) = 10
  const auto soil = byNs(particleMarkers(c, {}, v, ros::Time(1.0)), "soil");
  ASSERT_EQ(soil.points.size(), 100u);
  EXPECT_DOUBLE_EQ(soil.points[1].x, 0.10);  // id 10
  c.max_particles_shown = 300;                // stride ceil(1000 / 300) = 4 → 250 spheres
  EXPECT_EQ(byNs(particleMarkers(c, {}, v, ros::Time(1.0)), "soil").points.size(), 250u);
  c.max_particles_shown = 20000;              // fewer than the limit: all of them
  EXPECT_EQ(byNs(particleMarkers(c, {}, v, ros::Time(1.0)), "soil").points.size(), 1000u);
}

TEST(TwinMarkers, TracerLayerAboveTheSensorInYellowAndNeverDecimated) {
  SphereView v = soilLine(0);
  const auto add = [&](Eigen::Vector3d p, int id, int clump) {
    v.position_m.push_back(p);
    v.velocity_mps.emplace_back(0, 0, 2.0);  // fast: would be red as soil
    v.radius_m.push_back(0.005);
    v.id.push_back(id);
    v.clump.push_back(clump);
  };
  const Eigen::Vector3d sensor(1.0, 0.02, -0.06);
  add({1.00, 0.03, -0.02}, 3, -1);   // above the sensor: tracer
  add({1.03, 0.05, -0.04}, 4, -1);   // within 0.04 in x and y: tracer
  add({1.06, 0.03, -0.02}, 5, -1);   // 0.06 off in x: soil
  add({1.00, 0.03, -0.08}, 6, -1);   // below the sensor: soil
  add({1.00, 0.02, -0.06}, 7, 0);    // a sphere of the sensor clump itself
  const auto mask = tracerMask(v, sensor, 0.04);
  ASSERT_EQ(mask.size(), 8u);
  EXPECT_TRUE(mask[3] && mask[4]);
  EXPECT_FALSE(mask[5] || mask[6] || mask[7]);

  TwinMarkerConfig c;
  c.max_particles_shown = 2;  // 4 soil spheres (tracers included): stride 2; tracers are all kept
  const auto a = particleMarkers(c, mask, v, ros::Time(1.0));
  const auto& tracers = byNs(a, "tracers");
  EXPECT_EQ(tracers.action, visualization_msgs::Marker::ADD);
  ASSERT_EQ(tracers.points.size(), 2u);
  EXPECT_FLOAT_EQ(tracers.color.r, 1.0f);  // yellow, off the speed scale
  EXPECT_FLOAT_EQ(tracers.color.g, 0.9f);
  EXPECT_FLOAT_EQ(tracers.color.b, 0.0f);
  EXPECT_TRUE(tracers.colors.empty());
  const auto& sensor_m = byNs(a, "sensor");
  ASSERT_EQ(sensor_m.points.size(), 1u);
  EXPECT_DOUBLE_EQ(sensor_m.points[0].z, -0.06);
  EXPECT_EQ(byNs(a, "soil").points.size(), 1u);  // ids 5, 6 at stride 2: only 6
}

TEST(TwinMarkers, SectionViewHidesSoilInFrontOfThePlaneButNotTheSensor) {
  SphereView v = soilLine(4);
  v.position_m[0].y() = -0.02;  // in front of the section at y = 0
  v.position_m[1].y() = -0.02;
  v.clump[1] = 0;               // a sensor sphere: always drawn
  TwinMarkerConfig c;
  auto a = particleMarkers(c, {}, v, ros::Time(1.0));
  EXPECT_EQ(byNs(a, "soil").points.size(), 2u);
  EXPECT_EQ(byNs(a, "sensor").points.size(), 1u);
  c.section_view = false;
  a = particleMarkers(c, {}, v, ros::Time(1.0));
  EXPECT_EQ(byNs(a, "soil").points.size(), 3u);
}

TEST(TwinMarkers, MeshMarkerUsesThePackageResourceOfShippedTools) {
  const std::string stl = std::string(SOILBIN_SOURCE_DIR) + "/config/tools/hp_cone.stl";
  EXPECT_EQ(TwinMarkers::meshResource(stl), "package://soilbin_twin/config/tools/hp_cone.stl");
  // A relative path into the package resolves the same way.
  const auto rel = std::filesystem::relative(stl, std::filesystem::current_path()).string();
  EXPECT_EQ(TwinMarkers::meshResource(rel), "package://soilbin_twin/config/tools/hp_cone.stl");
  // Outside config/tools: an absolute file:// URL.
  EXPECT_EQ(TwinMarkers::meshResource("/tmp/my_tool.stl"), "file:///tmp/my_tool.stl");

  TwinMarkerConfig c;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  const auto m = meshMarker(c, 0, stl, {1.4, 0.0, -0.09}, q, ros::Time(2.0));
  EXPECT_EQ(m.type, visualization_msgs::Marker::MESH_RESOURCE);
  EXPECT_EQ(m.ns, "tools");
  EXPECT_EQ(m.id, 0);
  EXPECT_EQ(m.mesh_resource, "package://soilbin_twin/config/tools/hp_cone.stl");
  EXPECT_EQ(m.header.frame_id, "bin");
  EXPECT_DOUBLE_EQ(m.header.stamp.toSec(), 2.0);
  EXPECT_DOUBLE_EQ(m.pose.position.x, 1.4);
  EXPECT_DOUBLE_EQ(m.pose.position.z, -0.09);
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, q.w());
  EXPECT_DOUBLE_EQ(m.pose.orientation.y, q.y());
  EXPECT_DOUBLE_EQ(m.scale.x, 1.0);  // STL in metres
  EXPECT_GT(m.color.b, m.color.r);   // steel blue, not on the speed scale
  EXPECT_GT(m.color.b, m.color.g);
  const auto other = meshMarker(c, 1, std::string(SOILBIN_SOURCE_DIR) + "/config/tools/hp_body.stl", {}, q,
                                ros::Time(2.0));
  EXPECT_EQ(other.id, 1);
  EXPECT_NE(other.color.r, m.color.r);  // the measured tool (index 0) is lighter
}

TEST(TwinMarkers, ConfigValidationNamesTheKey) {
  TwinMarkerConfig c;
  EXPECT_TRUE(c.validate().empty());
  c.max_particles_shown = 0;
  c.speed_scale_mps = -1;
  const auto e = c.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("max_particles_shown"), std::string::npos);
  EXPECT_NE(e[1].find("speed_scale_mps"), std::string::npos);
  EXPECT_THROW(TwinMarkers{c}, std::runtime_error);
}

}  // namespace
}  // namespace soilbin_twin::bridge
