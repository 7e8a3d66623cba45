# SPDX-License-Identifier: MIT
# LCM wire types (msg/lcm/*.lcm), generated with lcm-gen at build time into
# ${CMAKE_BINARY_DIR}/lcmtypes/soilbin_lcm/*.hpp. Target: soilbin_lcmtypes (INTERFACE).
# PITFALL (docs/ROS-DEBIAN.md §9): Debian's lcm.pc requires glib-dev; find the library directly.
include_guard(GLOBAL)
find_library(LCM_LIBRARY lcm REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
set(SOILBIN_LCM_OUT ${CMAKE_BINARY_DIR}/lcmtypes)
file(GLOB SOILBIN_LCM_FILES ${PROJECT_SOURCE_DIR}/msg/lcm/*.lcm)
set(_lcm_headers "")
foreach(f ${SOILBIN_LCM_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND _lcm_headers ${SOILBIN_LCM_OUT}/soilbin_lcm/${n}.hpp)
endforeach()
add_custom_command(OUTPUT ${_lcm_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SOILBIN_LCM_OUT}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${SOILBIN_LCM_OUT} ${SOILBIN_LCM_FILES}
  DEPENDS ${SOILBIN_LCM_FILES}
  COMMENT "lcm-gen: soilbin_lcm types")
add_custom_target(soilbin_lcmtypes_gen DEPENDS ${_lcm_headers})
add_library(soilbin_lcmtypes INTERFACE)
target_include_directories(soilbin_lcmtypes INTERFACE ${SOILBIN_LCM_OUT} ${LCM_INCLUDE_DIR})
target_link_libraries(soilbin_lcmtypes INTERFACE ${LCM_LIBRARY})
add_dependencies(soilbin_lcmtypes soilbin_lcmtypes_gen)
