// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/bed_builder.h"

#include <omp.h>

#include "soilbin_twin/dem/time_step.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include <unistd.h>

namespace soilbin_twin::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// splitmix64: small, portable, fully specified generator (std distributions are not
/// specified bit-exactly across standard libraries).
struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

double meanSphereVolume(const BedConfig& b) {
  // E[r^3] for r uniform in [a, b]: (b^4 - a^4) / (4 (b - a)).
  const double a = b.radius_min_m, c = b.radius_max_m;
  const double er3 = c > a ? (std::pow(c, 4) - std::pow(a, 4)) / (4.0 * (c - a)) : a * a * a;
  return 4.0 / 3.0 * kPi * er3;
}

/// Inserts `count` bodies at random, non-overlapping positions (random sequential
/// addition, like LIGGGHTS insert/pack) in the column x, y in [lo, hi] from z0 upwards, at a
/// solid fraction of about 0.3, each with a small random velocity so that bodies do not
/// fall in step. Existing spheres are respected.
int insertRandom(const SceneConfig& sc, Simulation& sim, int count, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 double z0, Rng& rng) {
  const auto& b = sc.bed;
  const int mat = sim.materials().index(b.particle_material);
  const bool clumps = b.particle_shape == "paper_clump";
  const ClumpTemplate tpl = clumps ? ClumpTemplate::paperSoilClump(sim.materials().material(mat).density_kg_per_m3) : ClumpTemplate();
  double extent = b.radius_max_m;  // bounding radius of one body
  if (clumps)
    for (const auto& s : tpl.spheres()) extent = std::max(extent, s.offset_m.norm() + s.radius_m);
  const double body_volume = clumps ? tpl.unionVolume() : meanSphereVolume(b);
  const double ax = hi.x() - lo.x() - 2 * extent, ay = hi.y() - lo.y() - 2 * extent;
  if (!(ax > 0 && ay > 0)) throw std::invalid_argument("insertion region narrower than one particle");
  double height = count * body_volume / (ax * ay * 0.3) + 2 * extent;
  const double cell = 2.0 * extent;
  auto key = [&](const Eigen::Vector3d& p) {
    const int64_t ix = static_cast<int64_t>(std::floor(p.x() / cell)), iy = static_cast<int64_t>(std::floor(p.y() / cell)),
                  iz = static_cast<int64_t>(std::floor(p.z() / cell));
    return (ix * 73856093) ^ (iy * 19349663) ^ (iz * 83492791);
  };
  std::unordered_map<int64_t, std::vector<std::pair<Eigen::Vector3d, double>>> grid;
  for (int i = 0; i < sim.sphereCount(); ++i) {
    const auto& p = sim.positions()[i];
    if (p.z() > z0 - 2 * extent && p.x() > lo.x() - 2 * extent && p.x() < hi.x() + 2 * extent) grid[key(p)].push_back({p, sim.radii()[i]});
  }
  auto free = [&](const Eigen::Vector3d& p, double rad) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(key(p + cell * Eigen::Vector3d(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (const auto& q : it->second)
            if ((q.first - p).norm() < rad + q.second + 1e-4) return false;
        }
    return true;
  };
  int placed = 0;
  int failures = 0;
  while (placed < count) {
    const double rad = clumps ? extent : rng.uniform(b.radius_min_m, b.radius_max_m);
    const Eigen::Vector3d p(rng.uniform(lo.x() + extent, hi.x() - extent), rng.uniform(lo.y() + extent, hi.y() - extent),
                            rng.uniform(z0 + extent, z0 + extent + height));
    if (!free(p, extent)) {
      if (++failures > 200) { height *= 1.1; failures = 0; }
      continue;
    }
    failures = 0;
    const Eigen::Vector3d vel(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.2, 0.0));
    if (clumps) {
      // random orientation from a uniform unit quaternion (Shoemake 1992)
      const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
      Eigen::Quaterniond q(std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
                           std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = q.normalized().toRotationMatrix();
      T.translation() = p;
      sim.addClump(tpl, mat, T, vel);
    } else {
      sim.addSphere(p, rad, mat, vel);
    }
    grid[key(p)].push_back({p, extent});
    ++placed;
  }
  return placed;
}

void settle(const SceneConfig& sc, Simulation& sim, double fall_height, BedReport& rep) {
  const auto& b = sc.bed;
  const double dt = sim.timeStep();
  const double g = std::max(1e-9, sc.simulation.gravity_m_per_s2.norm());
  const double t_fall = std::sqrt(2.0 * std::max(0.0, fall_height) / g);
  const double t0 = sim.time();
  const int64_t chunk = std::max<int64_t>(1, static_cast<int64_t>(std::llround(b.settle_check_interval_s / dt)));
  rep.settled = false;
  while (sim.time() - t0 < b.settle_max_time_s) {
    sim.step(chunk);
    if (sim.time() - t0 >= t_fall && sim.maxSpeed() < b.settle_max_speed_mps) {
      rep.settled = true;
      break;
    }
  }
}

std::string hex(uint64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(k));
  return buf;
}

}  // namespace

namespace {

/// The scene's step: time_step_s if given, else the fraction of the Rayleigh step of the
/// smallest radius the bed can hold (radius_min_m), so that the step does not drift when
/// particles are added or removed later.
SimulationConfig sceneConfig(const SceneConfig& sc, double factor) {
  SimulationConfig cfg = sc.simulation;
  cfg.time_step_s = sceneTimeStep(sc) * factor;
  return cfg;
}

}  // namespace

double sceneTimeStep(const SceneConfig& sc) {
  if (sc.simulation.time_step_s > 0) return sc.simulation.time_step_s;
  const auto& m = sc.materials.material(sc.materials.index(sc.bed.particle_material));
  return sc.simulation.time_step_fraction_of_rayleigh *
         rayleighTimeStep(sc.bed.radius_min_m, m.density_kg_per_m3, m.shear_modulus_pa, m.poisson_ratio);
}

int resolvedThreads(const SimulationConfig& config) { return config.threads > 0 ? config.threads : omp_get_max_threads(); }

int sceneThreads(const SceneConfig& sc) {
  if (sc.simulation.threads > 0) return sc.simulation.threads;
  return std::max(1, std::min(omp_get_max_threads(), bedParticleCount(sc.bed) / kMinSpheresPerThread));
}

int bedParticleCount(const BedConfig& b) {
  if (b.particle_count > 0) return b.particle_count;
  const double vol = b.particle_shape == "paper_clump" ? ClumpTemplate::paperSoilClump(1.0).unionVolume() : meanSphereVolume(b);
  return std::max(1, static_cast<int>(std::llround(b.fill_height_m * b.box_m.x() * b.box_m.y() * b.estimated_solid_fraction / vol)));
}

std::unique_ptr<Simulation> makeSimulation(const SceneConfig& sc, double factor) {
  auto sim = std::make_unique<Simulation>(sc.materials, sceneConfig(sc, factor), sc.makeEffects());
  sim->addOpenBox(Eigen::Vector3d::Zero(), sc.bed.box_m, sc.materials.index(sc.bed.wall_material));
  return sim;
}

BedReport measureBed(const Simulation& sim, const BedConfig& b) {
  BedReport rep;
  const auto& x = sim.positions();
  const auto& r = sim.radii();
  const int n = sim.sphereCount();
  rep.spheres = n;
  int clumps = sim.clumpCount();
  int free_spheres = 0;
  for (int c : sim.sphereClump()) free_spheres += c < 0;
  rep.bodies = free_spheres + clumps;
  const double cell = 2.0 * b.radius_max_m;
  const int nx = std::max(1, static_cast<int>(b.box_m.x() / cell)), ny = std::max(1, static_cast<int>(b.box_m.y() / cell));
  std::vector<double> top(nx * ny, 0.0);
  double mass = 0.0;
  std::vector<double> mi(n);
  for (int i = 0; i < n; ++i) {
    const int c = sim.sphereClump()[i];
    const double rho = sim.materials().material(sim.sphereMaterials()[i]).density_kg_per_m3;
    mi[i] = c < 0 ? rho * 4.0 / 3.0 * kPi * r[i] * r[i] * r[i] : 0.0;
  }
  // attribute each clump's mass evenly to its elements (one pass: a paper-scale clump bed
  // holds about 1e5 clumps)
  std::vector<int> elements(clumps, 0);
  for (int c : sim.sphereClump())
    if (c >= 0) ++elements[c];
  for (int i = 0; i < n; ++i) {
    const int c = sim.sphereClump()[i];
    if (c >= 0) mi[i] = sim.clumpMass(c) / elements[c];
  }
  for (int i = 0; i < n; ++i) {
    mass += mi[i];
    const int cx = std::clamp(static_cast<int>(x[i].x() / cell), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(x[i].y() / cell), 0, ny - 1);
    top[cy * nx + cx] = std::max(top[cy * nx + cx], x[i].z() + r[i]);
  }
  double hsum = 0.0;
  int hc = 0;
  for (double t : top)
    if (t > 0) { hsum += t; ++hc; }
  rep.surface_height_m = hc ? hsum / hc : 0.0;
  if (rep.surface_height_m > 0) rep.bulk_density_kg_per_m3 = mass / (b.box_m.x() * b.box_m.y() * rep.surface_height_m);
  const double margin = 4.0 * b.radius_max_m;
  const Eigen::Vector3d lo(margin, margin, margin);
  const Eigen::Vector3d hi(b.box_m.x() - margin, b.box_m.y() - margin, rep.surface_height_m - margin);
  if ((hi.array() > lo.array()).all()) {
    double mc = 0.0;
    for (int i = 0; i < n; ++i)
      if ((x[i].array() >= lo.array()).all() && (x[i].array() < hi.array()).all()) mc += mi[i];
    rep.core_bulk_density_kg_per_m3 = mc / (hi - lo).prod();
  }
  rep.coordination_number = sim.coordinationNumber();
  rep.max_speed_mps = sim.maxSpeed();
  rep.kinetic_energy_j = sim.kineticEnergy();
  rep.simulated_time_s = sim.time();
  return rep;
}

BedReport depositBed(const SceneConfig& sc, Simulation& sim) {
  const auto& b = sc.bed;
  Rng rng(b.seed);
  const int count = bedParticleCount(b);
  insertRandom(sc, sim, count, Eigen::Vector3d::Zero(), b.box_m, 0.0, rng);
  double ztop = 0.0;
  for (int i = 0; i < sim.sphereCount(); ++i) ztop = std::max(ztop, sim.positions()[i].z());
  BedReport rep;
  settle(sc, sim, ztop, rep);
  const bool settled = rep.settled;
  rep = measureBed(sim, b);
  rep.settled = settled;
  return rep;
}

std::string bedCachePath(const SceneConfig& sc, const std::string& dir) {
  return dir + "/bed_" + hex(bedConfigKey(sc)) + ".ckpt";
}

std::unique_ptr<Simulation> loadOrDepositBed(const SceneConfig& sc, const std::string& dir, BedReport* report) {
  const uint64_t key = bedConfigKey(sc);
  const std::string path = bedCachePath(sc, dir);
  {
    std::ifstream probe(path, std::ios::binary);
    if (probe) {
      auto sim = std::make_unique<Simulation>(sc.materials, sceneConfig(sc, 1.0), sc.makeEffects());
      sim->loadCheckpoint(path, key);
      if (report) {
        *report = measureBed(*sim, sc.bed);
        report->settled = true;
        report->from_cache = true;
      }
      return sim;
    }
  }
  auto dep = makeSimulation(sc, sc.bed.deposition_time_step_factor);
  BedReport rep = depositBed(sc, *dep);
  // Written under a unique name, then renamed: two processes depositing the same bed at
  // once (tests run in parallel) never leave a half-written file for the other to read.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  dep->saveCheckpoint(tmp, key);
  std::filesystem::rename(tmp, path);
  auto sim = std::make_unique<Simulation>(sc.materials, sceneConfig(sc, 1.0), sc.makeEffects());
  sim->loadCheckpoint(path, key);
  if (report) *report = rep;
  return sim;
}

ClumpTemplate sensorTemplate(const SceneConfig& sc) {
  if (!sc.sensor.enabled) throw std::invalid_argument(sc.source + ": scene has no sensor section");
  const auto& mat = sc.materials.material(sc.materials.index(sc.sensor.material));
  return ClumpTemplate("displacement_sensor", sc.sensor.spheres, mat.density_kg_per_m3, sc.sensor.mass_kg);
}

bool trenchSettlesItsZone(const SceneConfig& sc) {
  return sc.sensor.trench_length_m + 2 * kTrenchSettleMarginM < sc.bed.box_m.x() / 3;
}

TrenchReport trenchAndPlace(const SceneConfig& sc, Simulation& sim, std::optional<bool> confine_settle) {
  const auto& s = sc.sensor;
  const ClumpTemplate tpl = sensorTemplate(sc);
  TrenchReport rep;
  const BedReport before = measureBed(sim, sc.bed);
  const double surface = before.surface_height_m;
  double extent = 0.0;
  for (const auto& e : tpl.spheres()) extent = std::max(extent, e.offset_m.norm() + e.radius_m);
  const Eigen::Vector3d c(s.center_xy_m.x(), s.center_xy_m.y(), surface - s.depth_m);
  if (c.z() - extent < 0.0) throw std::invalid_argument("sensor depth_m puts the sensor below the bin floor");
  const double x0 = c.x() - 0.5 * s.trench_length_m, x1 = c.x() + 0.5 * s.trench_length_m;
  const double zb = c.z() - extent;
  // trench, plus anything that would overlap the sensor spheres
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = c;
  std::vector<Eigen::Vector3d> centers;
  for (const auto& e : tpl.spheres()) centers.push_back(T * e.offset_m);
  rep.removed = sim.removeSpheres([&](const Eigen::Vector3d& p, double r) {
    if (p.x() > x0 && p.x() < x1 && p.z() > zb) return true;
    for (size_t k = 0; k < centers.size(); ++k)
      if ((p - centers[k]).norm() < r + tpl.spheres()[k].radius_m) return true;
    return false;
  });
  // soil clumps (particle_shape: paper_clump) in the trench or touching the sensor go too: marked
  // in one pass over the elements, removed in one
  std::vector<char> clump_hit(sim.clumpCount(), 0);
  for (int c = 0; c < sim.clumpCount(); ++c) {
    const Eigen::Vector3d p = sim.clumpState(c).position;
    clump_hit[c] = p.x() > x0 && p.x() < x1 && p.z() > zb;
  }
  for (int i = 0; i < sim.sphereCount(); ++i) {
    const int c = sim.sphereClump()[i];
    if (c < 0 || clump_hit[c]) continue;
    for (size_t k = 0; k < centers.size() && !clump_hit[c]; ++k)
      clump_hit[c] = (sim.positions()[i] - centers[k]).norm() < sim.radii()[i] + tpl.spheres()[k].radius_m;
  }
  rep.removed += sim.removeClumps(clump_hit);
  rep.clump = sim.addClump(tpl, sc.materials.index(s.material), T);
  const double share = tpl.unionVolume() * before.core_bulk_density_kg_per_m3 /
                       std::max(1.0, sc.materials.material(sc.materials.index(sc.bed.particle_material)).density_kg_per_m3) /
                       meanSphereVolume(sc.bed);
  const int refill = std::max(0, rep.removed - static_cast<int>(std::llround(share)));
  Rng rng(sc.bed.seed ^ 0x5E550Bull);
  // keep one body radius away from the trench faces: the bodies beside the trench reach into it
  double inset = sc.bed.radius_max_m;
  if (sc.bed.particle_shape == "paper_clump") {
    const ClumpTemplate soil = ClumpTemplate::paperSoilClump(1.0);
    for (const auto& e : soil.spheres()) inset = std::max(inset, e.offset_m.norm() + e.radius_m);
  }
  rep.refilled = insertRandom(sc, sim, refill, Eigen::Vector3d(x0 + inset, 0.0, 0.0), Eigen::Vector3d(x1 - inset, sc.bed.box_m.y(), 0.0),
                               std::max(zb, c.z() + extent), rng);
  BedReport settle_rep;
  double ztop = 0.0;
  for (const auto& p : sim.positions()) ztop = std::max(ztop, p.z());
  const bool confine = confine_settle.value_or(trenchSettlesItsZone(sc));
  if (confine) {  // the bed beyond the zone is at rest: hold it (issue 14, bounded cost)
    ActiveRegion zone;
    zone.enabled = true;
    zone.box_min_m = Eigen::Vector3d(x0 - kTrenchSettleMarginM, -1.0, -1.0);
    zone.box_max_m = Eigen::Vector3d(x1 + kTrenchSettleMarginM, sc.bed.box_m.y() + 1.0, sc.bed.box_m.z() + 1.0);
    zone.wake_margin_m = 0.0;
    sim.setActiveRegion(zone);
  }
  settle(sc, sim, ztop - zb, settle_rep);
  if (confine) {
    sim.setActiveRegion(ActiveRegion{});  // every sphere wakes at the next step
    sim.step(1);
  }
  rep.after = measureBed(sim, sc.bed);
  rep.after.settled = settle_rep.settled;
  return rep;
}

}  // namespace soilbin_twin::dem
