// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace soilbin_twin::dem {

/// Rayleigh time step as EDEM computes it (EDEM help "Estimate Simulation Time";
/// docs/PHYSICS.md §2): T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) [s], with R the smallest
/// (element-)sphere radius [m], rho the density [kg/m^3], G the shear modulus [Pa], nu the
/// Poisson ratio. Example: R = 7 mm, rho = 2900, G = 7.5e8, nu = 0.4 gives 4.59e-5 s.
double rayleighTimeStep(double radius_m, double density_kg_per_m3, double shear_modulus_pa,
                        double poisson_ratio);

/// Stability bound of the explicit integrator for an undamped spring k [N/m] between
/// masses with reduced mass m* [kg]: dt_c = 2 sqrt(m* / k) [s] (the period is pi dt_c).
double springCriticalTimeStep(double m_star_kg, double stiffness_n_per_m);

/// Thrown when a time step is refused; the message holds the numbers that decided it.
class UnstableTimeStepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The engine's stiffness check of one contact kind: throws UnstableTimeStepError naming
/// `what` and the numbers unless the step dt [s] resolves the oscillation period
/// 2 pi sqrt(m*/k) = pi springCriticalTimeStep() of its stiffest spring k [N/m] with
/// reduced mass m* [kg] in at least `min_steps_per_period` steps.
void checkContactTimeStep(double dt, double min_steps_per_period, double stiffness_n_per_m, double m_star_kg,
                          const std::string& what);

}  // namespace soilbin_twin::dem
