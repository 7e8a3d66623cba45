// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/run_node.h"
#include "soilbin_twin/bridge/twin_node.h"

int main(int argc, char** argv) {
  return soilbin_twin::bridge::runNode<soilbin_twin::bridge::TwinNode>(argc, argv, "twin");
}
