// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/time_step.h"

#include <cmath>

namespace soilbin_twin::dem {

double rayleighTimeStep(double r, double rho, double g, double nu) {
  if (!(r > 0 && rho > 0 && g > 0 && nu >= 0 && nu < 0.5))
    throw std::invalid_argument("rayleighTimeStep: needs radius, density, shear modulus > 0 and "
                                "Poisson ratio in [0, 0.5)");
  constexpr double kPi = 3.14159265358979323846;
  return kPi * r * std::sqrt(rho / g) / (0.1631 * nu + 0.8766);
}

double springCriticalTimeStep(double m_star, double k) {
  if (!(m_star > 0 && k > 0)) throw std::invalid_argument("springCriticalTimeStep: needs m* > 0 and k > 0");
  return 2.0 * std::sqrt(m_star / k);
}

}  // namespace soilbin_twin::dem
