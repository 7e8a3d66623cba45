# SPDX-License-Identifier: MIT
# ROS bridge, nodes, offline programs and ROS tests.
include_guard(GLOBAL)
include_directories(${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)

set(_bridge ${PROJECT_SOURCE_DIR}/src/soilbin_twin/bridge)
add_library(soilbin_bridge
  ${_bridge}/params.cpp ${_bridge}/stream_health.cpp ${_bridge}/driver_link.cpp ${_bridge}/gauge_driver_node.cpp
  ${_bridge}/imu_driver_node.cpp ${_bridge}/cart_driver_node.cpp ${_bridge}/pass_recorder_node.cpp
  ${_bridge}/pass_bag.cpp ${_bridge}/msg_conversion.cpp ${_bridge}/fusion_node.cpp
  ${_bridge}/truth_publisher_node.cpp)
target_link_libraries(soilbin_bridge PUBLIC soilbin_drivers soilbin_fusion ${catkin_LIBRARIES})
add_dependencies(soilbin_bridge ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

foreach(node gauge_driver imu_driver cart_driver pass_recorder fusion truth_publisher)
  add_executable(${node}_node src/nodes/${node}_node.cpp)
  target_link_libraries(${node}_node soilbin_bridge)
endforeach()

add_executable(run_pass src/offline/run_pass.cpp)
target_link_libraries(run_pass soilbin_bridge)
add_executable(soilbin src/offline/soilbin.cpp)
target_link_libraries(soilbin soilbin_bridge)
target_link_libraries(soilbin soilbin_twin_replay soilbin_compare)
# `soilbin report` runs the matplotlib report of the source tree with Debian's python3.
target_compile_definitions(soilbin PRIVATE SOILBIN_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/report/soilbin_report.py")

# Hardware side: plain LCM program, no ROS.
add_executable(virtual_bin src/offline/virtual_bin_main.cpp)
target_link_libraries(virtual_bin soilbin_drivers)

# DEM twin node (offline replay of a bag) and its rviz markers.
add_library(soilbin_twin_bridge ${_bridge}/twin_node.cpp ${_bridge}/twin_markers.cpp)
target_link_libraries(soilbin_twin_bridge PUBLIC soilbin_bridge soilbin_twin_replay soilbin_compare)
add_executable(twin_node src/nodes/twin_node.cpp)
target_link_libraries(twin_node soilbin_twin_bridge)

# rviz panel plugin soilbin_twin/MetricsPanel (plugin_description.xml, exported in package.xml).
find_package(rviz QUIET)
find_package(Qt5 QUIET COMPONENTS Widgets)
if(rviz_FOUND AND Qt5Widgets_FOUND)
  add_library(soilbin_twin_rviz SHARED ${_bridge}/rviz/metrics_panel.cpp ${_bridge}/rviz/metrics_panel.h)
  set_target_properties(soilbin_twin_rviz PROPERTIES AUTOMOC ON)
  target_include_directories(soilbin_twin_rviz PRIVATE ${rviz_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(soilbin_twin_rviz ${rviz_LIBRARIES} Qt5::Widgets ${catkin_LIBRARIES})
  add_dependencies(soilbin_twin_rviz ${PROJECT_NAME}_generate_messages_cpp)
else()
  message(WARNING "rviz or Qt5Widgets not found: the soilbin_twin/MetricsPanel plugin is not built")
endif()

# ROS integration tests (test/ros/CMakeLists.txt).
if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/CMakeLists.txt)
  add_subdirectory(test/ros)
endif()

add_executable(make_truth_run src/offline/make_truth_run.cpp)
target_link_libraries(make_truth_run soilbin_core)

soilbin_add_unit_test(bridge_tests
  SOURCES test/unit/bridge/config_files_test.cpp test/unit/bridge/stream_health_test.cpp
  LIBS soilbin_bridge)
# The twin node's core functions and markers, without a ROS master.
soilbin_add_unit_test(bridge_twin_tests
  SOURCES test/unit/bridge/twin_markers_test.cpp test/unit/bridge/twin_node_core_test.cpp
  LIBS soilbin_twin_bridge)
target_compile_definitions(bridge_twin_tests PRIVATE SOILBIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_executable(make_tool_meshes src/offline/make_tool_meshes.cpp)
target_link_libraries(make_tool_meshes soilbin_core)
