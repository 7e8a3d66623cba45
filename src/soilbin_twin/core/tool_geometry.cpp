// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/tool_geometry.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Geometry>

namespace soilbin_twin::core {
namespace {

using V = Eigen::Vector3d;

void tri(TriangleSoup& s, const V& a, const V& b, const V& c) { s.triangles.push_back({a, b, c}); }

/// Frame with unit axis `axis`; u, w complete it.
void basis(const V& axis, V& u, V& w) {
  u = (std::fabs(axis.z()) < 0.9 ? V::UnitZ() : V::UnitX()).cross(axis).normalized();
  w = axis.cross(u);
}

/// Cone with its apex at `apex`, axis from the apex towards the base, closed by the base disk.
TriangleSoup cone(const V& apex, const V& axis, double base_radius, double height, int n) {
  TriangleSoup s;
  V u, w;
  basis(axis, u, w);
  const V centre = apex + height * axis;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const V p0 = centre + base_radius * (std::cos(a0) * u + std::sin(a0) * w);
    const V p1 = centre + base_radius * (std::cos(a1) * u + std::sin(a1) * w);
    tri(s, apex, p1, p0);    // mantle, normal outward
    tri(s, centre, p0, p1);  // base disk, normal along +axis
  }
  return s;
}

/// Closed cylinder from `a` to `b`.
TriangleSoup cylinder(const V& a, const V& b, double radius, int n) {
  TriangleSoup s;
  const V axis = (b - a).normalized();
  V u, w;
  basis(axis, u, w);
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const V r0 = radius * (std::cos(a0) * u + std::sin(a0) * w), r1 = radius * (std::cos(a1) * u + std::sin(a1) * w);
    tri(s, a + r0, a + r1, b + r1);
    tri(s, a + r0, b + r1, b + r0);
    tri(s, a, a + r1, a + r0);  // cap at a, normal −axis
    tri(s, b, b + r0, b + r1);  // cap at b, normal +axis
  }
  return s;
}

/// Box with 8 corners given as c[bits] with bit0 = +x side, bit1 = +y, bit2 = +z.
TriangleSoup hexahedron(const std::array<V, 8>& c) {
  TriangleSoup s;
  auto quad = [&](int a, int b, int cc, int d) {
    tri(s, c[a], c[b], c[cc]);
    tri(s, c[a], c[cc], c[d]);
  };
  quad(0, 2, 3, 1);  // bottom (−z)
  quad(4, 5, 7, 6);  // top (+z)
  quad(0, 1, 5, 4);  // −y
  quad(2, 6, 7, 3);  // +y
  quad(0, 4, 6, 2);  // −x
  quad(1, 3, 7, 5);  // +x
  return s;
}

TriangleSoup box(const V& lo, const V& hi) {
  std::array<V, 8> c;
  for (int k = 0; k < 8; ++k) c[k] = V(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  return hexahedron(c);
}

}  // namespace

void TriangleSoup::append(const TriangleSoup& other) {
  triangles.insert(triangles.end(), other.triangles.begin(), other.triangles.end());
}

double TriangleSoup::volume() const {
  double v = 0.0;
  for (const auto& t : triangles) v += t[0].dot(t[1].cross(t[2])) / 6.0;
  return v;
}

namespace {
/// Sweep: V blade (a chevron plate) of span `width_m`, tip at the origin, wings swept back
/// symmetric in y, plus a shank on top of its middle.
TriangleSoup sweepSoup(const ToolDimensions& d, double width_m) {
  const double half = width_m / 2, back = half * std::tan(d.sweep_wing_sweepback_deg * M_PI / 180.0);
  const double t = d.sweep_blade_thickness_m, c = d.sweep_wing_chord_m;
  // Outline counter-clockwise seen from +z; the notch (−c, 0) sees every other corner.
  const std::array<V, 6> outline = {V(0, 0, 0),         V(-back, half, 0), V(-back - c, half, 0),
                                    V(-c, 0, 0),         V(-back - c, -half, 0), V(-back, -half, 0)};
  TriangleSoup sweep;
  const V up(0, 0, t);
  for (int i = 0; i < 6; ++i) {
    const V& a = outline[i];
    const V& b = outline[(i + 1) % 6];
    tri(sweep, a, b, b + up);  // side walls
    tri(sweep, a, b + up, a + up);
    if (i != 2 && i != 3) {  // fan from the notch (index 3) over the other edges
      tri(sweep, outline[3], b, a);                // bottom, normal −z
      tri(sweep, outline[3] + up, a + up, b + up);  // top, normal +z
    }
  }
  sweep.append(box(V(-c + 0.005, -d.sweep_shank_width_m / 2, t),
                   V(-c + 0.005 + d.sweep_shank_length_m, d.sweep_shank_width_m / 2, t + d.sweep_shank_height_m)));
  return sweep;
}
}  // namespace

std::vector<std::pair<std::string, TriangleSoup>> makeToolMeshes(const ToolDimensions& d) {
  std::vector<std::pair<std::string, TriangleSoup>> out;
  const int n = d.segments;
  // HP: tip at the origin pointing +x; base at x = −h.
  const double hp_r = d.hp_cone_base_diameter_m / 2;
  const double hp_h = hp_r / std::tan(d.hp_cone_angle_deg / 2 * M_PI / 180.0);
  out.emplace_back("hp_cone", cone(V::Zero(), -V::UnitX(), hp_r, hp_h, n));
  TriangleSoup hp_body = cylinder(V(-hp_h, 0, 0), V(-hp_h - d.hp_rod_length_m, 0, 0), d.hp_rod_diameter_m / 2, n);
  const double front = -hp_h - d.hp_rod_length_m;
  hp_body.append(box(V(front - d.hp_body_length_m, -d.hp_body_width_m / 2, -0.03),
                     V(front, d.hp_body_width_m / 2, -0.03 + d.hp_body_height_m)));
  out.emplace_back("hp_body", hp_body);
  out.emplace_back("sweep", sweepSoup(d, d.sweep_width_m));
  out.emplace_back("sweep_small", sweepSoup(d, d.sweep_small_width_m));
  // VP: tip at the origin pointing −z; rod above the base.
  const double vp_r = d.vp_cone_base_diameter_m / 2;
  const double vp_h = vp_r / std::tan(d.vp_cone_angle_deg / 2 * M_PI / 180.0);
  out.emplace_back("vp_cone", cone(V::Zero(), V::UnitZ(), vp_r, vp_h, n));
  out.emplace_back("vp_rod", cylinder(V(0, 0, vp_h), V(0, 0, vp_h + d.vp_rod_length_m), d.vp_rod_diameter_m / 2, n));
  return out;
}

std::string toAsciiStl(const TriangleSoup& soup, const std::string& name) {
  std::ostringstream s;
  char buf[160];
  s << "solid " << name << "\n";
  for (const auto& t : soup.triangles) {
    Eigen::Vector3d nrm = (t[1] - t[0]).cross(t[2] - t[0]);
    if (nrm.norm() > 0) nrm.normalize();
    std::snprintf(buf, sizeof(buf), "  facet normal %.9g %.9g %.9g\n", nrm.x(), nrm.y(), nrm.z());
    s << buf << "    outer loop\n";
    for (const auto& v : t) {
      std::snprintf(buf, sizeof(buf), "      vertex %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
      s << buf;
    }
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid " << name << "\n";
  return s.str();
}

}  // namespace soilbin_twin::core
