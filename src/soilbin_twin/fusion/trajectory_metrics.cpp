// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace soilbin_twin::fusion {

double pathLength(const std::vector<Eigen::Vector3d>& p) {
  double len = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) len += (p[k] - p[k - 1]).norm();
  return len;
}

double distanceToPath(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& path) {
  if (path.empty()) throw std::invalid_argument("distanceToPath: empty path");
  double best = (p - path.front()).squaredNorm();
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector3d a = path[k - 1];
    const Eigen::Vector3d d = path[k] - a;
    const double len2 = d.squaredNorm();
    double u = len2 > 0.0 ? (p - a).dot(d) / len2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    best = std::min(best, (p - (a + u * d)).squaredNorm());
  }
  return std::sqrt(best);
}

double meanPathDeviationPercent(const std::vector<Eigen::Vector3d>& sim,
                                const std::vector<Eigen::Vector3d>& meas) {
  if (sim.empty() || meas.empty())
    throw std::invalid_argument("meanPathDeviationPercent: empty trajectory");
  const double len = pathLength(meas);
  if (!(len > 0.0)) throw std::invalid_argument("meanPathDeviationPercent: measured path has zero length");
  double sum = 0.0;
  for (const auto& p : sim) sum += distanceToPath(p, meas);
  return 100.0 * sum / static_cast<double>(sim.size()) / len;
}

TrajectoryErrors compareTrajectories(const std::vector<Eigen::Vector3d>& est,
                                     const std::vector<Eigen::Vector3d>& truth) {
  if (est.size() != truth.size() || est.size() < 2)
    throw std::invalid_argument("compareTrajectories: need two time-aligned trajectories of equal size >= 2");
  TrajectoryErrors e;
  e.truth_path_length_m = pathLength(truth);
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < est.size(); ++k) {
    const Eigen::Vector3d d = est[k] - truth[k];
    sq += d.cwiseAbs2();
    e.max_abs_axis_m = e.max_abs_axis_m.cwiseMax(d.cwiseAbs());
  }
  const double n = static_cast<double>(est.size());
  e.rms_axis_m = (sq / n).cwiseSqrt();
  e.rms_m = std::sqrt(sq.sum() / n);
  e.end_error_m = est.back() - truth.back();
  e.end_error_norm_m = e.end_error_m.norm();
  const double len = e.truth_path_length_m > 0.0 ? e.truth_path_length_m
                                                 : std::numeric_limits<double>::quiet_NaN();
  e.end_error_percent = 100.0 * e.end_error_norm_m / len;
  e.rms_percent = 100.0 * e.rms_m / len;
  e.mean_path_deviation_percent =
      e.truth_path_length_m > 0.0 ? meanPathDeviationPercent(est, truth)
                                  : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace soilbin_twin::fusion
