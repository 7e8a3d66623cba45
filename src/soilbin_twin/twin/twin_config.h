// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace soilbin_twin::twin {

/// One twin scenario (config/twin/*.yaml, section `twin:`): which DEM scene, which tool,
/// where the DEM box sits along the measured pass.
///
/// Frames: the measurement's `bin` frame has x along the bin from the start of the
/// measuring section, y left, z = 0 at the soil surface. The DEM box has its corner at
/// the origin; its x = 0 lies at bin x = `box_start_bin_x_m`, its y centre at bin y = 0
/// and its settled surface at bin z = 0. A box shorter than the pass replays the part of
/// the pass that crosses it (the paper's 3 × 0.7 × 0.5 m bed replays the whole section).
/// The active region of a scenario (`twin.active_region`, issue 14): a box that travels with
/// the tool (its first measured mesh; the meshes' origin is the tool tip) so that only the
/// soil near the tool is integrated; spheres outside are frozen obstacles (dem::ActiveRegion).
/// In the tool's frame (x along the pass, y left, z up): x from -behind_m to +ahead_m, y
/// within +-half_width_m of the tool's centre line, z from below_m under the tip to the top
/// of the bed box. Accuracy: README "Active region" and twin_active_region_test.
struct TwinActiveRegion {
  bool enabled = false;
  double ahead_m = 0.0;        ///< soil woken this far ahead of the tool tip [m]
  double behind_m = 0.0;       ///< ... and kept active this far behind it [m] (covers the tool)
  double half_width_m = 0.0;   ///< each side of the tool's centre line [m]
  double below_m = 0.0;        ///< under the tool tip [m]
  double wake_margin_m = 0.01;            ///< dem::ActiveRegion::wake_margin_m [m]
  double refreeze_below_speed_mps = 0.01; ///< behind the box, spheres slower than this freeze again [m/s]
  /// Outside the box, a sphere touching an active one faster than this is woken (0: off) [m/s]
  double wake_neighbor_speed_mps = 0.0;
};

struct TwinConfig {
  std::string source;           ///< the file it came from
  std::string scene_file;       ///< DEM scene (config/dem/*.yaml), absolute after loading
  std::string bed_cache_dir = "/tmp/soilbin_twin_beds";  ///< settled beds, keyed by config
  std::string tool = "hp";      ///< hp (cone + body, with the buried sensor), sweep or vp
  std::vector<std::string> measured_meshes;  ///< STL files whose force is the tool's signal
  std::vector<std::string> other_meshes;     ///< STL files of the same tool (e.g. HP body)
  double box_start_bin_x_m = 1.2;   ///< bin x of the box's x = 0 [m]
  double tool_start_box_x_m = 0.03; ///< tool tip x inside the box when the replay starts [m]
  double tool_end_margin_m = 0.05;  ///< stop this far before the far wall [m]
  double tool_depth_override_m = -1.0;  ///< >= 0: use instead of the pass's depth [m]
  double output_period_s = 0.01;    ///< run-record row period [s] (100 Hz like the gauges)
  bool place_sensor = true;         ///< trench-and-place the displacement sensor
  // Vertical penetrometer (tool: vp). Each VP point of the measured pass whose bin x lies
  // inside the box (at least `vp_wall_margin_m` from its ends) is pushed at the box's y
  // centre, from just above the surface to the point's measured maximum depth.
  /// Push speed of the twin [m/s]; the paper pushes at 0.02 m/s. A faster push is allowed
  /// only with the quasi-static check of bench/twin/vp_push_speed.sh (README "VP push speed").
  double vp_push_speed_mps = 0.02;
  double vp_max_depth_m = -1.0;       ///< >= 0: push at most this deep [m]
  double vp_wall_margin_m = 0.05;     ///< cone axis at least this far from the x walls [m]
  double vp_cone_area_m2 = 3.85e-3;   ///< projected area of the simulated cone (paper 38.5 cm²)
  /// The run record's VP force is for a cone of this area (the measuring gauge's, config/daq.yaml
  /// vp.projected_area_m2): force_n = CPR_twin · area, so the record plays as a measurement.
  double vp_record_cone_area_m2 = 1.0e-4;
  TwinActiveRegion active_region;     ///< absent: every sphere is integrated
  /// > 0: the replay's time step [s] instead of the scene's (the bed is still deposited, and
  /// the sensor placed, at the scene's). Checked by the engine's stiffness check; its
  /// accuracy: README "Replay time step" and twin_active_region_tests.
  double replay_time_step_s = 0.0;

  /// measured_meshes then other_meshes: the order of the tool's meshes in the simulation.
  std::vector<std::string> toolMeshFiles() const {
    std::vector<std::string> files = measured_meshes;
    files.insert(files.end(), other_meshes.begin(), other_meshes.end());
    return files;
  }

  /// Every file the scenario reads, in a fixed order, as (what, path): "scenario", "scene",
  /// "materials" (the scene's dem.materials_file, when it names one) and one "mesh" per
  /// toolMeshFiles() entry. For the digests of twin inputs (evaluation_cache.h,
  /// liggghts_job_inputs.h).
  std::vector<std::pair<std::string, std::string>> inputFiles() const;

  /// Reads `twin:`; relative paths are taken from the file's folder. Throws
  /// core::ConfigError naming file, key, value and allowed range.
  static TwinConfig loadFile(const std::string& path);
};

}  // namespace soilbin_twin::twin
