// SPDX-License-Identifier: MIT
#pragma once

#include "soilbin_twin/core/truth_run.h"

namespace soilbin_twin::core {

/// Parameters of a hand-made (analytic) truth run shaped like the paper's pass: forces
/// that ramp up over the first decimetres, fluctuate around a steady mean and rise near
/// the end wall; a buried sensor pushed forward, up and sideways while the HP passes;
/// vertical-penetrometer curves at five points. For tests and for the demo until the DEM
/// twin writes real runs.
struct AnalyticTruthSpec {
  double length_m = 3.0;                ///< pass length [m]
  double row_spacing_m = 0.005;         ///< x step between rows [m]
  double hp_cone_force_n = 400.0;       ///< steady cone force (CPR 1.2 MPa on 3.33 cm²) [N]
  double sweep_force_n = 800.0;         ///< steady draught force [N]
  double ramp_m = 0.3;                  ///< run-up of the forces [m]
  double fluctuation = 0.08;            ///< relative amplitude of the force fluctuation
  double end_wall_rise = 0.3;           ///< relative rise over the last end_wall_m
  double end_wall_m = 0.5;              ///< [m]
  Eigen::Vector3d sensor_start_m{1.5, 0.0, -0.2};   ///< buried sensor at rest (bin frame) [m]
  Eigen::Vector3d sensor_travel_m{0.6, 0.05, 0.08}; ///< total displacement while dragged [m]
  double sensor_move_from_m = 1.2;      ///< tool position where the sensor starts moving [m]
  double sensor_move_to_m = 2.1;        ///< tool position where it comes to rest again [m]
  double sensor_pitch_deg = 15.0;       ///< rotation about y while dragged [deg]
  double tool_depth_m = 0.25;
  int vp_points = 5;                    ///< vertical-penetrometer points, 0.5 m apart
  double vp_first_x_m = 0.25;
  double vp_max_depth_m = 0.4;
  double vp_surface_cpr_pa = 3.0e5;     ///< VP cone resistance at the surface [Pa]
  double vp_cpr_gradient_pa_per_m = 4.0e6;  ///< growth with depth [Pa/m]
  double vp_area_m2 = 1.0e-4;           ///< measured VP cone (1 cm²)
};

TruthRun makeAnalyticTruthRun(const AnalyticTruthSpec& spec = {});

}  // namespace soilbin_twin::core
