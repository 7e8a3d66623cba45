// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/time_step.h"

#include <cmath>
#include <sstream>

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

void checkContactTimeStep(double dt, double min_steps, double k, double m_star, const std::string& what) {
  constexpr double kPi = 3.14159265358979323846;
  const double period = kPi * springCriticalTimeStep(m_star, k);
  if (!(dt * min_steps > period)) return;
  auto fmt = [](double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  };
  throw UnstableTimeStepError("time step " + fmt(dt) + " s refused: " + what + " has stiffness k = " + fmt(k) +
                              " N/m and m* = " + fmt(m_star) + " kg, oscillation period 2 pi sqrt(m*/k) = " +
                              fmt(period) + " s, i.e. " + fmt(period / dt) +
                              " steps per period, fewer than min_steps_per_contact_period = " + fmt(min_steps) +
                              "; the largest accepted step is " + fmt(period / min_steps) + " s");
}

}  // namespace soilbin_twin::dem
