# SPDX-License-Identifier: MIT
soilbin_add_unit_test(twin_tests SOURCES twin_config_test.cpp twin_pass_set_test.cpp measured_pass_test.cpp evaluation_cache_test.cpp LIBS soilbin_twin_replay soilbin_compare)
# The active region of a scenario: its refusals and its accuracy check against the full replay
# on a 0.5 m bed (a few minutes on one core).
soilbin_add_unit_test(twin_active_region_tests SOURCES twin_active_region_test.cpp LIBS soilbin_twin_replay)
# The LIGGGHTS deck of a scene; its run cases need liggghts and mpirun (skipped without them).
soilbin_add_unit_test(liggghts_deck_tests SOURCES liggghts_deck_test.cpp LIBS soilbin_twin_replay)
# The diagnosis loop on the real DEM (tiny bed; a few minutes on two cores). Its cases share
# one memoised twin, so the executable runs as one test (not one process per case). The
# example effect of README "Add a physical effect" is compiled into this test only.
add_executable(twin_diagnosis_e2e_test twin_diagnosis_e2e_test.cpp particle_interlocking_effect.cpp)
target_link_libraries(twin_diagnosis_e2e_test PRIVATE soilbin_twin_replay soilbin_compare GTest::gtest GTest::gtest_main)
target_compile_definitions(twin_diagnosis_e2e_test PRIVATE SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME twin_diagnosis_e2e_test COMMAND twin_diagnosis_e2e_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(twin_diagnosis_e2e_test PROPERTIES TIMEOUT 1800)
