# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.16)
cmake_policy(SET CMP0057 NEW)  # IN_LIST
project(soilbin_twin CXX C)

# PITFALL (docs/ROS-DEBIAN.md §3): a pyenv/venv python3 earlier in PATH breaks catkin and
# pluginlib.
foreach(_v PYTHON_EXECUTABLE Python3_EXECUTABLE)
  if(NOT DEFINED ${_v} AND EXISTS /usr/bin/python3)
    set(${_v} /usr/bin/python3 CACHE FILEPATH "system python3 (Debian ROS)")
  endif()
endforeach()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# SOILBIN_CORE_ONLY=ON builds the ROS-free core libraries and their unit tests only
# (fast iteration on dem/fusion/compare without catkin).
option(SOILBIN_CORE_ONLY "build only the ROS-free core libraries and unit tests" OFF)
# Areas to leave out of this build (e.g. -DSOILBIN_SKIP_AREAS="dem;fusion" while they are
# being rewritten); empty in every shipped build.
set(SOILBIN_SKIP_AREAS "" CACHE STRING "core areas not to build")

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/scripts/cmake)
include(SoilbinCore)
include(SoilbinLcm)

if(NOT SOILBIN_CORE_ONLY)
  include(SoilbinRos)
endif()

# Core libraries (no ROS). Each area owns its CMakeLists.txt.
foreach(area core sensors drivers fusion dem compare twin)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/soilbin_twin/${area}/CMakeLists.txt AND NOT area IN_LIST SOILBIN_SKIP_AREAS)
    add_subdirectory(src/soilbin_twin/${area})
  endif()
endforeach()
foreach(area core sensors drivers fusion dem compare twin)
  if(EXISTS ${PROJECT_SOURCE_DIR}/test/unit/${area}/CMakeLists.txt AND NOT area IN_LIST SOILBIN_SKIP_AREAS)
    add_subdirectory(test/unit/${area})
  endif()
endforeach()
# The report (matplotlib) on a synthetic run directory: no C++ target needed.
add_subdirectory(test/report)
foreach(b dem fusion)
  if(EXISTS ${PROJECT_SOURCE_DIR}/bench/${b}/CMakeLists.txt AND NOT b IN_LIST SOILBIN_SKIP_AREAS)
    add_subdirectory(bench/${b})
  endif()
endforeach()

if(NOT SOILBIN_CORE_ONLY)
  include(SoilbinRosTargets)
endif()
if(NOT TARGET tests)
  add_custom_target(tests)  # catkin defines it; the core-only build needs the name too
endif()
