// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/analytic_truth.h"

#include <algorithm>
#include <cmath>

namespace soilbin_twin::core {
namespace {
double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));  // C2 quintic: zero velocity and acceleration at both ends
}
}  // namespace

TruthRun makeAnalyticTruthRun(const AnalyticTruthSpec& s) {
  TruthRun run;
  run.description = "analytic pass: ramp, steady fluctuating forces, end-wall rise; dragged sensor";
  run.source = "analytic";
  run.tool_depth_m = s.tool_depth_m;
  std::vector<double> x, hp, sw;
  std::vector<Eigen::Vector3d> sensor_p;
  std::vector<Eigen::Quaterniond> sensor_q;
  const int n = static_cast<int>(std::floor(s.length_m / s.row_spacing_m + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) {
    const double xi = i * s.row_spacing_m;
    const double ramp = smoothstep(xi / s.ramp_m);
    const double wall = 1.0 + s.end_wall_rise * std::max(0.0, (xi - (s.length_m - s.end_wall_m)) / s.end_wall_m);
    const double wiggle = 1.0 + s.fluctuation * (0.6 * std::sin(2 * M_PI * xi / 0.21) +
                                                 0.4 * std::sin(2 * M_PI * xi / 0.073 + 1.0));
    x.push_back(xi);
    hp.push_back(s.hp_cone_force_n * ramp * wall * wiggle);
    sw.push_back(s.sweep_force_n * ramp * wall * (2.0 - wiggle));
    const double u = smoothstep((xi - s.sensor_move_from_m) / (s.sensor_move_to_m - s.sensor_move_from_m));
    const double lift = std::sin(M_PI * std::min(1.0, 1.3 * u));  // rises, then falls back a little
    const Eigen::Vector3d p = s.sensor_start_m + Eigen::Vector3d(s.sensor_travel_m.x() * u,
                                                                 s.sensor_travel_m.y() * u,
                                                                 s.sensor_travel_m.z() * (0.8 * u + 0.2 * lift));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(s.sensor_pitch_deg * M_PI / 180.0 * u, Eigen::Vector3d::UnitY()));
    sensor_p.push_back(p);
    sensor_q.push_back(q);
  }
  run.setPassColumn("x_m", x);
  run.setPassColumn("hp_cone_force_n", hp);
  run.setPassColumn("sweep_force_n", sw);
  run.setSensorPoses(sensor_p, sensor_q);
  for (int k = 0; k < s.vp_points; ++k) {
    TruthRun::VpPoint p;
    p.x_m = s.vp_first_x_m + 0.5 * k;
    p.y_m = 0.35;
    for (double d = 0.0; d <= s.vp_max_depth_m + 1e-9; d += 0.01) {
      p.depth_m.push_back(d);
      const double cpr = (s.vp_surface_cpr_pa + s.vp_cpr_gradient_pa_per_m * d) * (1.0 + 0.03 * std::sin(40.0 * d + k));
      p.force_n.push_back(cpr * s.vp_area_m2 * smoothstep(d / 0.02));
    }
    run.addVpPoint(std::move(p));
  }
  return run;
}

}  // namespace soilbin_twin::core
