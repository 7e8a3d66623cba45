# SPDX-License-Identifier: MIT
# ROS integration tests. Each runs in its own network namespace (scripts/lcm_netns.sh)
# so that LCM multicast stays on a private loopback; exit 77 there means "skipped".
set(_netns ${PROJECT_SOURCE_DIR}/scripts/lcm_netns.sh)
set(_env ${CATKIN_DEVEL_PREFIX}/env.sh)

function(soilbin_add_rostest name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} soilbin_bridge GTest::gtest)
  target_compile_definitions(${name} PRIVATE SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(tests ${name})
  add_test(NAME ros.${name}
    COMMAND ${_netns} ${PROJECT_SOURCE_DIR}/scripts/run_rostest.sh ${_env} soilbin_twin ${ARGN})
  set_tests_properties(ros.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/test_ros_home/${name};SOILBIN_NODE_DIR=${CATKIN_DEVEL_PREFIX}/lib/soilbin_twin")
endfunction()

soilbin_add_rostest(chain_test chain.test)
soilbin_add_rostest(record_replay_test record_replay.test)
soilbin_add_rostest(recorder_final_rest_test recorder_final_rest.test)
# Faults of the live link: garbage packets, the DAQ killed mid-pass and restarted, the cart
# driver restarted (the test starts and kills the programs itself).
soilbin_add_rostest(fault_injection_test fault_injection.test)
add_dependencies(tests virtual_bin run_pass cart_driver_node gauge_driver_node imu_driver_node pass_recorder_node)
# Fatal start-up errors: every node exits 1 naming the file and key; scripts/soilbin_launch
# passes a required node's status on through a launch file (roslaunch exits 0).
add_dependencies(tests fusion_node truth_publisher_node)
add_test(NAME ros.launch_exit_status_test
  COMMAND ${_netns} ${CMAKE_CURRENT_SOURCE_DIR}/launch_exit_status_test.sh ${_env} ${CMAKE_BINARY_DIR})
set_tests_properties(ros.launch_exit_status_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# `soilbin twin --engine liggghts` on the recorded pass: job folder, refusals, a 2-rank run
# (docs/LIGGGHTS.md; skipped without liggghts or mpirun). No roscore needed.
add_dependencies(tests soilbin)
add_test(NAME ros.twin_liggghts_cli_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/twin_liggghts_cli_test.sh $<TARGET_FILE:soilbin> ${CMAKE_BINARY_DIR})
set_tests_properties(ros.twin_liggghts_cli_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# `soilbin diagnose` farmed out: serial, --processes 2 and mpirun -np 2 agree evaluation by
# evaluation; a killed rank is named and its finished evaluations kept (diagnose_farm_test.sh).
add_test(NAME cli.diagnose_farm_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/diagnose_farm_test.sh $<TARGET_FILE:soilbin> ${CMAKE_BINARY_DIR})
set_tests_properties(cli.diagnose_farm_test PROPERTIES TIMEOUT 1500)

# Late sensor motion through the whole chain (record_passes.sh runs itself in the namespace),
# then the fused trajectory against the truth run (chain_fusion_check).
add_executable(chain_fusion_check chain_fusion_check.cpp)
target_link_libraries(chain_fusion_check soilbin_bridge GTest::gtest)
add_dependencies(tests chain_fusion_check make_truth_run virtual_bin run_pass pass_recorder_node)
add_test(NAME ros.late_motion_chain_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/late_motion_chain_test.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:chain_fusion_check>)
set_tests_properties(ros.late_motion_chain_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Hardware side only (LCM, no ROS): the host against the virtual_bin program.
add_executable(lcm_virtual_bin_test lcm_virtual_bin_test.cpp)
target_link_libraries(lcm_virtual_bin_test soilbin_drivers GTest::gtest GTest::gtest_main)
target_compile_definitions(lcm_virtual_bin_test PRIVATE SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tests lcm_virtual_bin_test virtual_bin)
add_test(NAME lcm.virtual_bin_heartbeat COMMAND ${_netns} $<TARGET_FILE:lcm_virtual_bin_test>)
set_tests_properties(lcm.virtual_bin_heartbeat PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
  ENVIRONMENT "SOILBIN_NODE_DIR=${CATKIN_DEVEL_PREFIX}/lib/soilbin_twin")

# DEM twin in rviz under Xvfb: screenshot pixel counts (twin_rviz_test.sh); the image is kept
# in ${CMAKE_BINARY_DIR}/test_artefacts/twin_rviz.png. twin_rviz_test writes its synthetic bag.
if(TARGET twin_node)
  add_executable(twin_rviz_test twin_rviz_test.cpp)
  target_link_libraries(twin_rviz_test soilbin_bridge)
  # The python messages: the test reads /twin/metrics and /twin/error_history with rostopic.
  add_dependencies(tests twin_rviz_test twin_node ${PROJECT_NAME}_generate_messages_py)
  if(TARGET soilbin_twin_rviz)
    add_dependencies(tests soilbin_twin_rviz)
  endif()
  add_test(NAME ros.twin_rviz_test
    COMMAND ${_netns} ${CMAKE_CURRENT_SOURCE_DIR}/twin_rviz_test.sh ${_env} $<TARGET_FILE:twin_rviz_test> ${CMAKE_BINARY_DIR})
  set_tests_properties(ros.twin_rviz_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1100
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/test_ros_home/twin_rviz_test")
  # Bad input end to end: bags without the needed topics, scenarios that do not fit, a
  # missing ledger; the node must exit non-zero naming what is missing (twin_bad_input_test.sh).
  add_test(NAME ros.twin_bad_input_test
    COMMAND ${_netns} ${CMAKE_CURRENT_SOURCE_DIR}/twin_bad_input_test.sh ${_env} $<TARGET_FILE:twin_rviz_test>
            $<TARGET_FILE:twin_node> ${CMAKE_BINARY_DIR})
  set_tests_properties(ros.twin_bad_input_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/test_ros_home/twin_bad_input_test")
  # Live replay: the pass played by rosbag on the live topics is replayed after its END event
  # (twin_live_test.sh).
  add_test(NAME ros.twin_live_test
    COMMAND ${_netns} ${CMAKE_CURRENT_SOURCE_DIR}/twin_live_test.sh ${_env} $<TARGET_FILE:twin_rviz_test>
            $<TARGET_FILE:twin_node> ${CMAKE_BINARY_DIR})
  set_tests_properties(ros.twin_live_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 800
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/test_ros_home/twin_live_test")
endif()
