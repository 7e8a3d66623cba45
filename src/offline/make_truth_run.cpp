// SPDX-License-Identifier: MIT
// make_truth_run OUT.yaml [options]: write an analytic truth run (core/analytic_truth.h) for
// the virtual bin: the demo's pass by default; the options move the buried sensor's motion
// (e.g. late in the pass, for the chain tests).
#include <CLI/CLI.hpp>

#include <iostream>

#include "soilbin_twin/core/analytic_truth.h"

int main(int argc, char** argv) {
  soilbin_twin::core::AnalyticTruthSpec spec;
  std::string out;
  std::vector<double> travel;
  CLI::App app{"make_truth_run: an analytic truth run (forces, buried sensor motion, VP curves) for the virtual bin"};
  app.add_option("out", out, "truth run to write (YAML)")->required();
  app.add_option("--length-m", spec.length_m, "pass length [m]")->capture_default_str()->check(CLI::Range(0.2, 3.0));
  app.add_option("--sensor-move-from-m", spec.sensor_move_from_m, "tool position where the sensor starts moving [m]")
      ->capture_default_str()->check(CLI::Range(0.0, 3.0));
  app.add_option("--sensor-move-to-m", spec.sensor_move_to_m, "tool position where it is at rest again [m]")
      ->capture_default_str()->check(CLI::Range(0.0, 3.0));
  app.add_option("--sensor-travel-m", travel, "the sensor's displacement X,Y,Z while dragged [m]")
      ->expected(3)->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  try {
    if (!(spec.sensor_move_to_m > spec.sensor_move_from_m))
      throw std::invalid_argument("--sensor-move-to-m must be greater than --sensor-move-from-m");
    if (spec.sensor_move_to_m > spec.length_m)
      throw std::invalid_argument("--sensor-move-to-m must be inside the pass (--length-m)");
    if (!travel.empty()) spec.sensor_travel_m = Eigen::Vector3d(travel[0], travel[1], travel[2]);
    soilbin_twin::core::makeAnalyticTruthRun(spec).save(out);
  } catch (const std::exception& e) {
    std::cerr << "make_truth_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
