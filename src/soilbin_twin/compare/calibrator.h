// SPDX-License-Identifier: MIT
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace soilbin_twin::compare {

/// Settings of the derivative-free calibration (NLopt, Johnson, "The NLopt nonlinear-
/// optimization package", Debian libnlopt-cxx-dev).
struct CalibratorConfig {
  /// NLopt local derivative-free algorithm: LN_BOBYQA (Powell 2009, quadratic models),
  /// LN_NELDERMEAD, LN_SBPLX (Rowan's subplex) or LN_COBYLA (Powell 1994).
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 40;      ///< total evaluations, replayed ones included
  double xtol_rel = 1e-3;        ///< stop when a step changes x by less than this (relative)
  double ftol_abs = 0.0;         ///< stop when the objective changes by less (0 = off)
  double initial_step_fraction = 0.2;  ///< first step as a fraction of each bound range
  /// A failed evaluation (std::nullopt, non-finite, or an exception) scores
  /// failure_penalty_factor × the worst finite value seen so far (failure_penalty before
  /// any finite value), so the optimiser turns away and continues.
  double failure_penalty_factor = 2.0;
  double failure_penalty = 1.0e+6;
  unsigned seed = 20240607;      ///< nlopt::srand, for algorithms that draw random numbers
  std::vector<std::string> validate() const;
};

/// One calibrated parameter with its bounds, in its own unit.
struct CalibrationParameter {
  std::string name;
  double lower = 0.0, upper = 1.0, initial = 0.5;
};

/// One objective evaluation.
struct CalibrationEvaluation {
  std::vector<double> x;
  std::optional<double> value;  ///< empty: failed or blown up
  std::string failure;          ///< why it failed ("" when it did not)
  bool replayed = false;        ///< taken from the resume log, objective not called
};

struct CalibrationResult {
  std::vector<double> best_x;
  double best_value = 0.0;
  bool found = false;          ///< at least one finite evaluation
  int objective_calls = 0;     ///< real calls (DEM evaluations) in this run
  int replayed = 0;            ///< evaluations answered from the log
  int failed = 0;              ///< failed evaluations (replayed ones included)
  std::vector<CalibrationEvaluation> history;
  std::string stop_reason;
};

/// Derivative-free minimisation of a user objective within bounds, robust to failed runs
/// and resumable. The optimiser works on the bounds scaled to [0, 1]; NLopt's BOBYQA moves
/// a start closer to a bound than the initial step inwards, so the first point evaluated
/// may differ slightly from `initial`.
///
/// Resume: with a log path, every evaluation is written to a YAML log (format
/// `soilbin_calibration_log`, version 1: parameters, then evaluations {x, value} or
/// {x, failed: reason}) after it completes. A new run with the same log first loads it; the
/// local NLopt algorithms are deterministic, so the optimiser asks for the same points
/// again and each point found in the log (same x to 1e-12 relative) is answered from it
/// without calling the objective. An interrupted calibration thus continues where it
/// stopped and a finished one can be extended by raising max_evaluations.
class Calibrator {
 public:
  /// Objective to minimise; std::nullopt means the evaluation failed (e.g. the DEM blew up).
  using Objective = std::function<std::optional<double>(const std::vector<double>&)>;

  /// Throws std::invalid_argument on an invalid config, no parameters, or bounds where
  /// !(lower < upper) or the initial value lies outside them.
  Calibrator(std::vector<CalibrationParameter> parameters, CalibratorConfig config);

  /// Evaluations are logged to (and resumed from) `path`; "" turns logging off.
  void setLogPath(const std::string& path) { log_path_ = path; }

  CalibrationResult run(const Objective& objective);

  /// Load a calibration log (throws core::ConfigError on a bad file or parameter names that
  /// differ from this calibrator's).
  std::vector<CalibrationEvaluation> loadLog(const std::string& path) const;

 private:
  void saveLog(const std::vector<CalibrationEvaluation>& evals) const;
  std::vector<CalibrationParameter> params_;
  CalibratorConfig config_;
  std::string log_path_;
};

}  // namespace soilbin_twin::compare
