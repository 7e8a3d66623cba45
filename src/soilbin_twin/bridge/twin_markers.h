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
