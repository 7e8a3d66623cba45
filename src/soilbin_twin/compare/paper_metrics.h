// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <vector>

#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/curve_math.h"
#include "soilbin_twin/compare/metric.h"
#include "soilbin_twin/compare/pass_signals.h"

namespace soilbin_twin::compare {

/// The four metrics of the paper (Table 4) plus magnitude-aware curve errors. A metric is
/// empty (std::nullopt) when either side lacks that signal.
struct PaperMetrics {
  /// 100·|s − m|/m of the steady-window mean horizontal CPR [%] (paper §3, Fig. 14).
  std::optional<double> horizontal_cpr_rel_error_pct;
  /// 100·|s − m|/m of the steady-window mean sweep draught force [%] (paper §3).
  std::optional<double> sweep_force_rel_error_pct;
  /// 100·(1 − r) of the mean CPR–depth curves on the common depth grid [%] (paper §2.9).
  std::optional<double> vertical_cpr_correlation_error_pct;
  /// Mean nearest-point distance of the simulated sensor path to the measured one over the
  /// measured path length [%] (paper §2.7), the simulated path shifted to start where the
  /// measured one starts.
  std::optional<double> trajectory_mean_deviation_pct;
  /// Beside it, not in Table 4: the same distance from the measured path to the simulated one
  /// (the paper's metric reads near 0 for a simulated path much shorter than the measured one)
  /// and the end-point displacement error, both over the measured path length [%].
  std::optional<double> trajectory_reverse_deviation_pct, trajectory_end_error_pct;
  /// Max and average of the metrics present [%] (Table 4 rows 5 and 6; the average per
  /// CompareConfig::table4_average).
  double max_deviation_pct = 0.0;
  double average_deviation_pct = 0.0;
  /// Relative L2 errors 100·‖s − m‖/‖m‖ on the common grids [%]: horizontal CPR and sweep
  /// over [pass.start, pass.end], vertical CPR over the depth grid. They see the bias that
  /// r hides (s = 2m has r = 1).
  std::optional<double> horizontal_cpr_l2_pct, sweep_force_l2_pct, vertical_cpr_l2_pct;

  /// The same figures as a flat list (names: horizontal_cpr_rel_error,
  /// sweep_force_rel_error, vertical_cpr_correlation_error, trajectory_mean_deviation,
  /// max_deviation, average_deviation, horizontal_cpr_l2, sweep_force_l2, vertical_cpr_l2,
  /// trajectory_reverse_deviation, trajectory_end_error).
  std::vector<Metric> metrics;
};

/// Table 4 rows 5 and 6 from the metric values [%]. `mode` "mean_of_metrics": average of
/// the values; "paper_rows": average of the values and their maximum (the paper's
/// arithmetic, e.g. (7.2 + 94.6 + 7.7 + 5.2 + 94.6)/5 = 41.9). Throws on an empty list.
std::pair<double, double> table4MaxAndAverage(const std::vector<double>& values_pct,
                                              const std::string& mode);

/// Mean CPR–depth curve of all pushes on `grid` [Pa] (a push that does not cover a depth
/// does not count there; throws if some grid depth is covered by no push).
std::vector<double> meanVpCurve(const std::vector<PassSignals::VpCurve>& pushes,
                                const std::vector<double>& grid, const char* what);

/// Compute every paper metric of `simulated` against `measured`.
PaperMetrics computePaperMetrics(const PassSignals& measured, const PassSignals& simulated,
                                 const CompareConfig& config);

}  // namespace soilbin_twin::compare
