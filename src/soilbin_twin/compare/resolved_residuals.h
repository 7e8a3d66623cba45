// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/metric.h"
#include "soilbin_twin/compare/pass_signals.h"

namespace soilbin_twin::compare {

/// Fixed layout of the resolved residual vector; it depends only on the CompareConfig, so
/// a measurement, the baseline twin, every replicate and every fingerprint run share it.
/// Components in this order (B = pass.binCount(), D = number of depth bands):
///
/// | group       | names                                      | value (dimensionless)                        |
/// |-------------|--------------------------------------------|----------------------------------------------|
/// | hp_cpr      | hp_cpr/ramp, /steady, /end_wall, /bin_00..B-1 | (mean_s − mean_m) / |measured steady mean CPR| |
/// | sweep       | sweep/ramp, /steady, /end_wall, /bin_00..B-1  | (mean_s − mean_m) / |measured steady mean force| |
/// | vp_cpr      | vp_cpr/band_00..D-1                        | (mean_s − mean_m) over the band's depth grid / |measured mean CPR over all depths| |
/// | trajectory  | trajectory/<phase>/<axis>, phase in approach, push, side, fall_back; axis x, y, z | mean over the phase's cart grid of ((p_s − p_s0) − (p_m − p_m0))·axis / measured path length (displacements from each path's start) |
///
/// Windows: ramp [start, ramp_end), steady [ramp_end, end_wall_start), end_wall
/// [end_wall_start, end]; bin i [start + i·w, start + (i+1)·w). Window means are over the
/// samples inside the window (sorted, duplicates merged).
///
/// Trajectory phases, defined on the measured trajectory resampled on a common HP-position
/// grid (d = p − p(first), the sensor's displacement from rest):
/// - i_move: first grid point with |d| > motion_threshold (none: everything is approach);
/// - i_top: highest point (max z) from i_move on — the push lifts the sensor forward and up;
/// - i_low: lowest point before i_top — the initial forward-down dip (paper Fig. 15a);
/// - approach = [0, max(i_low, i_move)], push = (approach, i_top];
/// - side = after i_top while the forward displacement d_x is below 95 % of its maximum
///   (the sensor rides along the side of the HP); fall_back = the rest (it settles).
/// A phase with no grid point, or a signal missing on either side, makes its components
/// invalid (mask false, value 0).
class ResidualLayout {
 public:
  explicit ResidualLayout(const CompareConfig& config);
  std::size_t size() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& groups() const { return groups_; }
  /// Index of component `name`; throws std::out_of_range naming it when unknown.
  std::size_t index(const std::string& name) const;

  static const std::vector<std::string>& phaseNames();

 private:
  std::vector<std::string> names_, groups_;
};

/// A resolved residual vector d = (simulated − measured)/scale in ResidualLayout order.
struct ResidualVector {
  std::vector<std::string> names, groups;
  Eigen::VectorXd value;  ///< dimensionless
  std::vector<bool> valid;
  std::size_t size() const { return names.size(); }
};

/// Boundaries of the trajectory phases as HP positions [m] (start, end of each; NaN when
/// the phase is empty).
struct TrajectoryPhases {
  double approach_end_m = 0.0, push_end_m = 0.0, side_end_m = 0.0;
  double start_m = 0.0, end_m = 0.0;
};

/// The resolved comparison of one twin run against one measurement.
struct ResolvedResiduals {
  std::vector<Metric> metrics;  ///< one per valid component: name = component name
  ResidualVector residual;
  TrajectoryPhases phases;      ///< valid when both sides carry a trajectory
};

/// Resolve the residuals of `simulated` against `measured` along the pass, depth and
/// trajectory phases (layout above).
ResolvedResiduals resolveResiduals(const PassSignals& measured, const PassSignals& simulated,
                                   const CompareConfig& config);

}  // namespace soilbin_twin::compare
