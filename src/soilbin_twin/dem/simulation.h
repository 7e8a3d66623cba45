// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The DEM engine: spheres, clumps (rigid multi-sphere bodies), static planes and rigid
/// triangle-mesh bodies with prescribed motion, the paper's contact law (contact_law.h) and
/// optional contact effects (effects/contact_effect.h).
///
/// Data layout and determinism: particle state is a structure of arrays, spatially sorted
/// by neighbour cell from time to time; contacts come from a Verlet list (half list with a
/// skin, rebuilt when a particle or a tool has moved far enough; contact history moves to
/// the new list by a row merge between spatial sorts, through an id-keyed table at a sort).
/// Each OpenMP thread handles a fixed block of particles (balanced by list entries, a
/// function of the list only) and adds the pair forces of its block into its own
/// accumulator array, which covers only the indices its rows can reach; the arrays are
/// then summed in thread order. No atomics are involved, so results are bitwise identical
/// for the same input and the same thread count (test BedFixture.SameHashForSameThreadCount).
/// Different thread counts sum in a different order and agree only to rounding (relative
/// 1e-16 per step, growing chaotically in a granular bed), like LIGGGHTS with different
/// rank counts.
///
/// Hot loop (the base model with tangential damping and constant-torque or no rolling):
/// touching pairs are compacted into chunks of structure-of-arrays buffers and evaluated
/// four at a time by the SIMD pair kernel (engine/pair_kernel.h; AVX2 when the CPU has it),
/// then added in list order. The kernel instantiates the contact law's own templates
/// (contact_law.h) for four lanes, so results equal the scalar path bit for bit (test
/// dem_pair_kernel_test; the pinned golden hash). Spheres farther than r + skin from every
/// plane and mesh at the last rebuild skip the geometry pass. Other options (normal
/// dashpot, EPSD rolling) use the scalar loop.
///
/// Integration: semi-implicit (symplectic) Euler, v += F/m dt then x += v dt, with forces
/// evaluated from the state at the start of the step. Without effects, a step is one
/// parallel region: each thread integrates the spheres of its rows that no other thread's
/// accumulator covers right after their chunk (later rows read only partners j > i, so
/// nothing reads them again in the step), the rest after a barrier; same results. Clumps:
/// Euler's equations in the principal frame, orientation as a unit quaternion (Hamilton,
/// body w.r.t. world).
///
/// Code: this file's class is the API and simulation.cpp the step sequence; the phases
/// live in engine/ (src/soilbin_twin/dem/README.md lists the files in the order of a step).
///
/// Frames: world z up; gravity from the config. Units SI.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "soilbin_twin/dem/clump_template.h"
#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/effects/contact_effect.h"
#include "soilbin_twin/dem/materials.h"
#include "soilbin_twin/dem/triangle_mesh.h"

namespace soilbin_twin::dem {

/// Engine settings. Defaults follow the paper (20 % of the Rayleigh step).
struct SimulationConfig {
  /// Fixed time step [s]; 0 selects time_step_fraction_of_rayleigh * T_R.
  double time_step_s = 0.0;
  double time_step_fraction_of_rayleigh = 0.2;  ///< (0, 1]
  Eigen::Vector3d gravity_m_per_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  double neighbor_skin_m = 0.002;  ///< Verlet skin [m], > 0
  ContactModelOptions model;
  /// Stiffness check: a step is refused if the stiffest spring (K2 or k_t) of any present
  /// material pair gets fewer steps per oscillation period 2 pi sqrt(m*/k) than this.
  double min_steps_per_contact_period = 10.0;
  /// Blow-up guards: a particle faster than this [m/s] stops the run.
  double max_speed_mps = 50.0;
  /// Blow-up guard: overlap / smaller radius beyond this stops the run, (0, 1): the smaller
  /// sphere's centre stays outside the larger one.
  double max_overlap_fraction = 0.3;
  /// The guard of one material pair instead, (0, 2). A soft pair of the hysteretic spring
  /// (K1 = 5 R* min(Y1, Y2)) under load overlaps F / K1, which can exceed the smaller radius:
  /// the paper's soil against its sensor (Y 5.35e5 Pa against 1e7) indents the sensor's
  /// larger element spheres by more than a soil radius where the HP's pile presses on it, and
  /// EDEM has no such guard. Above 1 the smaller sphere's centre lies inside the larger one;
  /// the force still points out of it along the centre line.
  struct PairOverlapLimit {
    std::string material_a, material_b;
    double max_overlap_fraction = 0.0;
  };
  std::vector<PairOverlapLimit> pair_max_overlap_fraction;
  /// Newly added spheres may not overlap others by more than this [m].
  double initial_overlap_tolerance_m = 1e-9;
  int threads = 0;                 ///< OpenMP threads; 0 = OpenMP default
  int spatial_sort_interval = 16;  ///< neighbour-list rebuilds between spatial sorts; 0 = never
  /// The particle pairs through the SIMD pair kernel where the contact model allows it
  /// (DampingMode::kTangential, any rolling model and cohesion area); false: the scalar pair
  /// loop instead, over the same row blocks of the threads, so with the same results to the
  /// bit (for tests and benchmarks).
  bool simd_pair_kernel = true;
  std::vector<std::string> validate() const;
};

/// Prescribed state of a rigid mesh body: pose of the body frame in the world and its
/// velocities (world frame; angular velocity about the body origin).
struct BodyKinematics {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           ///< [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           ///< [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();   ///< [rad/s]
};

/// Thrown when the run becomes unphysical; says which particle, where, when and why.
class BlowUpError : public std::runtime_error {
 public:
  BlowUpError(const std::string& what, int particle_id, Eigen::Vector3d position,
              Eigen::Vector3d velocity, double time_s, int64_t step, std::string reason)
      : std::runtime_error(what), particle_id(particle_id), position(position),
        velocity(velocity), time_s(time_s), step(step), reason(std::move(reason)) {}
  int particle_id;
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  double time_s;
  int64_t step;
  std::string reason;
};

/// Counters of the last steps, for benchmarks and diagnostics.
struct SimulationStats {
  int64_t neighbor_rebuilds = 0;
  int64_t list_entries = 0;        ///< half-list candidate pairs
  int64_t touching_pairs = 0;      ///< particle-particle contacts (last step)
  int64_t geometry_contacts = 0;   ///< particle-wall/mesh contacts (last step)
  /// Spheres integrated (not frozen by the active region), clump elements included, at
  /// the last rebuild; every sphere without an active region.
  int64_t active_spheres = 0;
  int64_t spheres_woken = 0;     ///< frozen spheres woken by the active region (total)
  int64_t spheres_refrozen = 0;  ///< active spheres frozen again behind it (total)
};

/// The active region (issue 14): a box that travels with a tool so that a long bed runs
/// in bounded time. Spheres outside it are frozen: fixed obstacles, not integrated
/// (velocity and spin held at zero), without wall or mesh contacts; pairs of two frozen
/// spheres are left out of the neighbour list (no force, their contact history kept by
/// particle id and restored when one of them wakes). A pair of an active and a frozen
/// sphere is evaluated as usual and moves the active one only. Clumps (the sensor) are
/// always active. The region is evaluated at each neighbour-list rebuild, that is at
/// least every neighbor_skin_m of tool travel:
/// - a frozen sphere wakes when its centre is inside the box grown by wake_margin_m;
/// - an active sphere whose centre is outside the grown box is frozen again only if its
///   speed and its surface speed r |w| are both below refreeze_below_speed_mps (0: never
///   frozen again). Enabling the region (setActiveRegion) freezes every sphere outside the
///   grown box at the next rebuild whatever its speed: enable it on a settled bed;
/// - with wake_neighbor_speed_mps > 0, a sphere outside the grown box also wakes (or stays
///   active) when it touched, in the last list, an active sphere moving faster than that.
/// The box is axis-aligned in the world; with follow_mesh >= 0 its corners are relative
/// to that mesh body's origin (translation only), else world coordinates.
struct ActiveRegion {
  bool enabled = false;
  int follow_mesh = -1;  ///< mesh index the box follows, or -1: fixed in the world
  Eigen::Vector3d box_min_m = Eigen::Vector3d::Zero();  ///< lower corner [m]
  Eigen::Vector3d box_max_m = Eigen::Vector3d::Zero();  ///< upper corner [m], > box_min_m
  /// Added to the box on every side for waking and re-freezing [m], >= 0: the region is
  /// updated only at rebuilds, so the margin covers the tool's travel in between.
  double wake_margin_m = 0.01;
  double refreeze_below_speed_mps = 0.0;  ///< >= 0; 0: spheres once woken stay active
  /// >= 0; 0: off. A sphere outside the box is woken (or kept active) while it touches an
  /// active sphere faster than this: the moving zone that the tool drives grows beyond the
  /// box by one sphere per rebuild instead of meeting frozen soil as a rigid wall.
  double wake_neighbor_speed_mps = 0.0;
  /// Errors naming the bad value and the allowed range; empty if valid (or disabled).
  std::vector<std::string> validate(int mesh_count) const;
};

/// The DEM engine (see the file comment).
class Simulation {
 public:
  /// Throws std::invalid_argument if the config or the materials are invalid.
  Simulation(MaterialTable materials, SimulationConfig config,
             std::vector<std::unique_ptr<ContactEffect>> effects = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // ---- building the scene -------------------------------------------------------------
  /// Adds a free sphere; returns its stable particle id. Throws on bad radius/material.
  int addSphere(const Eigen::Vector3d& position, double radius_m, int material,
                const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
                const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());
  /// Adds a clump whose principal frame is at `T_world_clump`; returns the clump index.
  int addClump(const ClumpTemplate& clump, int material, const Eigen::Isometry3d& T_world_clump,
               const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
               const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());
  /// Adds a static infinite plane through `point` with unit normal pointing into the
  /// particle side; returns its index.
  int addPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, int material);
  /// The five walls of an open box [lo, hi] (bottom and four sides, no lid).
  void addOpenBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int material);
  /// Adds a rigid mesh body (vertices in its body frame); returns the mesh index.
  int addMesh(const TriangleMesh& mesh, int material, const BodyKinematics& initial = {});
  /// Sets a mesh body's pose and velocities now (prescribed motion).
  void setMeshKinematics(int mesh, const BodyKinematics& k);
  /// Motion callback, evaluated at the start of every step with the current time [s].
  void setMeshMotion(int mesh, std::function<BodyKinematics(double time_s)> motion);
  /// Removes free spheres for which `remove(position, radius)` is true; returns how many.
  int removeSpheres(const std::function<bool(const Eigen::Vector3d&, double)>& remove);
  /// Removes a clump and its element spheres.
  void removeClump(int clump);
  /// Removes every clump c with remove[c] != 0 (one flag per clump) and their element spheres
  /// in one pass; the others keep their order (a kept clump's index falls by the number of
  /// removed ones before it). Returns how many were removed.
  int removeClumps(const std::vector<char>& remove);
  /// Sets (or, with enabled = false, removes: every sphere wakes at the next step) the
  /// active region; throws std::invalid_argument naming the bad setting and its range.
  void setActiveRegion(const ActiveRegion& region);
  const ActiveRegion& activeRegion() const;

  // ---- running ------------------------------------------------------------------------
  /// Advances `n` steps. Throws UnstableTimeStepError (time_step.h) before the first step
  /// if the step is unstable, BlowUpError if the state becomes unphysical.
  void step(int64_t n = 1);
  /// The time step [s] (validated; computed from the Rayleigh step if not fixed).
  double timeStep();
  /// Rayleigh step T_R [s] of the smallest sphere of each material present (minimum).
  double rayleighStep() const;
  double time() const;
  int64_t stepCount() const;

  // ---- reading back -------------------------------------------------------------------
  /// Number of spheres, clump elements included. Arrays below are in storage order.
  int sphereCount() const;
  const std::vector<Eigen::Vector3d>& positions() const;
  const std::vector<Eigen::Vector3d>& velocities() const;
  const std::vector<Eigen::Vector3d>& angularVelocities() const;
  const std::vector<double>& radii() const;
  const std::vector<int32_t>& ids() const;
  const std::vector<int32_t>& sphereMaterials() const;
  /// Clump index of each sphere, -1 for free spheres.
  const std::vector<int32_t>& sphereClump() const;
  /// Storage index of a stable particle id, -1 if removed.
  int indexOfId(int id) const;
  /// Whether the sphere at storage index i is frozen by the active region (as of the last rebuild).
  bool isFrozen(int index) const;
  int clumpCount() const;
  /// Pose and velocities of a clump's principal frame.
  BodyKinematics clumpState(int clump) const;
  double clumpMass(int clump) const;
  int meshCount() const;
  const BodyKinematics& meshKinematics(int mesh) const;
  /// Total contact force on a mesh body during the last step [N] (world frame).
  Eigen::Vector3d meshForce(int mesh) const;
  /// Torque on a mesh body about its body origin during the last step [N m] (world).
  Eigen::Vector3d meshTorque(int mesh) const;
  double kineticEnergy() const;  ///< translational + rotational [J]
  double maxSpeed() const;       ///< [m/s]
  /// Touching contacts per sphere: 2 * particle pairs / spheres (clump-internal excluded).
  double coordinationNumber() const;
  const SimulationStats& stats() const;
  const MaterialTable& materials() const;
  const SimulationConfig& config() const;
  /// Memory held per sphere [bytes], all per-sphere and per-contact arrays included.
  double bytesPerSphere() const;
  /// bytesPerSphere() by kind [bytes per sphere]; the parts sum to it.
  struct MemoryAccount {
    double sphere_arrays = 0.0;       ///< state, constants, ids, slots of each sphere; clump elements' totals
    double thread_accumulators = 0.0;  ///< one force/torque accumulator per sphere and thread
    double pair_history = 0.0;        ///< tangential history and touched flag of each list entry
    double geometry_history = 0.0;    ///< geometry pool: contact keys, history and forces of the spheres near a wall or mesh
    double neighbour_list = 0.0;      ///< list entries, row starts, per-entry constants, mesh candidates
    double other = 0.0;               ///< kernel chunks, effect buffers and index
    double total() const {
      return sphere_arrays + thread_accumulators + pair_history + geometry_history + neighbour_list + other;
    }
  };
  MemoryAccount memoryAccount() const;
  /// FNV-1a hash of positions, velocities, spins and clump states in id order, and time.
  uint64_t stateHash() const;

  // ---- checkpoints --------------------------------------------------------------------
  /// Writes spheres, clumps, planes, contact history and the neighbour list (versioned
  /// binary file) tagged with `config_key`. Throws if meshes are present (tools are added
  /// after loading), spheres are frozen by an active region (disable it and step once) or
  /// the file cannot be written.
  void saveCheckpoint(const std::string& path, uint64_t config_key) const;
  /// Replaces the state by a checkpoint; throws std::runtime_error if the file is missing,
  /// of another version, or tagged with another key. The engine must be empty.
  void loadCheckpoint(const std::string& path, uint64_t config_key);
  static constexpr uint32_t kCheckpointVersion = 2;  // 2: 12 geometry slots per sphere

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soilbin_twin::dem
