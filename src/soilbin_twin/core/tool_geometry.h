// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace soilbin_twin::core {

/// A closed triangle surface (outward normals by the right-hand rule) [m].
struct TriangleSoup {
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  void append(const TriangleSoup& other);
  /// Signed volume by the divergence theorem [m³] (> 0 for a closed, outward surface).
  double volume() const;
};

/// Tool geometry of the paper, parametric (paper §2.2, §2.4, §2.9 and Fig. 8). Each tool
/// frame has x along the direction of travel (REP-103), z up; for the HP and the VP the
/// origin is the cone tip, for the sweep the tip of the V at the blade's lower face.
struct ToolDimensions {
  // Horizontal penetrometer: 60° cone, base Ø 20.6 mm (3.33 cm²), pointing +x, on a rod
  // that holds it ahead of the body (tine).
  double hp_cone_base_diameter_m = 0.0206;
  double hp_cone_angle_deg = 60.0;
  double hp_rod_diameter_m = 0.012;
  double hp_rod_length_m = 0.25;       ///< cone base to the body's front face
  double hp_body_width_m = 0.02;       ///< tine thickness (y)
  double hp_body_length_m = 0.06;      ///< tine chord (x)
  double hp_body_height_m = 0.45;      ///< from 0.03 m below the cone axis upwards
  // Sweep: symmetric V blade on a shank (dimensions assumed; Fig. 3b is not in the text).
  double sweep_width_m = 0.30;
  /// The same sweep with a narrower span for the small test/demo beds (sweep_small.stl):
  /// the 0.3 m blade does not fit a bed of a few thousand spheres.
  double sweep_small_width_m = 0.08;
  double sweep_wing_sweepback_deg = 35.0;  ///< wing edge behind the y axis
  double sweep_wing_chord_m = 0.06;
  double sweep_blade_thickness_m = 0.006;
  double sweep_shank_width_m = 0.02;
  double sweep_shank_length_m = 0.04;
  double sweep_shank_height_m = 0.45;
  // Vertical penetrometer of the simulation: 60° cone, 38.5 cm² (paper §2.9), pointing −z.
  double vp_cone_base_diameter_m = 0.0700;
  double vp_cone_angle_deg = 60.0;
  double vp_rod_diameter_m = 0.02;
  double vp_rod_length_m = 0.55;
  int segments = 12;                   ///< facets around each cone and rod (coarser than a particle: see README)
};

/// The meshes of one scenario: name → surface. Names: hp_cone, hp_body, sweep, sweep_small,
/// vp_cone, vp_rod.
std::vector<std::pair<std::string, TriangleSoup>> makeToolMeshes(const ToolDimensions& d = {});

/// ASCII STL text of a surface (`solid <name>` ... `endsolid <name>`), 9 significant digits.
std::string toAsciiStl(const TriangleSoup& soup, const std::string& name);

}  // namespace soilbin_twin::core
