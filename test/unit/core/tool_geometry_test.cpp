// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "soilbin_twin/core/tool_geometry.h"

namespace soilbin_twin::core {
namespace {

// Every directed edge appears once and its reverse once: a closed, consistently oriented surface.
bool closedAndOriented(const TriangleSoup& s) {
  auto key = [](const Eigen::Vector3d& a) {
    return std::to_string(std::llround(a.x() * 1e9)) + "," + std::to_string(std::llround(a.y() * 1e9)) + "," +
           std::to_string(std::llround(a.z() * 1e9));
  };
  std::map<std::pair<std::string, std::string>, int> directed;
  for (const auto& t : s.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{key(t[i]), key(t[(i + 1) % 3])}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    auto rev = directed.find({e.second, e.first});
    if (rev == directed.end() || rev->second != 1) return false;
  }
  return true;
}

TEST(ToolGeometry, EveryToolIsAClosedOutwardSurface) {
  for (const auto& [name, soup] : makeToolMeshes()) {
    EXPECT_TRUE(closedAndOriented(soup)) << name;
    EXPECT_GT(soup.volume(), 0.0) << name;
  }
}

TEST(ToolGeometry, ConesHaveThePapersProjectedAreas) {
  const auto meshes = makeToolMeshes();
  auto projected = [&](const std::string& name, int axis) {
    for (const auto& [n, soup] : meshes) {
      if (n != name) continue;
      double lo = 1e9, hi = -1e9;  // extent across the cone axis
      for (const auto& t : soup.triangles)
        for (const auto& v : t) {
          const int a = (axis + 1) % 3;
          lo = std::min(lo, v[a]);
          hi = std::max(hi, v[a]);
        }
      return M_PI * (hi - lo) * (hi - lo) / 4.0;
    }
    return 0.0;
  };
  EXPECT_NEAR(projected("hp_cone", 0), 3.33e-4, 0.01 * 3.33e-4);  // 3.33 cm² (paper §2.2)
  EXPECT_NEAR(projected("vp_cone", 2), 38.5e-4, 0.01 * 38.5e-4);  // 38.5 cm² (paper §2.9)
  // Pyramid over the inscribed n-gon: (n/2) r² sin(2π/n) h / 3, h = r / tan 30° (60° cone).
  const int segments = ToolDimensions{}.segments;
  for (const auto& [n, soup] : meshes)
    if (n == "hp_cone") {
      const double r = 0.0103, h = r / std::tan(M_PI / 6);
      const double v = 0.5 * segments * r * r * std::sin(2 * M_PI / segments) * h / 3;
      EXPECT_NEAR(soup.volume(), v, 1e-9 * v);
    }
}

TEST(ToolGeometry, ShippedMeshesEqualTheGenerator) {
  // config/tools/*.stl are made by `build/devel/lib/soilbin_twin/make_tool_meshes config/tools`.
  for (const auto& [name, soup] : makeToolMeshes()) {
    std::ifstream in(std::string(SOILBIN_SOURCE_DIR) + "/config/tools/" + name + ".stl");
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str(), toAsciiStl(soup, name)) << name;
  }
}

}  // namespace
}  // namespace soilbin_twin::core
