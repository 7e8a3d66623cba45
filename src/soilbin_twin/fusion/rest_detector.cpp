// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/rest_detector.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace soilbin_twin::fusion {

RestDetector::RestDetector(const RestDetectorConfig& config, double gravity_mps2)
    : config_(config), gravity_mps2_(gravity_mps2) {}

namespace {

/// Window means of |w|, w, a and a∘a for every sample (centred window of `window_s`).
struct WindowStats {
  std::vector<double> mean_w_norm;
  std::vector<Eigen::Vector3d> mean_w, mean_a, mean_a2;
};

WindowStats windowStats(const std::vector<ImuMeasurement>& s, double window_s) {
  const std::size_t n = s.size();
  WindowStats ws;
  ws.mean_w_norm.resize(n);
  ws.mean_w.resize(n);
  ws.mean_a.resize(n);
  ws.mean_a2.resize(n);
  // Prefix sums so every window costs O(1).
  std::vector<double> sum_wn(n + 1, 0.0);
  std::vector<Eigen::Vector3d> sum_w(n + 1, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> sum_a(n + 1, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> sum_a2(n + 1, Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    sum_wn[k + 1] = sum_wn[k] + s[k].gyro_radps.norm();
    sum_w[k + 1] = sum_w[k] + s[k].gyro_radps;
    sum_a[k + 1] = sum_a[k] + s[k].accel_mps2;
    sum_a2[k + 1] = sum_a2[k] + s[k].accel_mps2.cwiseAbs2();
  }
  const double half = 0.5 * window_s;
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  for (std::size_t k = 0; k < n; ++k) {
    while (s[lo].time_s < s[k].time_s - half) ++lo;
    if (hi < k + 1) hi = k + 1;
    while (hi < n && s[hi].time_s <= s[k].time_s + half) ++hi;
    const double m = static_cast<double>(hi - lo);
    ws.mean_w_norm[k] = (sum_wn[hi] - sum_wn[lo]) / m;
    ws.mean_w[k] = (sum_w[hi] - sum_w[lo]) / m;
    ws.mean_a[k] = (sum_a[hi] - sum_a[lo]) / m;
    ws.mean_a2[k] = (sum_a2[hi] - sum_a2[lo]) / m;
    if (hi - lo < 2) ws.mean_a2[k].setConstant(std::numeric_limits<double>::infinity());
  }
  return ws;
}

}  // namespace

std::vector<bool> RestDetector::quietMask(const std::vector<ImuMeasurement>& s) const {
  const std::size_t n = s.size();
  std::vector<bool> quiet(n, false);
  if (n == 0) return quiet;
  const WindowStats ws = windowStats(s, config_.window_s);
  for (std::size_t k = 0; k < n; ++k) {
    const double var = (ws.mean_a2[k] - ws.mean_a[k].cwiseAbs2()).cwiseMax(0.0).sum();
    const bool gyro_ok = ws.mean_w_norm[k] < config_.gyro_threshold_radps;
    const bool spread_ok = std::sqrt(var) < config_.accel_std_threshold_mps2;
    const bool magnitude_ok =
        std::abs(ws.mean_a[k].norm() - gravity_mps2_) < config_.accel_magnitude_tolerance_mps2;
    quiet[k] = gyro_ok && spread_ok && magnitude_ok;
  }
  return quiet;
}

std::vector<SampleInterval> RestDetector::detect(const std::vector<ImuMeasurement>& s) const {
  const std::vector<bool> quiet = quietMask(s);
  const WindowStats ws = windowStats(s, config_.window_s);
  const std::size_t n = s.size();
  // Quiet runs long enough to be rests.
  std::vector<std::pair<std::size_t, std::size_t>> runs, next;
  for (std::size_t k = 0; k < n;) {
    if (!quiet[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < n && quiet[e]) ++e;
    if (s[e - 1].time_s - s[k].time_s >= config_.min_rest_s) runs.emplace_back(k, e);
    k = e;
  }
  // Onset trim: a gentle start or end of motion passes the spread test for a while but moves
  // the window means away from those of the still part; a slow pass can even join two rests
  // into one quiet run. Within each run, repeatedly: take as reference the window mean
  // (accel and gyro) that most of the not yet assigned samples agree with, chosen among 17
  // evenly spaced candidates, and keep the stretches of at least min_rest_s whose window
  // means stay within the deviation thresholds of it. A second pass re-checks each stretch
  // against its own mean.
  auto within = [&](std::size_t j, const Eigen::Vector3d& a, const Eigen::Vector3d& w) {
    return (ws.mean_a[j] - a).norm() < config_.accel_deviation_threshold_mps2 &&
           (ws.mean_w[j] - w).norm() < config_.gyro_deviation_threshold_radps;
  };
  auto stretches = [&](std::size_t b, std::size_t f, const std::vector<bool>& ok,
                       std::vector<std::pair<std::size_t, std::size_t>>& into) {
    bool any = false;
    for (std::size_t j = b; j < f;) {
      if (!ok[j - b]) {
        ++j;
        continue;
      }
      std::size_t e = j;
      while (e < f && ok[e - b]) ++e;
      if (s[e - 1].time_s - s[j].time_s >= config_.min_rest_s) {
        into.emplace_back(j, e);
        any = true;
      }
      j = e;
    }
    return any;
  };
  for (const auto& [b, f] : runs) {
    std::vector<bool> assigned(f - b, false);
    for (int round = 0; round < 8; ++round) {
      std::size_t best = 0, best_j = b;
      for (int c = 0; c <= 16; ++c) {
        const std::size_t jc = b + (f - 1 - b) * static_cast<std::size_t>(c) / 16;
        if (assigned[jc - b]) continue;
        std::size_t count = 0;
        for (std::size_t j = b; j < f; ++j)
          count += !assigned[j - b] && within(j, ws.mean_a[jc], ws.mean_w[jc]);
        if (count > best) {
          best = count;
          best_j = jc;
        }
      }
      if (best == 0) break;
      std::vector<bool> ok(f - b);
      for (std::size_t j = b; j < f; ++j)
        ok[j - b] = !assigned[j - b] && within(j, ws.mean_a[best_j], ws.mean_w[best_j]);
      const std::size_t before = next.size();
      if (!stretches(b, f, ok, next)) break;
      for (std::size_t m = before; m < next.size(); ++m)
        for (std::size_t j = next[m].first; j < next[m].second; ++j) assigned[j - b] = true;
    }
  }
  std::sort(next.begin(), next.end());
  runs.clear();
  for (const auto& [b, f] : next) {
    Eigen::Vector3d a_ref = Eigen::Vector3d::Zero(), w_ref = Eigen::Vector3d::Zero();
    for (std::size_t j = b; j < f; ++j) {
      a_ref += s[j].accel_mps2;
      w_ref += s[j].gyro_radps;
    }
    a_ref /= static_cast<double>(f - b);
    w_ref /= static_cast<double>(f - b);
    std::vector<bool> ok(f - b);
    for (std::size_t j = b; j < f; ++j) ok[j - b] = within(j, a_ref, w_ref);
    stretches(b, f, ok, runs);
  }
  // Trim the ends that border motion, so a rest does not reach into it.
  std::vector<SampleInterval> out;
  for (auto [b, f] : runs) {
    const double tb = s[b].time_s, tf = s[f - 1].time_s;
    if (b > 0)
      while (b < f && s[b].time_s < tb + config_.margin_s) ++b;
    if (f < n)
      while (f > b && s[f - 1].time_s > tf - config_.margin_s) --f;
    if (f > b + 1) out.push_back({b, f, s[b].time_s, s[f - 1].time_s});
  }
  return out;
}

}  // namespace soilbin_twin::fusion
