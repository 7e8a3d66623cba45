// SPDX-License-Identifier: MIT
#pragma once

#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::bridge {

/// How the twin's bed is drawn in rviz.
struct TwinMarkerConfig {
  std::string frame_id = "bin";        ///< frame of every marker (the measurement's bin frame)
  int max_particles_shown = 20000;     ///< soil spheres drawn at most (decimated by id); > 0
  double speed_scale_mps = 1.0;        ///< speed drawn red; 0 is blue [m/s], > 0
  double tracer_half_width_m = 0.04;   ///< tracer column half width around the sensor [m], > 0
  /// Section view like the paper's velocity figures: soil and tracer spheres with bin
  /// y < `section_y_m` are not drawn, so the tool and the paths at y = 0 stay visible.
  bool section_view = true;
  double section_y_m = 0.0;            ///< bin y of the section plane [m], |y| <= 10
  /// Every problem found (empty when valid).
  std::vector<std::string> validate() const;
};

/// Colour of a speed on the blue → cyan → green → yellow → red scale of the paper's velocity
/// figures; `fraction` = speed / speed_scale, clamped to [0, 1].
std_msgs::ColorRGBA speedColour(double fraction);

/// A bed's spheres in plain arrays (bin frame), index i the same sphere in each; `clump` is
/// the clump index of a sphere or −1 for soil. What particleMarkers() draws.
struct SphereView {
  std::vector<Eigen::Vector3d> position_m, velocity_mps;
  std::vector<double> radius_m;
  std::vector<int> id, clump;
};

/// Ids of the soil spheres (clump −1) within `half_width_m` of `sensor_m` in x and y and
/// above it: the tracer layer, as a mask indexed by id (size max id + 1).
std::vector<bool> tracerMask(const SphereView& spheres, const Eigen::Vector3d& sensor_m, double half_width_m);

/// `/twin/particles` from plain arrays: "soil" (SPHERE_LIST coloured by speed, every
/// stride-th id kept, stride = ceil(soil spheres / max_particles_shown)), "tracers"
/// (yellow, never decimated) and "sensor" (clump spheres, brown, never cut by the
/// section); an empty list is sent as DELETE. Sphere diameter = 2 × mean radius.
visualization_msgs::MarkerArray particleMarkers(const TwinMarkerConfig& config, const std::vector<bool>& tracer_by_id,
                                                const SphereView& spheres, const ros::Time& stamp);

/// One `/twin/tools` marker: MESH_RESOURCE `TwinMarkers::meshResource(stl_path)` with id
/// `index` in namespace "tools" at `position_m`/`orientation` (bin frame), scale 1 (STL in
/// metres), steel blue (off the speed scale; the measured tool, index 0, lighter).
visualization_msgs::Marker meshMarker(const TwinMarkerConfig& config, int index, const std::string& stl_path,
                                      const Eigen::Vector3d& position_m, const Eigen::Quaterniond& orientation,
                                      const ros::Time& stamp);

/// Builds the twin's rviz markers from the simulation state of a prepared TwinReplay.
/// Tracers are the soil spheres that lie above the sensor clump (within
/// `tracer_half_width_m` of it in x and y) when `markTracers()` is called after prepare();
/// they are kept by particle id, so they stay tracers as the bed moves.
class TwinMarkers {
 public:
  explicit TwinMarkers(TwinMarkerConfig config);

  /// Marks the tracer layer (call once, after TwinReplay::prepare()); returns its size.
  int markTracers(const twin::TwinReplay& replay);
  /// `/twin/particles`: namespace "soil" (SPHERE_LIST coloured by speed, decimated),
  /// "tracers" (yellow) and "sensor" (the clump's spheres, brown); positions in the bin frame.
  visualization_msgs::MarkerArray particles(const twin::TwinReplay& replay, const ros::Time& stamp) const;
  /// `/twin/tools`: one MESH_RESOURCE marker per tool mesh at its pose in the bin frame;
  /// `mesh_files` are the STL files in the order of TwinReplay::toolMeshes().
  visualization_msgs::MarkerArray tools(const twin::TwinReplay& replay, const std::vector<std::string>& mesh_files,
                                        const ros::Time& stamp) const;
  /// rviz resource of an STL file: `package://soilbin_twin/config/tools/<name>.stl` when the
  /// file lies in the package's config/tools, else `file://<absolute path>`.
  static std::string meshResource(const std::string& stl_path);

 private:
  TwinMarkerConfig config_;
  std::vector<bool> tracer_by_id_;
};

}  // namespace soilbin_twin::bridge
