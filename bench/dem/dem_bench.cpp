// SPDX-License-Identifier: MIT
// DEM benchmark: the reference scene of issue 4 (about 20 000 spheres settled in a
// 0.6 x 0.3 x 0.35 m bin, the paper's soil parameters, dt = 20 % of the Rayleigh step),
// case "bed" (settled bed, no tool) and case "tool" (a 10 x 50 mm tine, 0.15 m deep, pulled
// at 0.5 m/s in +x; the same geometry as bench/dem/liggghts/in.bench_tool, described in
// bench/dem/README.md).
// Prints particle-steps per second, bytes per particle (by part: the MEMORY line) and the
// tool force (mean of 10 samples every 100 steps, as the LIGGGHTS deck's fix ave/time 10 10
// 100).
//
// Usage: dem_bench --scene config/dem/bench_scene.yaml [--cache DIR] [--threads N]
//                  [--steps N] [--case bed|tool] [--force-out FILE] [--count N]
//                  [--bed-xyzr FILE --zsurf Z] [--dt S] [--effect TYPE:KEY=VALUE,...]
// --bed-xyzr starts from a bed written by LIGGGHTS (in.export_bed: "x y z radius" after an
// "ITEM: ATOMS" line), so both engines run the very same bed; contact history starts empty.
// --effect (repeatable) switches a contact effect on for the timed run, on the same bed
// (a cached bed is deposited without it), e.g. rate_dependent_damping:viscosity_pa_s=1.
// --tool-depth M: the tine's lower edge M below the surface (default 0.15).
// --active-region BEHIND,AHEAD (case tool): the active region (simulation.h) follows the
// tine, from BEHIND m behind its back face to AHEAD m ahead of its front face, over the
// full width and height; --wake-margin M (default 0.005) and --refreeze MPS (default 0)
// set its margin and re-freeze speed. The run prints the mean active sphere count.
// --simd-pairs 0: the scalar pair loop instead of the SIMD pair kernel (SimulationConfig::
// simd_pair_kernel; the same state hash, slower).
#include <omp.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "soilbin_twin/dem/bed_builder.h"

using namespace soilbin_twin::dem;

int main(int argc, char** argv) {
  std::string scene_path = "config/dem/bench_scene.yaml", cache = "/tmp/soilbin_dem_bench", which = "tool", force_out;
  std::string xyzr;
  std::vector<EffectSpec> effects;
  double zsurf_arg = 0.32, dt_arg = 0.0, depth = 0.15, region_behind = -1.0, region_ahead = -1.0, wake_margin = 0.005, refreeze = 0.0;
  int threads = 0, count = 0;
  bool simd_pairs = true;
  long steps = 2000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scene") scene_path = v;
    else if (a == "--cache") cache = v;
    else if (a == "--threads") threads = std::atoi(v.c_str());
    else if (a == "--steps") steps = std::atol(v.c_str());
    else if (a == "--case") which = v;
    else if (a == "--force-out") force_out = v;
    else if (a == "--count") count = std::atoi(v.c_str());
    else if (a == "--bed-xyzr") xyzr = v;
    else if (a == "--zsurf") zsurf_arg = std::atof(v.c_str());
    else if (a == "--dt") dt_arg = std::atof(v.c_str());
    else if (a == "--effect") effects.push_back(parseEffectSpec(v));
    else if (a == "--tool-depth") depth = std::atof(v.c_str());
    else if (a == "--active-region") {
      if (std::sscanf(v.c_str(), "%lf,%lf", &region_behind, &region_ahead) != 2 || !(region_behind >= 0) || !(region_ahead >= 0)) {
        std::fprintf(stderr, "--active-region %s: expected BEHIND,AHEAD in metres, both >= 0\n", v.c_str());
        return 2;
      }
    } else if (a == "--wake-margin") wake_margin = std::atof(v.c_str());
    else if (a == "--refreeze") refreeze = std::atof(v.c_str());
    else if (a == "--simd-pairs") simd_pairs = std::atoi(v.c_str()) != 0;
    else { std::fprintf(stderr, "unknown option %s\n", a.c_str()); return 2; }
  }
  try {
    SceneConfig sc = loadSceneConfig(scene_path);
    if (count > 0) sc.bed.particle_count = count;
    if (std::system(("mkdir -p " + cache).c_str()) != 0) throw std::runtime_error("cannot create " + cache);
    BedReport rep;
    const auto t_dep0 = std::chrono::steady_clock::now();
    sc.simulation.threads = threads;
    if (dt_arg > 0 && !xyzr.empty()) sc.simulation.time_step_s = dt_arg;  // e.g. the LIGGGHTS deck's 9.2e-6 s
    std::unique_ptr<Simulation> sim;
    if (xyzr.empty()) {
      sim = loadOrDepositBed(sc, cache, &rep);
      if (!effects.empty() || !simd_pairs) {  // the same bed, continued with the effects on (or the scalar pair loop)
        SceneConfig with = sc;
        with.effects = effects;
        SimulationConfig cfg = sim->config();
        cfg.simd_pair_kernel = simd_pairs;
        auto e = std::make_unique<Simulation>(sc.materials, cfg, with.makeEffects());
        e->loadCheckpoint(bedCachePath(sc, cache), bedConfigKey(sc));
        sim = std::move(e);
      }
    } else {
      sc.simulation.initial_overlap_tolerance_m = 1e-3;  // the imported bed is settled: it overlaps
      sc.simulation.simd_pair_kernel = simd_pairs;
      sc.effects.insert(sc.effects.end(), effects.begin(), effects.end());
      sim = makeSimulation(sc);
      std::ifstream in(xyzr);
      if (!in) throw std::runtime_error(xyzr + ": cannot open");
      std::string line;
      bool atoms = false;
      const int mat = sc.materials.index(sc.bed.particle_material);
      while (std::getline(in, line)) {
        if (line.rfind("ITEM: ATOMS", 0) == 0) { atoms = true; continue; }
        if (!atoms || line.rfind("ITEM:", 0) == 0) { atoms = atoms && line.rfind("ITEM:", 0) != 0; continue; }
        double x, y, z, r;
        if (std::sscanf(line.c_str(), "%lf %lf %lf %lf", &x, &y, &z, &r) == 4) sim->addSphere(Eigen::Vector3d(x, y, z), r, mat);
      }
      if (sim->sphereCount() == 0) throw std::runtime_error(xyzr + ": no atoms read");
      rep = measureBed(*sim, sc.bed);
      rep.surface_height_m = zsurf_arg;  // the LIGGGHTS deck's zsurf, so the tine sits at the same height
    }
    const double t_dep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_dep0).count();
    std::printf("bed: %d spheres, %s in %.1f s wall, settled %d at t = %.3f s, surface %.4f m, bulk density %.1f kg/m^3 "
                "(core %.1f), coordination %.2f, solids density %.0f kg/m^3\n",
                rep.spheres, !xyzr.empty() ? "imported" : rep.from_cache ? "loaded from cache" : "deposited", t_dep, rep.settled, rep.simulated_time_s,
                rep.surface_height_m, rep.bulk_density_kg_per_m3, rep.core_bulk_density_kg_per_m3, rep.coordination_number,
                sc.materials.material(sc.materials.index(sc.bed.particle_material)).density_kg_per_m3);
    const double dt = sim->timeStep();
    int mesh = -1;
    const double zsurf = rep.surface_height_m, xtool = 0.10, ylo = 0.125, vtool = 0.5;
    const double rmax = sc.bed.radius_max_m;
    if (which == "tool") {
      const double zb = zsurf - depth;
      const int removed = sim->removeSpheres([&](const Eigen::Vector3d& p, double) {
        return p.x() > xtool - rmax && p.x() < xtool + 0.01 + rmax && p.y() > ylo - rmax && p.y() < ylo + 0.05 + rmax && p.z() > zb - rmax;
      });
      BodyKinematics k;
      k.position = Eigen::Vector3d(xtool, ylo, zb);
      mesh = sim->addMesh(TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.05, 0.30)),
                          sc.materials.index(sc.bed.wall_material), k);
      const double t0 = sim->time();
      sim->setMeshMotion(mesh, [k, t0, vtool](double t) {
        BodyKinematics q = k;
        q.velocity = Eigen::Vector3d(vtool, 0, 0);
        q.position.x() += vtool * (t - t0);
        return q;
      });
      std::printf("tool: tine 10 x 50 mm, lower edge %.4f m (%.2f m below the surface), %d spheres removed, %d left\n", zb, depth,
                  removed, sim->sphereCount());
      if (region_behind >= 0) {
        ActiveRegion a;
        a.enabled = true;
        a.follow_mesh = mesh;
        a.box_min_m = Eigen::Vector3d(-region_behind, -10.0, -10.0);
        a.box_max_m = Eigen::Vector3d(0.01 + region_ahead, 10.0, 10.0);
        a.wake_margin_m = wake_margin;
        a.refreeze_below_speed_mps = refreeze;
        sim->setActiveRegion(a);
        std::printf("active region: %.3f m behind to %.3f m ahead of the tine, margin %.4f m, re-freeze below %.4g m/s\n",
                    region_behind, region_ahead, wake_margin, refreeze);
      }
    } else if (which != "bed") {
      throw std::invalid_argument("--case must be bed or tool");
    }
    std::FILE* fo = force_out.empty() ? nullptr : std::fopen(force_out.c_str(), "w");
    if (fo) std::fprintf(fo, "# t_s x_tool_m fx_n fy_n fz_n (mean of 10 samples every 10 steps, every 100 steps)\n");
    sim->step(1);  // neighbour list and first contacts outside the timing
    const double t_start = sim->time();
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    int nacc = 0;
    double sum_fx = 0, sum_fz = 0, sum_f = 0;
    int nwin = 0;
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const auto r0 = sim->stats().neighbor_rebuilds;
    double active_sum = 0.0;
    for (long s = 1; s <= steps; ++s) {
      sim->step(1);
      active_sum += static_cast<double>(sim->stats().active_spheres);
      if (mesh >= 0 && s % 10 == 0) {
        acc += sim->meshForce(mesh);
        ++nacc;
      }
      if (mesh >= 0 && s % 100 == 0) {
        const Eigen::Vector3d f = acc / std::max(1, nacc);
        const double t = sim->time() - t_start;
        if (fo) std::fprintf(fo, "%.7g %.6g %.6g %.6g %.6g\n", t, sim->meshKinematics(mesh).position.x(), f.x(), f.y(), f.z());
        if (t >= 0.09 && t <= 0.18) { sum_fx += f.x(); sum_fz += f.z(); sum_f += f.norm(); ++nwin; }
        acc.setZero();
        nacc = 0;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (fo) std::fclose(fo);
    const double ps = static_cast<double>(sim->sphereCount()) * steps / wall;
    std::string effect_names;
    for (const auto& e : effects) effect_names += (effect_names.empty() ? "" : ",") + e.type;
    if (effect_names.empty()) effect_names = "none";
    std::printf("RESULT case=%s threads=%d spheres=%d steps=%ld dt=%.5g wall_s=%.3f psteps_per_s=%.4g bytes_per_particle=%.0f "
                "rebuilds=%lld contacts_per_particle=%.2f list_entries_per_particle=%.2f cpu_s=%.3f psteps_per_cpu_s=%.4g "
                "state_hash=%016llx effects=%s mean_active_spheres=%.0f\n",
                which.c_str(), threads > 0 ? threads : omp_get_max_threads(), sim->sphereCount(), steps, dt, wall, ps,
                sim->bytesPerSphere(), static_cast<long long>(sim->stats().neighbor_rebuilds - r0),
                static_cast<double>(sim->stats().touching_pairs) / sim->sphereCount(),
                static_cast<double>(sim->stats().list_entries) / sim->sphereCount(), cpu,
                static_cast<double>(sim->sphereCount()) * steps / cpu,
                static_cast<unsigned long long>(sim->stateHash()), effect_names.c_str(), active_sum / std::max(1L, steps));
    const Simulation::MemoryAccount mem = sim->memoryAccount();
    std::printf("MEMORY bytes_per_particle=%.0f sphere_arrays=%.0f thread_accumulators=%.0f pair_history=%.0f "
                "geometry_history=%.0f neighbour_list=%.0f other=%.0f\n",
                mem.total(), mem.sphere_arrays, mem.thread_accumulators, mem.pair_history, mem.geometry_history,
                mem.neighbour_list, mem.other);
    if (mesh >= 0) {
      if (nwin > 0)
        std::printf("TOOLFORCE engine=soilbin window_s=0.09-0.18 mean_fx_n=%.1f mean_fz_n=%.1f mean_abs_f_n=%.1f samples=%d\n",
                    sum_fx / nwin, sum_fz / nwin, sum_f / nwin, nwin);
      else
        std::printf("TOOLFORCE engine=soilbin window_s=0.09-0.18 not reached (%.3f s simulated); last force %.1f %.1f %.1f N\n",
                    sim->time() - t_start, sim->meshForce(mesh).x(), sim->meshForce(mesh).y(), sim->meshForce(mesh).z());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
