// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Runs a LIGGGHTS job folder (liggghts_deck.h) as a separate process — `liggghts`, or
/// `mpirun -np N liggghts` — and reads back its tool force. LIGGGHTS is GPL: it is run,
/// never linked.

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

namespace soilbin_twin::twin {

/// A run that failed: the message names the job folder and LIGGGHTS' own ERROR line.
class LiggghtsRunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Full path of `program` on PATH, empty if it is not there.
std::string findOnPath(const std::string& program);

struct LiggghtsRunResult {
  double wall_s = 0.0;        ///< wall time of the run [s]
  std::string log_path;       ///< LIGGGHTS' log (job folder/log.liggghts)
  std::string screen_path;    ///< its screen output (job folder/screen.txt)
};

/// Runs `in.scene` in `job_dir` with `ranks` MPI ranks (1: no mpirun). Throws
/// LiggghtsRunError when liggghts (or mpirun) is missing, when the run fails (the ERROR line
/// of the log or screen output is quoted) or when it leaves no force file.
LiggghtsRunResult runLiggghts(const std::string& job_dir, int ranks = 1);

/// One row of the force file (fix ave/time of the deck): the mean over the row's samples.
struct LiggghtsForceRow {
  int64_t step = 0;
  double t_s = 0.0;                                   ///< since the tool phase started [s]
  double x_ref_m = 0.0;                               ///< x of the tool's reference point [m]
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();  ///< particles on the measured meshes [N]
};

/// Reads the deck's force file. Throws LiggghtsRunError naming the file and the line.
std::vector<LiggghtsForceRow> readLiggghtsForce(const std::string& path);

/// The force rows of a finished run in `job_dir` (run here or elsewhere and copied back):
/// throws LiggghtsRunError naming the job folder and the missing or incomplete file, with
/// the last line of LIGGGHTS' log, when the force file or the log is missing, LIGGGHTS
/// reported an ERROR, the log lacks the deck's last line (LiggghtsDeck::kDoneLine) or the
/// force file has other than `expected_rows` rows (LiggghtsDeck::forceRows()).
std::vector<LiggghtsForceRow> readFinishedLiggghtsRun(const std::string& job_dir, int64_t expected_rows);

/// The settled bed's surface the deck measured (its "soilbin surface_m" log line) [m]; empty
/// when the log of `job_dir` has no such line.
std::optional<double> liggghtsSettledSurface(const std::string& job_dir);

/// The rows as CSV: `t_s,x_ref_m,fx_n,fy_n,fz_n`.
std::string liggghtsForceCsv(const std::vector<LiggghtsForceRow>& rows);

}  // namespace soilbin_twin::twin
