<?xml version="1.0"?>
<package format="3">
  <name>soilbin_twin</name>
  <version>0.1.0</version>
  <description>
    Soil-bin measurement chain (LCM cart DAQ, strain-gauge, IMU and cart drivers, rosbag
    record and replay), IMU trajectory fusion and a DEM digital twin that replays a pass,
    compares it with the measurement and diagnoses the missing physical effect.
  </description>
  <maintainer email="dev@soilbin.invalid">soilbin_twin developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>lcm</depend>
  <depend>rviz</depend>
  <depend>pluginlib</depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <rviz plugin="${prefix}/plugin_description.xml"/>
  </export>
</package>
