// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/resolved_residuals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "soilbin_twin/compare/curve_math.h"
#include "soilbin_twin/compare/paper_metrics.h"

namespace soilbin_twin::compare {

namespace {

std::string twoDigits(const char* prefix, int i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s%02d", prefix, i);
  return buf;
}

const char* kAxes[3] = {"x", "y", "z"};

/// Window names and [lo, hi) ranges of the pass (ramp, steady, end_wall, bins).
std::vector<std::pair<std::string, std::pair<double, double>>> passWindows(const PassWindowConfig& w) {
  std::vector<std::pair<std::string, std::pair<double, double>>> out = {
      {"ramp", {w.start_m, w.ramp_end_m}},
      {"steady", {w.ramp_end_m, w.end_wall_start_m}},
      {"end_wall", {w.end_wall_start_m, w.end_m + 1e-9}}};
  for (int i = 0; i < w.binCount(); ++i) {
    const double lo = w.start_m + i * w.bin_width_m;
    const double hi = std::min(w.end_m + 1e-9, lo + w.bin_width_m);
    out.push_back({twoDigits("bin_", i), {lo, hi}});
  }
  return out;
}

/// Mean of y over [lo, hi), or NaN when no sample falls inside.
double meanOrNan(const Curve& c, double lo, double hi) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (c.x[i] >= lo && c.x[i] < hi) {
      sum += c.y[i];
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

const std::vector<std::string>& ResidualLayout::phaseNames() {
  static const std::vector<std::string> p = {"approach", "push", "side", "fall_back"};
  return p;
}

ResidualLayout::ResidualLayout(const CompareConfig& config) {
  for (const char* g : {"hp_cpr", "sweep"})
    for (const auto& win : passWindows(config.pass)) {
      names_.push_back(std::string(g) + "/" + win.first);
      groups_.push_back(g);
    }
  for (std::size_t b = 0; b + 1 < config.vertical.band_edges_m.size(); ++b) {
    names_.push_back("vp_cpr/" + twoDigits("band_", static_cast<int>(b)));
    groups_.push_back("vp_cpr");
  }
  for (const auto& ph : phaseNames())
    for (const char* ax : kAxes) {
      names_.push_back("trajectory/" + ph + "/" + ax);
      groups_.push_back("trajectory");
    }
}

std::size_t ResidualLayout::index(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) throw std::out_of_range("residual layout has no component '" + name + "'");
  return static_cast<std::size_t>(it - names_.begin());
}

ResolvedResiduals resolveResiduals(const PassSignals& measured, const PassSignals& simulated,
                                   const CompareConfig& config) {
  measured.check("measured");
  simulated.check("simulated");
  const ResidualLayout layout(config);
  ResolvedResiduals out;
  auto& r = out.residual;
  r.names = layout.names();
  r.groups = layout.groups();
  r.value = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout.size()));
  r.valid.assign(layout.size(), false);
  auto set = [&](const std::string& name, double meas, double sim, double scale,
                 const std::string& unit, const std::string& window) {
    if (!std::isfinite(meas) || !std::isfinite(sim)) return;
    const std::size_t i = layout.index(name);
    r.value[static_cast<Eigen::Index>(i)] = (sim - meas) / scale;
    r.valid[i] = true;
    out.metrics.push_back({name, meas, sim, 100.0 * (sim - meas) / scale, unit, window});
  };

  const auto& w = config.pass;
  auto passGroup = [&](const char* group, const std::vector<double>& xm, const std::vector<double>& ym,
                       const std::vector<double>& xs, const std::vector<double>& ys, const char* unit) {
    const Curve cm = sortedCurve(xm, ym, "measured pass signal");
    const Curve cs = sortedCurve(xs, ys, "simulated pass signal");
    const double scale = std::abs(meanOrNan(cm, w.ramp_end_m, w.end_wall_start_m));
    if (!(scale > 0.0))
      throw std::invalid_argument(std::string(group) + ": measured steady mean is zero or missing");
    for (const auto& win : passWindows(w))
      set(std::string(group) + "/" + win.first, meanOrNan(cm, win.second.first, win.second.second),
          meanOrNan(cs, win.second.first, win.second.second), scale, unit, win.first);
  };
  if (measured.hasHp() && simulated.hasHp())
    passGroup("hp_cpr", measured.hp_x_m, measured.hp_cpr_pa, simulated.hp_x_m, simulated.hp_cpr_pa, "Pa");
  if (measured.hasSweep() && simulated.hasSweep())
    passGroup("sweep", measured.sweep_x_m, measured.sweep_force_n, simulated.sweep_x_m,
              simulated.sweep_force_n, "N");

  if (measured.hasVp() && simulated.hasVp()) {
    const auto& v = config.vertical;
    const auto grid = uniformGrid(v.depth_min_m, v.depth_max_m, v.grid_step_m);
    const auto vm = meanVpCurve(measured.vp, grid, "measured vertical CPR");
    const auto vs = meanVpCurve(simulated.vp, grid, "simulated vertical CPR");
    const double scale = std::abs(mean(vm));
    if (!(scale > 0.0)) throw std::invalid_argument("vp_cpr: measured mean CPR is zero");
    const Curve cm{grid, vm}, cs{grid, vs};
    for (std::size_t b = 0; b + 1 < v.band_edges_m.size(); ++b) {
      const bool last = b + 2 == v.band_edges_m.size();
      const double lo = v.band_edges_m[b], hi = v.band_edges_m[b + 1] + (last ? 1e-9 : 0.0);
      const std::string band = twoDigits("band_", static_cast<int>(b));
      set("vp_cpr/" + band, meanOrNan(cm, lo, hi), meanOrNan(cs, lo, hi), scale, "Pa", band);
    }
  }

  if (measured.hasTrajectory() && simulated.hasTrajectory()) {
    const auto& tc = config.trajectory;
    Curve axm[3], axs[3];
    for (int a = 0; a < 3; ++a) {
      std::vector<double> ym, ys;
      for (const auto& p : measured.sensor_position_m) ym.push_back(p[a]);
      for (const auto& p : simulated.sensor_position_m) ys.push_back(p[a]);
      axm[a] = sortedCurve(measured.sensor_cart_x_m, ym, "measured sensor trajectory");
      axs[a] = sortedCurve(simulated.sensor_cart_x_m, ys, "simulated sensor trajectory");
    }
    const double lo = std::max(axm[0].x.front(), axs[0].x.front());
    const double hi = std::min(axm[0].x.back(), axs[0].x.back());
    if (!(hi > lo)) throw std::invalid_argument("trajectories do not overlap in HP position");
    const auto g = uniformGrid(lo, hi, tc.grid_step_m);
    const std::size_t n = g.size();
    std::vector<Eigen::Vector3d> pm(n), ps(n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        pm[i][a] = interpolate(axm[a], g[i]);
        ps[i][a] = interpolate(axs[a], g[i]);
      }
    const double L = pathLength(pm);
    if (!(L > 0.0)) throw std::invalid_argument("measured trajectory has zero length");
    // Phases on the measured trajectory (see header).
    std::size_t i_move = n;
    for (std::size_t i = 0; i < n; ++i)
      if ((pm[i] - pm[0]).norm() > tc.motion_threshold_m) {
        i_move = i;
        break;
      }
    std::vector<int> phase(n, 0);
    if (i_move < n) {
      std::size_t i_top = i_move;
      for (std::size_t i = i_move; i < n; ++i)
        if (pm[i].z() > pm[i_top].z()) i_top = i;
      std::size_t i_low = 0;
      for (std::size_t i = 0; i <= i_top; ++i)
        if (pm[i].z() < pm[i_low].z()) i_low = i;
      const std::size_t approach_end = std::max(i_low, i_move);
      double dx_max = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i) dx_max = std::max(dx_max, pm[i].x() - pm[0].x());
      for (std::size_t i = 0; i < n; ++i) {
        if (i <= approach_end) phase[i] = 0;
        else if (i <= i_top) phase[i] = 1;
        else phase[i] = (pm[i].x() - pm[0].x() < 0.95 * dx_max && phase[i - 1] <= 2) ? 2 : 3;
      }
    }
    auto lastOf = [&](int p) {
      double v = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t i = 0; i < n; ++i)
        if (phase[i] == p) v = g[i];
      return v;
    };
    out.phases = {lastOf(0), lastOf(1), lastOf(2), g.front(), g.back()};
    for (int p = 0; p < 4; ++p)
      for (int a = 0; a < 3; ++a) {
        double sm = 0.0, ss = 0.0;
        int cnt = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (phase[i] == p) {
            sm += pm[i][a] - pm[0][a];
            ss += ps[i][a] - ps[0][a];  // displacements from each path's own start (paper_metrics.cpp)
            ++cnt;
          }
        if (cnt == 0) continue;
        const std::string ph = ResidualLayout::phaseNames()[static_cast<std::size_t>(p)];
        set("trajectory/" + ph + "/" + kAxes[a], sm / cnt, ss / cnt, L, "m", ph + "/" + kAxes[a]);
      }
  }
  return out;
}

}  // namespace soilbin_twin::compare
