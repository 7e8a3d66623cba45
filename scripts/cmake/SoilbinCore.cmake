# SPDX-License-Identifier: MIT
# Helpers shared by the core libraries (no ROS here).
include_guard(GLOBAL)

# soilbin_add_unit_test(<name> SOURCES a.cpp b.cpp LIBS lib1 lib2)
# One GoogleTest executable; every TEST becomes its own ctest entry (gtest_discover_tests),
# so ctest's closing line counts the real test cases.
function(soilbin_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES TIMEOUT 600)
endfunction()
