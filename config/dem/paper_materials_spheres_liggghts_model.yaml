# SPDX-License-Identifier: MIT
# The paper's materials (Table 1) and pairs (Table 2) mapped the way the LIGGGHTS decks of
# bench/dem/liggghts/in.materials model them, for the tool-force comparison of
# bench/dem/run.sh (scene bench_scene_liggghts_model.yaml): no particle-wall cohesion
# (cohesionEnergyDensity 0 for walls there). Everything else is paper_materials_spheres.yaml.
# Numbers are written 2.1e+9 / 1.0e-5 style: rosparam's YAML 1.1 reads 2.1e9 as text.
dem:
  materials:
    # density_kg_per_m3: solids density (0, inf); youngs_modulus_pa and shear_modulus_pa
    # (0, inf) enter only the Rayleigh time step; poisson_ratio [0, 0.5);
    # yield_strength_pa (0, inf), optional: K1 = 5 R* min(Y1, Y2) of the hysteretic spring.
    sandy_soil: {density_kg_per_m3: 2.9e+3, youngs_modulus_pa: 2.1e+9, shear_modulus_pa: 7.5e+8,
                 poisson_ratio: 0.4, yield_strength_pa: 1.0e+7}
    displacement_sensor: {density_kg_per_m3: 2.5e+3, youngs_modulus_pa: 1.875e+8, shear_modulus_pa: 7.5e+7,
                          poisson_ratio: 0.25, yield_strength_pa: 5.35e+5}
    wall_and_tools: {density_kg_per_m3: 2.5e+3, youngs_modulus_pa: 2.5e+8, shear_modulus_pa: 1.0e+8,
                     poisson_ratio: 0.25}
  pairs:
    # restitution (0, 1]; static_friction, rolling_friction [0, inf); damping_factor [0, 1]
    # (fraction of critical tangential damping); stiffness_factor (0, inf) (k_t / K1);
    # cohesion_energy_density_j_per_m3 [0, inf) (linear cohesion F = k A).
    - {material_a: sandy_soil, material_b: sandy_soil, restitution: 0.6, static_friction: 0.49,
       rolling_friction: 0.39, damping_factor: 0.5, stiffness_factor: 0.85,
       cohesion_energy_density_j_per_m3: 4.0e+5}
    - {material_a: sandy_soil, material_b: displacement_sensor, restitution: 0.1, static_friction: 0.5,
       rolling_friction: 0.01, damping_factor: 0.5, stiffness_factor: 0.85,
       cohesion_energy_density_j_per_m3: 8.0e+3}
    - {material_a: sandy_soil, material_b: wall_and_tools, restitution: 0.6, static_friction: 0.7,
       rolling_friction: 0.6, damping_factor: 0.5, stiffness_factor: 0.85,
       cohesion_energy_density_j_per_m3: 0.0}
    - {material_a: displacement_sensor, material_b: wall_and_tools, restitution: 0.1, static_friction: 0.5,
       rolling_friction: 0.01, damping_factor: 0.5, stiffness_factor: 0.85,
       cohesion_energy_density_j_per_m3: 8.0e+3}
