# SPDX-License-Identifier: MIT
# catkin, ROS messages and services. Included before the core libraries so that
# catkin_package() precedes every target.
include_guard(GLOBAL)
set(SOILBIN_CATKIN_COMPONENTS roscpp std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs
  visualization_msgs diagnostic_msgs tf2 tf2_ros tf2_geometry_msgs rosbag topic_tools
  message_generation)
find_package(catkin REQUIRED COMPONENTS ${SOILBIN_CATKIN_COMPONENTS})
add_message_files(DIRECTORY msg FILES CartState.msg PenetrationResistance.msg RunEvent.msg
  GaugeRaw.msg ImuRaw.msg Metric.msg MetricArray.msg)
add_service_files(DIRECTORY msg/srv FILES RunPass.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
catkin_package(CATKIN_DEPENDS roscpp std_msgs geometry_msgs sensor_msgs nav_msgs
  visualization_msgs diagnostic_msgs message_runtime)
