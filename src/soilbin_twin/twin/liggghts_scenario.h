// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A twin scenario and a measured horizontal pass as a LIGGGHTS job (liggghts_deck.h): the
/// scenario's scene, its tool meshes at the twin's start (tool_start_box_x_m, the box's y
/// centre, the pass's depth or tool_depth_override_m below the settled surface), moved by the
/// measured cart positions over the part of the pass the box replays (passCrossing()); its
/// job folder written with the inputs it came from, and brought back from there, run here or on a
/// cluster, as a run record.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/twin/liggghts_deck.h"
#include "soilbin_twin/twin/liggghts_run.h"
#include "soilbin_twin/twin/twin_config.h"

namespace soilbin_twin::twin {

/// Throws LiggghtsRefusal for what the deck cannot replay (tool: vp, the buried sensor) and
/// std::runtime_error when the pass does not cross the box. The job's name is the scenario
/// file's stem; its batch script runs at 1 rank with the default time limit. With `bed`,
/// LIGGGHTS starts from it (LiggghtsJob::bed) instead of depositing its own.
LiggghtsJob liggghtsJobForPass(const TwinConfig& config, const core::PassRecord& measured,
                               const std::optional<LiggghtsBed>& bed = std::nullopt);

/// Our bed of the scenario's scene (of `seed`, or of the scene's own), loaded from the bed cache
/// or deposited there, as the replay loads it, for LiggghtsJob::bed: both engines then start
/// from the same particles. Throws LiggghtsRefusal when it holds clumps (paper_clump soil),
/// which the deck does not map. The buried sensor is placed later, by the replay.
LiggghtsBed liggghtsBedOf(const TwinConfig& config, std::optional<unsigned> seed = std::nullopt);

/// The job folder of the scenario and pass in `dir`: the deck of liggghtsJobForPass() with
/// job.slurm for `ranks` MPI ranks and `wall_time_s` (0: the default), README.txt, and
/// LiggghtsJobInputs::kFile. Returns the deck.
/// With `bed`, the deck starts from it, and job_inputs.yaml lists it as the input "bed".
LiggghtsDeck writeLiggghtsScenarioJob(const TwinConfig& config, const core::PassRecord& measured, const std::string& dir,
                                      int ranks = 1, int64_t wall_time_s = 0,
                                      const std::optional<LiggghtsBed>& bed = std::nullopt);

/// A job folder that was written for other inputs, or whose deck was changed since.
class LiggghtsJobMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A finished job folder as a run record.
struct LiggghtsCollected {
  core::TruthRun record;           ///< liggghtsRunRecord() of its force rows
  std::vector<LiggghtsForceRow> rows;
  std::string force_table_path;    ///< force_tool.csv, written into the folder (liggghtsForceCsv())
  std::string log_path;            ///< LIGGGHTS' log there
};

/// Brings the finished job folder `dir` of the scenario and pass back, wherever it ran (the
/// local run's one way from outputs to the run record). Checks first, writes nothing until all
/// pass: throws LiggghtsJobMismatch naming the file when the folder's LiggghtsJobInputs differ
/// from these inputs (each difference listed) or its deck or meshes differ from the ones these
/// inputs give, and LiggghtsRunError (readFinishedLiggghtsRun) when an output is missing or
/// incomplete. Then writes force_tool.csv there; nothing else in the folder is touched.
/// `bed` as the folder was written with (a folder written with our bed is collected with it).
LiggghtsCollected collectLiggghtsJob(const TwinConfig& config, const core::PassRecord& measured, const std::string& dir,
                                     const std::optional<LiggghtsBed>& bed = std::nullopt);

/// The force rows of that job's run as a run record in the truth-run format, as
/// TwinReplay::record() writes one (without the sensor): x_m the cart's bin x (the entry x plus
/// the reference point's travel), the measured meshes' force against +x (-Fx) as
/// hp_cone_force_n or sweep_force_n, a row at rest at x = 0, source "liggghts_twin".
core::TruthRun liggghtsRunRecord(const TwinConfig& config, const core::PassRecord& measured, const LiggghtsDeck& deck,
                                 const std::vector<LiggghtsForceRow>& rows);

}  // namespace soilbin_twin::twin
