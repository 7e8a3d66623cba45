// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Workflow around the engine: build a Simulation from a scene, deposit a bed under
/// gravity until it settles, measure it, cache it in a checkpoint keyed by the config, and
/// the paper's trench-and-place step for the displacement sensor (paper sec. 2.5: particles
/// removed to 0.2 m depth over 0.08 m of length, the sensor clump placed, refilled).
///
/// Typical use by the twin node:
/// ```
/// SceneConfig scene = loadSceneConfig("config/dem/sensor_scene_2900.yaml");
/// BedReport bed;
/// auto sim = loadOrDepositBed(scene, "/tmp/soilbin_beds", &bed);  // cached by config key
/// TrenchReport tr = trenchAndPlace(scene, *sim);                   // buried sensor clump
/// int hp = sim->addMesh(TriangleMesh::readStl("hp.stl", 1e-3),     // STL in mm
///                       scene.materials.index("wall_and_tools"));
/// MotionProfile path = MotionProfile::linear(start, {0.5, 0, 0}, sim->time(), sim->time() + 6);
/// sim->setMeshMotion(hp, [path](double t) { return path.at(t); });
/// sim->step(100);
/// Eigen::Vector3d F = sim->meshForce(hp), M = sim->meshTorque(hp);  // [N], [N m]
/// BodyKinematics sensor = sim->clumpState(tr.clump);               // sensor pose
/// ```

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/dem/simulation.h"

namespace soilbin_twin::dem {

/// Bulk state of a bed.
struct BedReport {
  int spheres = 0;
  int bodies = 0;                       ///< free spheres + clumps
  double surface_height_m = 0.0;        ///< mean of the column tops (z + r) on a 2 r_max grid
  double bulk_density_kg_per_m3 = 0.0;  ///< total mass / (box area * surface height)
  double core_bulk_density_kg_per_m3 = 0.0;  ///< sphere-centre mass in a core box away from walls and surface
  double coordination_number = 0.0;     ///< 2 * particle contacts / spheres
  double max_speed_mps = 0.0;
  double kinetic_energy_j = 0.0;
  double simulated_time_s = 0.0;
  bool settled = false;
  bool from_cache = false;
};

/// The scene's tool-phase step [s]: time_step_s, or time_step_fraction_of_rayleigh x T_R
/// of the bed's radius_min_m in the particle material.
double sceneTimeStep(const SceneConfig& scene);
/// Spheres each OpenMP thread of a replay's engine gets at least: below that a team's
/// barriers (several per step) cost more than the thread saves, and on a machine busy with
/// other work a descheduled team member stalls every step. Measured 2026-12-25 on the 2-core
/// machine at load 4: a 191-sphere HP replay of 20 786 steps took 0.3 s at 1 thread and 22 s
/// at 2. The deposition keeps the scene's own count (its beds, cached without the thread count
/// in their key, stay the beds every earlier run and test was made on).
constexpr int kMinSpheresPerThread = 1000;
/// OpenMP threads for a run on the scene's bed: dem.threads when set (> 0); else the OpenMP
/// default, at most one per kMinSpheresPerThread spheres of the bed (bedParticleCount), at
/// least one.
int sceneThreads(const SceneConfig& scene);
/// The team size an engine with `config` runs with: its threads, or the OpenMP default.
int resolvedThreads(const SimulationConfig& config);

/// Bodies the bed deposits: particle_count, or fill_height_m x box area x
/// estimated_solid_fraction / mean body volume (at least 1).
int bedParticleCount(const BedConfig& bed);

/// Engine, materials and walls for a scene (no particles yet). The step is time_step_s, or
/// time_step_fraction_of_rayleigh x T_R of the bed's radius_min_m (fixed, so it does not
/// drift when particles are added later); `time_step_factor` multiplies it (deposition may
/// use a larger, still checked, step).
std::unique_ptr<Simulation> makeSimulation(const SceneConfig& scene, double time_step_factor = 1.0);

/// Inserts the bed's particles at random non-overlapping places above the bin floor (seeded) and
/// runs until every particle is slower than settle_max_speed_mps (checked every
/// settle_check_interval_s after the fall time) or settle_max_time_s has passed.
BedReport depositBed(const SceneConfig& scene, Simulation& sim);

/// Measures a bed in the scene's box.
BedReport measureBed(const Simulation& sim, const BedConfig& bed);

/// Loads `<cache_dir>/bed_<key>.ckpt` if it exists and matches the scene's key, else
/// deposits (with deposition_time_step_factor) and writes it. Returns an engine with the
/// configured (not the deposition) time step.
std::unique_ptr<Simulation> loadOrDepositBed(const SceneConfig& scene, const std::string& cache_dir,
                                             BedReport* report = nullptr);
/// Path of the cached bed for a scene.
std::string bedCachePath(const SceneConfig& scene, const std::string& cache_dir);

/// Result of trenchAndPlace().
struct TrenchReport {
  int clump = -1;          ///< clump index of the sensor
  int removed = 0;         ///< spheres and soil clumps taken out of the trench and around the sensor
  int refilled = 0;        ///< particles inserted above the trench
  BedReport after;         ///< the bed after refilling and settling
};

/// The sensor clump template of a scene (union mass replaced by sensor.mass_kg).
ClumpTemplate sensorTemplate(const SceneConfig& scene);

/// Removes particles in the trench (x within trench_length_m around the sensor, full
/// width, from the surface down to depth_m + sensor extent), places the sensor clump with its
/// centre depth_m below the surface, refills the trench with as many particles as were
/// removed less the sensor's share, and settles again.
/// On a long bed (the trench and kTrenchSettleMarginM on each side less than a third of the
/// box length) only that zone settles: the spheres beyond it, at rest in the settled bed, are
/// frozen during the settling (Simulation::setActiveRegion) and woken after it.
/// `confine_settle` forces (true) or forbids (false) that; empty: by the bed's length.
TrenchReport trenchAndPlace(const SceneConfig& scene, Simulation& sim, std::optional<bool> confine_settle = {});
/// Soil settled with the trench on each side of it when the settling is confined [m].
constexpr double kTrenchSettleMarginM = 0.1;
/// Whether trenchAndPlace() confines the settling by default: the trench with
/// kTrenchSettleMarginM on each side is less than a third of the box length.
bool trenchSettlesItsZone(const SceneConfig& scene);

}  // namespace soilbin_twin::dem
