// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// YAML loading of a DEM scene: engine settings, materials and pairs (paper Tables 1-3),
/// contact effects, the bed to deposit and the buried sensor. Keys and ranges are listed in
/// config/dem/*.yaml. Pair entries name their materials with `material_a` / `material_b`.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/clump_template.h"
#include "soilbin_twin/dem/effects/registry.h"
#include "soilbin_twin/dem/materials.h"
#include "soilbin_twin/dem/simulation.h"

namespace soilbin_twin::dem {

/// Gravitational deposition of a bed into an open box with its corner at the origin.
struct BedConfig {
  Eigen::Vector3d box_m = Eigen::Vector3d(0.6, 0.3, 0.35);  ///< inner size [m]
  int particle_count = 0;              ///< > 0: this many spheres, else from fill_height_m
  double fill_height_m = 0.3;          ///< target bed height [m] (used when particle_count = 0)
  double estimated_solid_fraction = 0.55;  ///< to turn fill_height_m into a count, (0, 0.74]
  double radius_min_m = 0.006965;      ///< uniform radius distribution [m]
  double radius_max_m = 0.00735;
  std::string particle_material = "sandy_soil";
  std::string wall_material = "wall_and_tools";
  /// Soil particle shape: "sphere" or "paper_clump" (4-sphere clump of clump_template.h).
  std::string particle_shape = "sphere";
  uint64_t seed = 1;                    ///< insertion lattice jitter and radii
  double deposition_time_step_factor = 1.0;  ///< dt multiplier while depositing, [1, 4]
  double settle_max_speed_mps = 0.02;   ///< settled when every particle is slower than this
  double settle_check_interval_s = 0.02;
  double settle_max_time_s = 3.0;       ///< give up (report settled = false) after this
  std::vector<std::string> validate() const;
};

/// The buried displacement sensor (paper: 0.0856 kg clump at 0.2 m depth) and its trench.
struct SensorConfig {
  bool enabled = false;
  std::string material = "displacement_sensor";
  double mass_kg = 0.0856;
  std::vector<ClumpSphere> spheres;    ///< element spheres in the sensor frame
  Eigen::Vector2d center_xy_m = Eigen::Vector2d(0.3, 0.15);  ///< horizontal position [m]
  double depth_m = 0.2;               ///< centre depth below the settled surface [m]
  double trench_length_m = 0.08;      ///< along x [m]; the trench spans the bin width
  std::vector<std::string> validate() const;
};

/// Everything a scene file holds.
struct SceneConfig {
  SimulationConfig simulation;
  MaterialTable materials;
  std::vector<EffectSpec> effects;
  BedConfig bed;
  SensorConfig sensor;
  std::string source;  ///< file it came from
  /// New effect instances, configured (one set per Simulation).
  std::vector<std::unique_ptr<ContactEffect>> makeEffects() const;
};

/// Reads `dem:` (required), `bed:` and `sensor:` (optional) from a YAML file. `dem` may
/// hold `materials_file: <path relative to this file>` instead of materials/pairs. Throws
/// core::ConfigError naming file, key, value and allowed range; unknown keys are errors.
SceneConfig loadSceneConfig(const std::string& path);
SceneConfig loadSceneConfigString(const std::string& yaml, const std::string& source_name,
                                  const std::string& base_dir = ".");

/// Reads the `dem:` section of `root` into `scene` (materials, pairs, model, effects).
void readDemSection(const core::ConfigNode& dem, const std::string& base_dir, SceneConfig& scene);

/// 64-bit key of everything that determines a deposited bed (engine settings, the bed's
/// particle and wall materials and their pairs, effects, bed), FNV-1a of a canonical text;
/// a checkpoint is valid only for its key. Other materials of the table (the sensor's) do
/// not enter: changing them reuses the bed.
uint64_t bedConfigKey(const SceneConfig& scene);
/// The canonical text hashed by bedConfigKey (for diagnostics), with the materials named in
/// `extra_materials` (and their pairs) as well: the trenched bed adds the sensor's.
std::string bedConfigText(const SceneConfig& scene, const std::vector<std::string>& extra_materials = {});

}  // namespace soilbin_twin::dem
