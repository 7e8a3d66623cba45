# SPDX-License-Identifier: MIT
add_library(soilbin_compare
  attribution.cpp
  calibrator.cpp
  comparison_record.cpp
  compare_config.cpp
  curve_math.cpp
  diagnosis.cpp
  diagnosis_loop.cpp
  model_ledger.cpp
  model_selection.cpp
  paper_metrics.cpp
  pass_signals.cpp
  resolved_residuals.cpp)
target_link_libraries(soilbin_compare PUBLIC soilbin_core Eigen3::Eigen yaml-cpp PRIVATE nlopt)
