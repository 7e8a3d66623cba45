// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/imu_driver_node.h"
#include "soilbin_twin/bridge/run_node.h"

int main(int argc, char** argv) {
  return soilbin_twin::bridge::runNode<soilbin_twin::bridge::ImuDriverNode>(argc, argv, "imu_driver");
}
