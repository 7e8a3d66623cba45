// SPDX-License-Identifier: MIT
// make_truth_run OUT.yaml: write the analytic truth run (core/analytic_truth.h) that the
// virtual bin plays in the demo and the tests.
#include <iostream>

#include "soilbin_twin/core/analytic_truth.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_truth_run OUT.yaml\n";
    return 2;
  }
  try {
    soilbin_twin::core::makeAnalyticTruthRun().save(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "make_truth_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
