// SPDX-License-Identifier: MIT
// docs/STYLE.md §1: core libraries never include ROS headers. This test reads every source
// of the core areas and fails on any ROS, tf2, rosbag, message, XmlRpc include or
// ROS_* logging macro.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

/// A line a core source must not contain: a ROS include or a ROS_* logging macro.
const std::regex& forbiddenInCore() {
  static const std::regex r(
      R"(^\s*#\s*include\s*[<"](ros/|rosbag/|tf2|tf2_ros/|tf/|XmlRpc|actionlib|pluginlib|rviz|nodelet|[a-z_]+_msgs/|[a-z_]+_srvs/|soilbin_twin/[A-Z]))"
      R"(|\bROS_(INFO|WARN|ERROR|DEBUG|FATAL)\b)");
  return r;
}

TEST(Layering, CoreSourcesIncludeNoRosHeaders) {
  namespace fs = std::filesystem;
  const std::regex& forbidden = forbiddenInCore();
  int files = 0;
  std::string offenders;
  for (const char* area : {"core", "sensors", "drivers", "fusion", "dem", "compare", "twin"}) {
    const fs::path dir = fs::path(SOILBIN_SOURCE_DIR) / "src/soilbin_twin" / area;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const auto ext = e.path().extension();
      if (ext != ".h" && ext != ".hpp" && ext != ".cpp" && ext != ".cc") continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        if (std::regex_search(line, forbidden))
          offenders += e.path().string() + ":" + std::to_string(n) + ": " + line + "\n";
      }
    }
  }
  EXPECT_GT(files, 5);
  EXPECT_TRUE(offenders.empty()) << "core sources must not use ROS:\n" << offenders;
}

TEST(Layering, ThePatternCatchesRosIncludes) {
  // The check itself must be able to fail: the same pattern as above.
  const std::regex& forbidden = forbiddenInCore();
  EXPECT_TRUE(std::regex_search("#include <ros/ros.h>", forbidden));
  EXPECT_TRUE(std::regex_search("  #include \"sensor_msgs/Imu.h\"", forbidden));
  EXPECT_TRUE(std::regex_search("#include <soilbin_twin/RunEvent.h>", forbidden));  // generated ROS message
  EXPECT_TRUE(std::regex_search("  ROS_WARN(\"x\");", forbidden));
  EXPECT_FALSE(std::regex_search("#include <Eigen/Core>", forbidden));
  EXPECT_FALSE(std::regex_search("#include \"soilbin_twin/core/truth_run.h\"", forbidden));
}

}  // namespace
