// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>

#include <cstdio>
#include <exception>

namespace soilbin_twin::bridge {

/// main() of every node: init, build the node class (which throws on any config error,
/// so a node refuses to start rather than run with a bad setting), spin, shut down.
template <class Node>
int runNode(int argc, char** argv, const char* name, int spinner_threads = 2) {
  ros::init(argc, argv, name);
  try {
    Node node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(spinner_threads);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    // stderr directly: once the node's handles are gone rosconsole may already be closed.
    std::fprintf(stderr, "[FATAL] %s: %s\n", name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace soilbin_twin::bridge
