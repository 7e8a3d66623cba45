// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>

#include "soilbin_twin/dem/materials.h"
#include "soilbin_twin/dem/simulation.h"

namespace soilbin_twin::dem::test {

constexpr double kPi = 3.14159265358979323846;

/// Paper soil (Table 1) and the wall/tool material; pairs from Table 2 unless overridden.
inline MaterialTable paperTable(double soil_density = 2900.0, PairParameters pp = PairParameters{0.6, 0.49, 0.39, 0.5, 0.85, 4.0e5},
                                PairParameters pw = PairParameters{0.6, 0.7, 0.6, 0.5, 0.85, 4.0e5}) {
  MaterialTable t;
  Material soil{"sandy_soil", soil_density, 2.1e9, 7.5e8, 0.4, 1.0e7};
  Material wall{"wall_and_tools", 2500.0, 2.5e8, 1.0e8, 0.25};
  t.addMaterial(soil);
  t.addMaterial(wall);
  t.setPair(0, 0, pp);
  t.setPair(0, 1, pw);
  return t;
}

/// Pair without friction, rolling, damping or cohesion: the bare hysteretic spring.
inline PairParameters bare(double e) { return PairParameters{e, 0.0, 0.0, 0.0, 0.85, 0.0}; }

inline SimulationConfig noGravity(double dt) {
  SimulationConfig c;
  c.gravity_m_per_s2.setZero();
  c.time_step_s = dt;
  c.threads = 1;
  return c;
}

inline double sphereMass(double rho, double r) { return rho * 4.0 / 3.0 * kPi * r * r * r; }

}  // namespace soilbin_twin::dem::test
