# SPDX-License-Identifier: MIT
# The digital twin's replay of a measured pass and of a pass set (no ROS).
add_library(soilbin_twin_replay twin_config.cpp twin_replay.cpp pass_set.cpp base_parameters.cpp measured_pass.cpp evaluation_cache.cpp evaluation_farm.cpp
  effect_admissibility.cpp liggghts_deck.cpp liggghts_job_inputs.cpp liggghts_run.cpp liggghts_scenario.cpp)
target_link_libraries(soilbin_twin_replay PUBLIC soilbin_dem soilbin_compare soilbin_fusion soilbin_core)
