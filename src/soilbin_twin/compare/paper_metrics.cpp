// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/paper_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilbin_twin::compare {

std::pair<double, double> table4MaxAndAverage(const std::vector<double>& values_pct,
                                              const std::string& mode) {
  if (values_pct.empty()) throw std::invalid_argument("Table 4: no metric values");
  const double mx = *std::max_element(values_pct.begin(), values_pct.end());
  double sum = 0.0;
  for (double v : values_pct) sum += v;
  if (mode == "mean_of_metrics") return {mx, sum / static_cast<double>(values_pct.size())};
  if (mode == "paper_rows") return {mx, (sum + mx) / static_cast<double>(values_pct.size() + 1)};
  throw std::invalid_argument("Table 4: unknown average mode '" + mode +
                              "' (allowed: mean_of_metrics, paper_rows)");
}

std::vector<double> meanVpCurve(const std::vector<PassSignals::VpCurve>& pushes,
                                const std::vector<double>& grid, const char* what) {
  std::vector<Curve> curves;
  for (const auto& p : pushes) curves.push_back(sortedCurve(p.depth_m, p.cpr_pa, what));
  std::vector<double> out;
  for (double d : grid) {
    double sum = 0.0;
    int n = 0;
    for (const auto& c : curves) {
      const double v = interpolate(c, d);
      if (std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    if (n == 0)
      throw std::invalid_argument(std::string(what) + ": no push reaches depth " + std::to_string(d) + " m");
    out.push_back(sum / n);
  }
  return out;
}

namespace {

std::vector<double> onGrid(const Curve& c, const std::vector<double>& grid, const char* what) {
  std::vector<double> v;
  for (double g : grid) {
    const double y = interpolate(c, g);
    if (!std::isfinite(y))
      throw std::invalid_argument(std::string(what) + ": does not cover x = " + std::to_string(g) + " m");
    v.push_back(y);
  }
  return v;
}

/// Pass grid limited to the overlap of both curves and the configured range.
std::vector<double> passGrid(const Curve& a, const Curve& b, const PassWindowConfig& w) {
  const double lo = std::max({w.start_m, a.x.front(), b.x.front()});
  const double hi = std::min({w.end_m, a.x.back(), b.x.back()});
  if (!(hi > lo)) throw std::invalid_argument("pass curves do not overlap inside [start_m, end_m]");
  return uniformGrid(lo, hi, w.grid_step_m);
}

}  // namespace

PaperMetrics computePaperMetrics(const PassSignals& measured, const PassSignals& simulated,
                                 const CompareConfig& config) {
  measured.check("measured");
  simulated.check("simulated");
  PaperMetrics m;
  std::vector<double> table;
  const auto& w = config.pass;

  if (measured.hasHp() && simulated.hasHp()) {
    const Curve cm = sortedCurve(measured.hp_x_m, measured.hp_cpr_pa, "measured horizontal CPR");
    const Curve cs = sortedCurve(simulated.hp_x_m, simulated.hp_cpr_pa, "simulated horizontal CPR");
    const double mm = windowMean(cm, w.ramp_end_m, w.end_wall_start_m, "measured horizontal CPR steady");
    const double ms = windowMean(cs, w.ramp_end_m, w.end_wall_start_m, "simulated horizontal CPR steady");
    m.horizontal_cpr_rel_error_pct = relativeErrorPct(mm, ms);
    m.metrics.push_back({"horizontal_cpr_rel_error", mm, ms, *m.horizontal_cpr_rel_error_pct, "Pa", "steady"});
    table.push_back(*m.horizontal_cpr_rel_error_pct);
    const auto g = passGrid(cm, cs, w);
    const auto vm = onGrid(cm, g, "measured horizontal CPR"), vs = onGrid(cs, g, "simulated horizontal CPR");
    m.horizontal_cpr_l2_pct = relativeL2Pct(vm, vs);
    m.metrics.push_back({"horizontal_cpr_l2", mean(vm), mean(vs), *m.horizontal_cpr_l2_pct, "Pa", "whole"});
  }
  if (measured.hasSweep() && simulated.hasSweep()) {
    const Curve cm = sortedCurve(measured.sweep_x_m, measured.sweep_force_n, "measured sweep force");
    const Curve cs = sortedCurve(simulated.sweep_x_m, simulated.sweep_force_n, "simulated sweep force");
    const double mm = windowMean(cm, w.ramp_end_m, w.end_wall_start_m, "measured sweep force steady");
    const double ms = windowMean(cs, w.ramp_end_m, w.end_wall_start_m, "simulated sweep force steady");
    m.sweep_force_rel_error_pct = relativeErrorPct(mm, ms);
    m.metrics.push_back({"sweep_force_rel_error", mm, ms, *m.sweep_force_rel_error_pct, "N", "steady"});
    table.push_back(*m.sweep_force_rel_error_pct);
    const auto g = passGrid(cm, cs, w);
    const auto vm = onGrid(cm, g, "measured sweep force"), vs = onGrid(cs, g, "simulated sweep force");
    m.sweep_force_l2_pct = relativeL2Pct(vm, vs);
    m.metrics.push_back({"sweep_force_l2", mean(vm), mean(vs), *m.sweep_force_l2_pct, "N", "whole"});
  }
  if (measured.hasVp() && simulated.hasVp()) {
    const auto& v = config.vertical;
    const auto grid = uniformGrid(v.depth_min_m, v.depth_max_m, v.grid_step_m);
    const auto vm = meanVpCurve(measured.vp, grid, "measured vertical CPR");
    const auto vs = meanVpCurve(simulated.vp, grid, "simulated vertical CPR");
    const double r = pearson(vm, vs);
    // Paper §2.9: correlation coefficient of the CPR–depth curves, "subtracted from 100 %".
    m.vertical_cpr_correlation_error_pct = 100.0 * (1.0 - r);
    m.metrics.push_back({"vertical_cpr_correlation_error", 1.0, r, *m.vertical_cpr_correlation_error_pct, "1", "whole"});
    table.push_back(*m.vertical_cpr_correlation_error_pct);
    m.vertical_cpr_l2_pct = relativeL2Pct(vm, vs);
    m.metrics.push_back({"vertical_cpr_l2", mean(vm), mean(vs), *m.vertical_cpr_l2_pct, "Pa", "whole"});
  }
  if (measured.hasTrajectory() && simulated.hasTrajectory()) {
    // Both paths from a common start: the twin's sensor settles a few millimetres during
    // trench-and-place, the measured start is where the sensor was buried (the paper fixed
    // the measured start by hand); the metric is about the motion, not the placement.
    std::vector<Eigen::Vector3d> aligned = simulated.sensor_position_m;
    const Eigen::Vector3d shift = measured.sensor_position_m.front() - simulated.sensor_position_m.front();
    for (auto& p : aligned) p += shift;
    m.trajectory_mean_deviation_pct = trajectoryMeanDeviationPct(measured.sensor_position_m, aligned);
    const double L = pathLength(measured.sensor_position_m);
    m.metrics.push_back({"trajectory_mean_deviation", L, pathLength(simulated.sensor_position_m),
                         *m.trajectory_mean_deviation_pct, "m", "whole"});
    table.push_back(*m.trajectory_mean_deviation_pct);
    m.trajectory_reverse_deviation_pct = trajectoryReverseDeviationPct(measured.sensor_position_m, aligned);
    m.metrics.push_back({"trajectory_reverse_deviation", L, pathLength(simulated.sensor_position_m),
                         *m.trajectory_reverse_deviation_pct, "m", "whole"});
    m.trajectory_end_error_pct = trajectoryEndErrorPct(measured.sensor_position_m, aligned);
    m.metrics.push_back({"trajectory_end_error", (measured.sensor_position_m.back() - measured.sensor_position_m.front()).norm(),
                         (aligned.back() - aligned.front()).norm(), *m.trajectory_end_error_pct, "m", "whole"});
  }
  if (table.empty())
    throw std::invalid_argument("computePaperMetrics: measurement and twin share no signal");
  const auto [mx, avg] = table4MaxAndAverage(table, config.table4_average);
  m.max_deviation_pct = mx;
  m.average_deviation_pct = avg;
  m.metrics.push_back({"max_deviation", 0.0, mx, mx, "%", "whole"});
  m.metrics.push_back({"average_deviation", 0.0, avg, avg, "%", "whole"});
  return m;
}

}  // namespace soilbin_twin::compare
