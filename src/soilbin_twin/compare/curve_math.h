// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <vector>

/// Small numerical helpers behind the comparison metrics. All functions throw
/// std::invalid_argument with a message naming the problem on bad input (empty, unequal
/// lengths, non-finite values, zero reference), never return a silent default.
namespace soilbin_twin::compare {

/// A curve y(x) with strictly increasing x (what sortedCurve() returns).
struct Curve {
  std::vector<double> x, y;
};

/// Sort samples by x and merge samples with equal x (their y averaged); drops non-finite
/// pairs. `what` names the signal in error messages. Throws if fewer than 2 x remain.
Curve sortedCurve(const std::vector<double>& x, const std::vector<double>& y, const char* what);

/// Linear interpolation of `c` at `xq`; NaN outside [x.front(), x.back()].
double interpolate(const Curve& c, double xq);

/// Grid lo, lo+step, ... up to and including hi (within 1e-9·step).
std::vector<double> uniformGrid(double lo, double hi, double step);

/// Arithmetic mean; throws on empty input.
double mean(const std::vector<double>& v);

/// Mean of y over the samples with lo <= x < hi; throws naming `what` when none.
double windowMean(const Curve& c, double lo, double hi, const char* what);

/// Pearson correlation coefficient r of two equally long series (n >= 3); throws when
/// either has zero variance (r undefined).
double pearson(const std::vector<double>& a, const std::vector<double>& b);

/// Relative error of `simulated` against `measured` [%]: 100·|s − m| / |m| (paper Table 4,
/// e.g. horizontal CPR 7.2 %). Throws when m is zero or either is not finite.
double relativeErrorPct(double measured, double simulated);

/// Relative L2 curve error [%]: 100·‖s − m‖₂ / ‖m‖₂ over paired samples. Unlike 1 − r it
/// sees a constant bias or a scale error (s = 2m gives 100 %, r = 1).
double relativeL2Pct(const std::vector<double>& measured, const std::vector<double>& simulated);

/// Length of a polyline [m] (sum of segment lengths).
double pathLength(const std::vector<Eigen::Vector3d>& path);

/// Distance from `p` to the nearest point of the polyline `path` (segments, not only
/// vertices) [m]. A single-point path is its point.
double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& path);

/// Paper §2.7: mean over the simulated points of the distance to the nearest point of the
/// measured path, divided by the measured path length [%]. Throws when the measured path
/// has zero length.
double trajectoryMeanDeviationPct(const std::vector<Eigen::Vector3d>& measured,
                                  const std::vector<Eigen::Vector3d>& simulated);

/// The reverse of trajectoryMeanDeviationPct: mean over the measured points of the distance to
/// the nearest point of the simulated path, divided by the measured path length [%]. The
/// paper's metric is blind to a simulated path much shorter than the measured one (every
/// simulated point lies near the measured path); this one is not.
double trajectoryReverseDeviationPct(const std::vector<Eigen::Vector3d>& measured,
                                     const std::vector<Eigen::Vector3d>& simulated);

/// Distance between the end points of two paths that start at the same point (the displacement
/// error at the end), divided by the measured path length [%].
double trajectoryEndErrorPct(const std::vector<Eigen::Vector3d>& measured,
                             const std::vector<Eigen::Vector3d>& simulated);

}  // namespace soilbin_twin::compare
