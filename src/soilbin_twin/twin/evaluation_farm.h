// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A diagnosis spread over several processes (issue 16 item 4): every process runs the same
/// deterministic loop (compare/diagnosis_loop.h); each twin evaluation is computed by one of
/// them, its owner, and stored in the run directory's evaluation folder (EvaluationCache),
/// where the others read it. No process waits for a result it could compute itself: the loop
/// announces the screening's independent evaluations and the calibrations that run side by
/// side (compare::LoopSchedule), and the farm shares them out before they are asked for.
///
/// The processes are the children of `soilbin diagnose --processes N` on one machine, or the
/// ranks of an MPI launcher on a cluster (`mpirun -np N soilbin diagnose ...`, srun); the run
/// directory must then be on a file system every node sees. They talk through files only, so
/// nothing links MPI. Since the DEM is deterministic, every evaluation is bitwise the one a
/// serial run makes, and so are the loop's results.
///
/// Files in `<run dir>/farm/` (each written under a temporary name and renamed):
///   failed/<entry>.yaml   an evaluation that threw: its key, rank and message; the others
///                         rethrow that message, as the serial loop would have seen it
///   rank_<r>.done.yaml    rank r finished its loop (with its tally)
///   rank_<r>.failed.yaml  rank r stopped with an error; the others stop too, naming it
///   rank_<r>/             rank r's own loop outputs (r > 0); rank 0's are the run directory's
///   rank_<r>.log          rank r's progress lines (r > 0)
/// Each file carries the farm's run id, so files of an earlier run in the same directory are
/// never taken for this one's.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/twin/evaluation_cache.h"

namespace soilbin_twin::twin {

/// Which process of a farm this is.
struct FarmMember {
  int rank = 0;
  int size = 1;
  /// The same in every process of one farm run and another in the next: the launcher's job id.
  std::string run_id;
  /// Where rank and size came from ("SOILBIN_FARM_RANK/SIZE", "OMPI_COMM_WORLD_RANK/SIZE", ...).
  std::string source;

  /// From the environment, first match: SOILBIN_FARM_RANK, SOILBIN_FARM_SIZE, SOILBIN_FARM_RUN
  /// (set by --processes for its children, or by hand); Open MPI's OMPI_COMM_WORLD_RANK/SIZE with
  /// PMIX_NAMESPACE or OMPI_MCA_ess_base_jobid; PMI_RANK/PMI_SIZE (MPICH, Intel MPI); Slurm's
  /// SLURM_PROCID/SLURM_NTASKS with SLURM_JOB_ID.SLURM_STEP_ID. SOILBIN_FARM_RUN, when set,
  /// is the run id of any of them. None: rank 0 of 1. Throws std::runtime_error naming the
  /// variable and its value when a rank or size is not an integer, the rank is outside
  /// 0 .. size-1, or a farm of several has no run id.
  static FarmMember fromEnvironment();
  bool farmed() const { return size > 1; }
};

/// The farm seen from one member. Copies share their state.
class EvaluationFarm {
 public:
  /// `dem` computes an evaluation (the DEM twin); `cache` is the evaluation folder all members
  /// share; `farm_dir` the folder of the files above. `check_peers` (optional) is called while
  /// waiting and throws when a member has died (the parent of --processes watches its children).
  EvaluationFarm(FarmMember me, EvaluationCache cache, compare::TwinRunner dem, std::string farm_dir,
                 std::function<void()> check_peers = {});

  /// The twin the loop runs on: an evaluation found in the folder is read; one this member owns
  /// is computed and stored (or its failure recorded); another member's is waited for. When
  /// its owner has finished without it (it resumed from a calibration log), it is computed here.
  compare::TwinRunner runner() const;
  /// Shares the announced phases out (round robin in the loop's order) and computes this
  /// member's part of the screening at once.
  compare::LoopSchedule schedule() const;

  /// Marks this member finished, or failed with `why` (the others stop waiting and name it).
  void finished() const;
  void failed(const std::string& why) const;
  /// Rank 0: waits until every other member has finished; throws naming one that failed.
  void waitForOthers() const;

  struct Tally {
    int computed = 0;     ///< evaluations computed here
    int read = 0;         ///< read from the folder (another member's, or an earlier run's)
    double waited_s = 0;  ///< time spent waiting for other members' evaluations
  };
  Tally tally() const;
  const FarmMember& member() const;
  /// One line per member that finished, from its done file: what it computed, read and waited.
  std::vector<std::string> report() const;

  /// The folder of rank r's own loop outputs: `run_dir` for rank 0, `run_dir`/farm/rank_<r> else.
  static std::string memberRunDir(const std::string& run_dir, int rank);
  /// Rank r's progress log (r > 0): `run_dir`/farm/rank_<r>.log.
  static std::string memberLogFile(const std::string& run_dir, int rank);

 private:
  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace soilbin_twin::twin
