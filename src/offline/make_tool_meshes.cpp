// SPDX-License-Identifier: MIT
// make_tool_meshes OUT_DIR: write the paper's tools (core/tool_geometry.h) as ASCII STL,
// OUT_DIR/<name>.stl; the package ships them in config/tools/ for rviz (package://) and the DEM.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "soilbin_twin/core/tool_geometry.h"

int main(int argc, char** argv) {
  std::string out_dir;
  CLI::App app{"make_tool_meshes: write the paper's tool meshes (HP cone 60 deg, 20.6 mm, with rod and tine; sweep; "
               "VP cone 38.5 cm2 with rod) as ASCII STL files OUT_DIR/<name>.stl, in metres",
               "make_tool_meshes"};
  app.add_option("out_dir", out_dir, "existing folder to write the STL files into (config/tools for the shipped ones)")
      ->required()->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (const auto& [name, soup] : soilbin_twin::core::makeToolMeshes()) {
    const std::string path = out_dir + "/" + name + ".stl";
    std::ofstream f(path);
    f << soilbin_twin::core::toAsciiStl(soup, name);
    if (!f) {
      std::cerr << "make_tool_meshes: cannot write " << path << "\n";
      return 1;
    }
  }
  return 0;
}
