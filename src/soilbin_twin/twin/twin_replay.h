// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/dem/simulation.h"
#include "soilbin_twin/twin/twin_config.h"

namespace soilbin_twin::twin {

/// Where a replay stands (for the progress line and the node).
struct TwinProgress {
  double simulated_s = 0.0;        ///< simulated time since the tool entered the box [s]
  double total_s = 0.0;            ///< simulated time the replay needs [s]
  double fraction = 0.0;           ///< simulated_s / total_s
  double real_time_factor = 0.0;   ///< simulated seconds per wall second
  double eta_s = 0.0;              ///< wall seconds left at the current rate
  double cart_bin_x_m = 0.0;       ///< measured cart position being replayed [m]
  int64_t active_spheres = 0;      ///< spheres integrated at the last neighbour rebuild
  int64_t spheres = 0;             ///< spheres in the bed (with the active region, the rest are frozen)
  double prepare_wall_s = 0.0;     ///< wall time of prepare(): bed deposited or read, sensor, tool [s]
  double replay_wall_s = 0.0;      ///< wall time since prepare() [s]
  int64_t steps = 0;               ///< DEM steps since prepare()
  double sphere_steps = 0.0;       ///< sum over those steps of the spheres in the simulation
  double active_sphere_steps = 0.0;  ///< ... of the spheres integrated (active)
};
/// The progress line: "simulated 0.120 / 0.800 s ( 15.0 %)  cart x ... ETA 40 s  active 812 / 2400 spheres".
std::string describe(const TwinProgress& p);

/// What a model version changes in a scenario's scene: extra contact effects (switched on
/// after the bed is deposited, so every model version replays on the same bed: common
/// random numbers) and, optionally, another bed seed (a replicate bed). The bed itself is
/// always deposited by the base model of the scene (its `dem.effects` excluded); the
/// scene's own effects and these are all active from the trench-and-place step on.
struct TwinModel {
  std::vector<dem::EffectSpec> effects;
  /// Changes of base parameters (base_parameters.h), added to the scene's values: the
  /// diagnosis' base candidate. They act in the replay: the bed is deposited, trenched and
  /// cached with the scene's own materials, as the effects are (the paper deposited once per
  /// particle shape and density and changed the friction and energy density for the passes).
  std::map<std::string, double> base_changes;
  std::optional<uint64_t> bed_seed;
  std::optional<int> threads;  ///< OpenMP threads of the replay (default: the scene's)
};

/// Replays a measured pass in DEM: the tool follows the measured cart position profile
/// (not a nominal speed) through the settled bed of the scenario's scene; the result is a
/// run record in the truth-run format (core::TruthRun), so that a twin run can itself be
/// played as a measurement by the virtual bin.
///
/// Use: `TwinReplay r(config, pass); r.prepare(); while (r.advance()) {...}; r.record();`
class TwinReplay {
 public:
  /// Checks that the pass has what the scenario needs (START/END events, cart samples,
  /// the scenario's tool) and that it crosses the box; throws std::runtime_error naming
  /// what is missing.
  /// A vp scenario needs VP points (cart samples with vp_point >= 0) inside the box.
  TwinReplay(TwinConfig config, core::PassRecord measured, dem::SceneConfig scene, TwinModel model = {});

  /// Deposits or loads the cached bed, places the sensor, the tool meshes (clearing the
  /// particles they overlap) and their prescribed motion. Throws when the tool does not
  /// fit the bed (depth, width) or the time step is unstable.
  void prepare();
  /// Advances one output period and records a row; false when the replay is complete.
  bool advance();
  TwinProgress progress() const;

  /// The run record so far (bin frame), with metadata: bulk density, coordination number,
  /// particle count, time step, DEM box placement.
  core::TruthRun record() const;
  const dem::BedReport& bed() const { return bed_; }
  const dem::Simulation& simulation() const { return *sim_; }
  /// Box → bin frame (translation only).
  Eigen::Vector3d toBin(const Eigen::Vector3d& box) const { return box + box_to_bin_; }
  /// Tool mesh indices in the simulation and their STL files.
  const std::vector<int>& toolMeshes() const { return tool_meshes_; }
  int sensorClump() const { return sensor_clump_; }

 private:
  double cartXAt(double pass_time_s) const;
  void findVpPoints();
  void prepareVpMotion(double surface_m);
  bool advanceVp();
  /// Sets the scenario's active region on the first tool mesh; throws naming the mesh, its
  /// extent and the key when the region does not hold the tool, or the bed when the region
  /// covers all of it.
  void applyActiveRegion();
  void sampleActiveSpheres(int64_t steps);

  /// One VP push of the twin: where, how deep, when (simulation time), what it measured.
  struct VpPush {
    double bin_x_m = 0.0, box_x_m = 0.0, max_depth_m = 0.0;
    double t_top_s = 0.0, t_bottom_s = 0.0, t_out_s = 0.0;  // push start, bottom, retracted
    std::vector<double> depth_m, force_n;                   // force on the simulated cone [N]
  };

  TwinConfig config_;
  TwinModel model_;
  std::vector<VpPush> vp_;
  double sim_t_end_ = 0.0;  // vp: simulation time at which the last push is retracted
  core::PassRecord measured_;
  dem::SceneConfig scene_;
  /// The scene's materials with the model's base changes (unset: none); the bed is the scene's.
  std::optional<dem::MaterialTable> replay_materials_;
  std::unique_ptr<dem::Simulation> sim_;
  dem::BedReport bed_;
  std::vector<int> tool_meshes_;
  int measured_mesh_count_ = 0;
  int sensor_clump_ = -1;
  Eigen::Vector3d box_to_bin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool_start_box_ = Eigen::Vector3d::Zero();
  double tool_depth_m_ = 0.25;
  double t_enter_ = 0.0, t_leave_ = 0.0;  // pass times [s] between which the tool is in the box
  double sim_t0_ = 0.0;                   // simulation time at t_enter_
  double x_enter_ = 0.0;                  // cart bin x at t_enter_
  double wall_start_s_ = 0.0;
  struct Row {
    double cart_x_m, force_n;
    Eigen::Vector3d sensor_p;
    Eigen::Quaterniond sensor_q;
  };
  std::vector<Row> rows_;
  double prepare_wall_s_ = 0.0;
  int64_t steps_ = 0;               // steps since prepare()
  double sphere_steps_ = 0.0, active_sphere_steps_ = 0.0;
};

/// The part of a horizontal pass that the scenario's DEM box replays: the pass times at which
/// the tool tip reaches the box at tool_start_box_x_m and the usable part's end
/// (tool_end_margin_m before the far wall), and the cart x at entry. Throws
/// std::runtime_error when the pass does not cross the box for at least 10 output periods.
struct PassCrossing {
  double t_enter_s = 0.0, t_leave_s = 0.0;  ///< pass times [s]
  double x_enter_m = 0.0;                   ///< cart bin x at t_enter_s [m]
};
PassCrossing passCrossing(const TwinConfig& config, const dem::SceneConfig& scene, const core::PassRecord& measured);

/// A replay that stopped at the DEM's blow-up guard, with the run record up to that step
/// (metadata blow_up_time_s, blow_up_step), so that what was simulated is not lost.
class ReplayBlowUp : public dem::BlowUpError {
 public:
  ReplayBlowUp(const dem::BlowUpError& e, core::TruthRun partial_record)
      : dem::BlowUpError(e), partial(std::move(partial_record)) {}
  core::TruthRun partial;
};

/// Whole replay from the command line or a test: progress printed through `progress`
/// (may be empty) every `progress_period_s` of wall time. A blow-up throws ReplayBlowUp.
core::TruthRun replayPass(const TwinConfig& config, const core::PassRecord& measured,
                          const std::function<void(const TwinProgress&)>& progress = {},
                          double progress_period_s = 5.0, const TwinModel& model = {});

}  // namespace soilbin_twin::twin
