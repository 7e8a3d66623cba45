// SPDX-License-Identifier: MIT
// As runNode(), and exits non-zero when the replay fails after the start (a throwing
// constructor already does: "[FATAL] twin: <what is missing>", exit 1).
#include <cstdio>
#include <exception>

#include "soilbin_twin/bridge/twin_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "twin");
  try {
    soilbin_twin::bridge::TwinNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
    if (node.failed()) {
      std::fprintf(stderr, "[FATAL] twin: the replay failed (see the log above)\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[FATAL] twin: %s\n", e.what());
    return 1;
  }
  return 0;
}
