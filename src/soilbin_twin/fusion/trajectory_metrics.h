// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <vector>

namespace soilbin_twin::fusion {

/// Length of the polyline through `points` [m].
double pathLength(const std::vector<Eigen::Vector3d>& points);

/// Distance from `p` to the nearest point of the polyline `path` (segments, not only
/// vertices) [m]. Throws std::invalid_argument if the path is empty.
double distanceToPath(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& path);

/// The paper's trajectory metric [%]: the mean over the simulated points of the distance to
/// the nearest point of the measured path, divided by the measured path length, times 100.
/// Throws std::invalid_argument if either is empty or the measured path has zero length.
double meanPathDeviationPercent(const std::vector<Eigen::Vector3d>& simulated,
                                const std::vector<Eigen::Vector3d>& measured);

/// Errors of an estimated trajectory against a time-aligned truth (same sample count).
struct TrajectoryErrors {
  double truth_path_length_m = 0.0;          ///< length of the true path [m]
  Eigen::Vector3d end_error_m = Eigen::Vector3d::Zero();  ///< estimate - truth at the end [m]
  double end_error_norm_m = 0.0;             ///< |end_error_m| [m]
  double end_error_percent = 0.0;            ///< end error / true path length * 100 [%]
  Eigen::Vector3d rms_axis_m = Eigen::Vector3d::Zero();   ///< per-axis RMS error [m]
  Eigen::Vector3d max_abs_axis_m = Eigen::Vector3d::Zero();  ///< per-axis largest error [m]
  double rms_m = 0.0;                        ///< RMS of the 3-D error [m]
  double rms_percent = 0.0;                  ///< rms_m / true path length * 100 [%]
  double mean_path_deviation_percent = 0.0;  ///< meanPathDeviationPercent(estimate, truth)
};

/// Compare sample by sample; both trajectories must have the same size (>= 2), expressed in
/// the same frame with the same origin. Throws std::invalid_argument otherwise.
TrajectoryErrors compareTrajectories(const std::vector<Eigen::Vector3d>& estimate,
                                     const std::vector<Eigen::Vector3d>& truth);

}  // namespace soilbin_twin::fusion
