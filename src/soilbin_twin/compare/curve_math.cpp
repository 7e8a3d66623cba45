// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/curve_math.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace soilbin_twin::compare {

Curve sortedCurve(const std::vector<double>& x, const std::vector<double>& y, const char* what) {
  if (x.size() != y.size())
    throw std::invalid_argument(std::string(what) + ": x and y have different lengths (" +
                                std::to_string(x.size()) + " vs " + std::to_string(y.size()) + ")");
  std::vector<std::pair<double, double>> xy;
  xy.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) xy.emplace_back(x[i], y[i]);
  std::stable_sort(xy.begin(), xy.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Curve c;
  for (std::size_t i = 0; i < xy.size();) {
    std::size_t j = i;
    double sum = 0.0;
    while (j < xy.size() && xy[j].first == xy[i].first) sum += xy[j++].second;
    c.x.push_back(xy[i].first);
    c.y.push_back(sum / static_cast<double>(j - i));
    i = j;
  }
  if (c.x.size() < 2)
    throw std::invalid_argument(std::string(what) + ": fewer than 2 distinct finite samples");
  return c;
}

double interpolate(const Curve& c, double xq) {
  if (c.x.empty() || xq < c.x.front() || xq > c.x.back() || !std::isfinite(xq))
    return std::numeric_limits<double>::quiet_NaN();
  const auto it = std::upper_bound(c.x.begin(), c.x.end(), xq);
  if (it == c.x.end()) return c.y.back();
  const std::size_t i = static_cast<std::size_t>(it - c.x.begin());
  if (i == 0) return c.y.front();
  const double t = (xq - c.x[i - 1]) / (c.x[i] - c.x[i - 1]);
  return c.y[i - 1] + t * (c.y[i] - c.y[i - 1]);
}

std::vector<double> uniformGrid(double lo, double hi, double step) {
  if (!(step > 0.0) || !(hi >= lo) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("uniformGrid: need step > 0 and finite lo <= hi");
  const auto n = static_cast<std::size_t>(std::floor((hi - lo) / step + 1e-9)) + 1;
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = lo + step * static_cast<double>(i);
  return g;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) throw std::invalid_argument("mean of an empty series");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double windowMean(const Curve& c, double lo, double hi, const char* what) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (c.x[i] >= lo && c.x[i] < hi) {
      sum += c.y[i];
      ++n;
    }
  if (n == 0)
    throw std::invalid_argument(std::string(what) + ": no samples in window [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + ") m");
  return sum / static_cast<double>(n);
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 3)
    throw std::invalid_argument("pearson: need two series of equal length >= 3");
  const double ma = mean(a), mb = mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (!(saa > 0.0) || !(sbb > 0.0))
    throw std::invalid_argument("pearson: a series has zero variance, correlation undefined");
  return sab / std::sqrt(saa * sbb);
}

double relativeErrorPct(double measured, double simulated) {
  if (!std::isfinite(measured) || !std::isfinite(simulated))
    throw std::invalid_argument("relative error: non-finite value");
  if (measured == 0.0) throw std::invalid_argument("relative error: measured value is zero");
  return 100.0 * std::abs(simulated - measured) / std::abs(measured);
}

double relativeL2Pct(const std::vector<double>& measured, const std::vector<double>& simulated) {
  if (measured.size() != simulated.size() || measured.empty())
    throw std::invalid_argument("relative L2: need two non-empty series of equal length");
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    num += (simulated[i] - measured[i]) * (simulated[i] - measured[i]);
    den += measured[i] * measured[i];
  }
  if (!(den > 0.0)) throw std::invalid_argument("relative L2: measured curve is zero");
  return 100.0 * std::sqrt(num / den);
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double L = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) L += (path[i] - path[i - 1]).norm();
  return L;
}

double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& path) {
  if (path.empty()) throw std::invalid_argument("distanceToPolyline: empty path");
  double best = (p - path.front()).norm();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d a = path[i - 1], ab = path[i] - a;
    const double L2 = ab.squaredNorm();
    const double t = L2 > 0.0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

namespace {

/// Mean distance of `points` to the polyline `path` over the length of `measured` [%].
double meanDistancePct(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& path,
                       const std::vector<Eigen::Vector3d>& measured) {
  if (points.empty() || path.empty()) throw std::invalid_argument("trajectory deviation: empty path");
  const double L = pathLength(measured);
  if (!(L > 0.0)) throw std::invalid_argument("trajectory deviation: measured path has zero length");
  double sum = 0.0;
  for (const auto& p : points) sum += distanceToPolyline(p, path);
  return 100.0 * sum / static_cast<double>(points.size()) / L;
}

}  // namespace

double trajectoryMeanDeviationPct(const std::vector<Eigen::Vector3d>& measured,
                                  const std::vector<Eigen::Vector3d>& simulated) {
  return meanDistancePct(simulated, measured, measured);
}

double trajectoryReverseDeviationPct(const std::vector<Eigen::Vector3d>& measured,
                                     const std::vector<Eigen::Vector3d>& simulated) {
  return meanDistancePct(measured, simulated, measured);
}

double trajectoryEndErrorPct(const std::vector<Eigen::Vector3d>& measured,
                             const std::vector<Eigen::Vector3d>& simulated) {
  if (measured.empty() || simulated.empty()) throw std::invalid_argument("trajectory end error: empty path");
  const double L = pathLength(measured);
  if (!(L > 0.0)) throw std::invalid_argument("trajectory end error: measured path has zero length");
  return 100.0 * (simulated.back() - measured.back()).norm() / L;
}

}  // namespace soilbin_twin::compare
