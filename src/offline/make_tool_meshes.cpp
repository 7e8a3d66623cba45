// SPDX-License-Identifier: MIT
// make_tool_meshes OUT_DIR: write the paper's tools (core/tool_geometry.h) as ASCII STL,
// OUT_DIR/<name>.stl; the package ships them in meshes/ for rviz (package://) and the DEM.
#include <fstream>
#include <iostream>

#include "soilbin_twin/core/tool_geometry.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_tool_meshes OUT_DIR\n";
    return 2;
  }
  for (const auto& [name, soup] : soilbin_twin::core::makeToolMeshes()) {
    const std::string path = std::string(argv[1]) + "/" + name + ".stl";
    std::ofstream f(path);
    f << soilbin_twin::core::toAsciiStl(soup, name);
    if (!f) {
      std::cerr << "make_tool_meshes: cannot write " << path << "\n";
      return 1;
    }
  }
  return 0;
}
