// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/scene_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {

using core::ConfigNode;
using core::Range;

std::vector<std::string> BedConfig::validate() const {
  std::vector<std::string> e;
  if (!(box_m.array() > 0).all() || !box_m.allFinite()) e.push_back("box_m must be positive");
  if (particle_count < 0) e.push_back("particle_count must be >= 0");
  if (particle_count == 0 && !(fill_height_m > 0)) e.push_back("fill_height_m must be > 0 when particle_count is 0");
  if (!(estimated_solid_fraction > 0 && estimated_solid_fraction <= 0.74)) e.push_back("estimated_solid_fraction must be in (0, 0.74]");
  if (!(radius_min_m > 0 && radius_max_m >= radius_min_m)) e.push_back("need 0 < radius_min_m <= radius_max_m");
  if (particle_shape != "sphere" && particle_shape != "paper_clump") e.push_back("particle_shape must be sphere or paper_clump");
  if (!(deposition_time_step_factor >= 1 && deposition_time_step_factor <= 4)) e.push_back("deposition_time_step_factor must be in [1, 4]");
  if (!(settle_max_speed_mps > 0)) e.push_back("settle_max_speed_mps must be > 0");
  if (!(settle_check_interval_s > 0)) e.push_back("settle_check_interval_s must be > 0");
  if (!(settle_max_time_s > 0)) e.push_back("settle_max_time_s must be > 0");
  return e;
}

std::vector<std::string> SensorConfig::validate() const {
  std::vector<std::string> e;
  if (!enabled) return e;
  if (spheres.empty()) e.push_back("sensor needs at least one sphere");
  for (const auto& s : spheres)
    if (!(s.radius_m > 0)) e.push_back("sensor sphere radius must be > 0");
  if (!(mass_kg > 0)) e.push_back("sensor mass_kg must be > 0");
  if (!(depth_m > 0)) e.push_back("sensor depth_m must be > 0");
  if (!(trench_length_m > 0)) e.push_back("sensor trench_length_m must be > 0");
  return e;
}

std::vector<std::unique_ptr<ContactEffect>> SceneConfig::makeEffects() const {
  std::vector<std::unique_ptr<ContactEffect>> out;
  for (const auto& s : effects) out.push_back(makeContactEffect(s, materials));
  return out;
}

namespace {

Material readMaterial(const std::string& name, const ConfigNode& n) {
  Material m;
  m.name = name;
  m.density_kg_per_m3 = n.number("density_kg_per_m3", Range::positive());
  m.youngs_modulus_pa = n.number("youngs_modulus_pa", Range::positive());
  m.shear_modulus_pa = n.number("shear_modulus_pa", Range::positive());
  m.poisson_ratio = n.number("poisson_ratio", Range{0.0, 0.5, false, true});
  m.yield_strength_pa = n.number("yield_strength_pa", std::numeric_limits<double>::infinity(), Range::positive());
  return m;
}

std::string dirOf(const std::string& path) {
  auto p = path.find_last_of('/');
  return p == std::string::npos ? "." : path.substr(0, p);
}

/// The material named by `key` of `entry`, refused unless the table has it.
std::string knownMaterial(const ConfigNode& entry, const std::string& key, const MaterialTable& materials) {
  const std::string name = entry.text(key);
  if (!materials.hasMaterial(name)) throw entry.error(key, "names unknown material '" + name + "'");
  return name;
}

void readMaterialsAndPairs(const ConfigNode& dem, SceneConfig& scene) {
  auto mats = dem.child("materials");
  for (const auto& name : mats.keys()) scene.materials.addMaterial(readMaterial(name, mats.child(name)));
  for (const auto& p : dem.children("pairs")) {
    PairParameters pp;
    const std::string a = knownMaterial(p, "material_a", scene.materials), b = knownMaterial(p, "material_b", scene.materials);
    pp.restitution = p.number("restitution", Range{0.0, 1.0, true, false});
    pp.static_friction = p.number("static_friction", Range::nonNegative());
    pp.rolling_friction = p.number("rolling_friction", Range::nonNegative());
    pp.damping_factor = p.number("damping_factor", Range::closed(0.0, 1.0));
    pp.stiffness_factor = p.number("stiffness_factor", Range::positive());
    pp.cohesion_energy_density_j_per_m3 = p.number("cohesion_energy_density_j_per_m3", Range::nonNegative());
    if (scene.materials.hasPair(scene.materials.index(a), scene.materials.index(b)))
      throw p.error("material_b", "pair (" + a + ", " + b + ") is defined twice");
    try {
      scene.materials.setPair(a, b, pp);
    } catch (const std::invalid_argument& e) {
      throw p.error("material_a", e.what());
    }
  }
}

}  // namespace

void readDemSection(const ConfigNode& dem, const std::string& base_dir, SceneConfig& scene) {
  auto& s = scene.simulation;
  s.time_step_s = dem.number("time_step_s", 0.0, Range::nonNegative());
  s.time_step_fraction_of_rayleigh = dem.number("time_step_fraction_of_rayleigh", 0.2, Range{0.0, 1.0, true, false});
  if (dem.has("gravity_m_per_s2")) {
    auto g = dem.numbers("gravity_m_per_s2", 3, Range::closed(-100, 100));
    s.gravity_m_per_s2 = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  s.neighbor_skin_m = dem.number("neighbor_skin_m", 0.002, Range{0.0, 1.0, true, false});
  s.min_steps_per_contact_period = dem.number("min_steps_per_contact_period", 10.0, Range::closed(4, 1e6));
  s.max_speed_mps = dem.number("max_speed_mps", 50.0, Range::positive());
  s.max_overlap_fraction = dem.number("max_overlap_fraction", 0.3, Range{0.0, 1.0, true, true});
  s.threads = static_cast<int>(dem.integer("threads", 0, Range::closed(0, 1024)));
  s.spatial_sort_interval = static_cast<int>(dem.integer("spatial_sort_interval", 16, Range::closed(0, 1e6)));
  if (dem.has("model")) {
    auto m = dem.child("model");
    s.model.damping_mode = m.choice("damping_factor_mode", "tangential", {"tangential", "tangential_and_normal"}) == "tangential"
                               ? DampingMode::kTangential : DampingMode::kTangentialAndNormal;
    const auto ca = m.choice("cohesion_area", "edem_original", {"edem_original", "edem_v2", "lens"});
    s.model.cohesion_area = ca == "edem_original" ? CohesionArea::kEdemOriginal : ca == "edem_v2" ? CohesionArea::kEdemV2 : CohesionArea::kLens;
    const auto rm = m.choice("rolling_model", "constant_torque", {"constant_torque", "epsd", "none"});
    s.model.rolling_model = rm == "constant_torque" ? RollingModel::kConstantTorque : rm == "epsd" ? RollingModel::kEpsd : RollingModel::kNone;
  }
  if (dem.has("materials_file")) {
    const std::string f = dem.text("materials_file");
    const std::string path = (!f.empty() && f[0] == '/') ? f : base_dir + "/" + f;
    auto root = ConfigNode::loadFile(path);
    auto other = root.child("dem");
    readMaterialsAndPairs(other, scene);
    root.finish();
  } else {
    readMaterialsAndPairs(dem, scene);
  }
  if (dem.has("effects")) {
    for (const auto& e : dem.children("effects")) {
      const std::string type = e.text("type");
      std::map<std::string, double> params;
      if (e.has("params")) {
        const auto p = e.child("params");
        for (const auto& key : p.keys()) {  // numbers here, names and ranges by parseEffectSpec()
          const YAML::Node value = p.raw(key);
          try {
            params[key] = value.as<double>();
          } catch (const YAML::Exception&) {
            throw p.error(key, "= '" + (value.IsScalar() ? value.Scalar() : std::string("?")) + "' is not a number");
          }
        }
      }
      try {
        scene.effects.push_back(parseEffectSpec(type, params));
      } catch (const EffectSpecError& ex) {
        if (ex.key.empty()) throw e.error("type", ex.what());
        throw e.child("params").error(ex.key, std::string("is refused: ") + ex.what());
      }
    }
  }
  // the blow-up guard of one material pair (SimulationConfig::pair_max_overlap_fraction)
  if (dem.has("pair_max_overlap_fraction")) {
    for (const auto& p : dem.children("pair_max_overlap_fraction")) {
      SimulationConfig::PairOverlapLimit limit;
      limit.material_a = knownMaterial(p, "material_a", scene.materials);
      limit.material_b = knownMaterial(p, "material_b", scene.materials);
      limit.max_overlap_fraction = p.number("max_overlap_fraction", Range{0.0, 2.0, true, true});
      s.pair_max_overlap_fraction.push_back(limit);
    }
  }
}

SceneConfig loadSceneConfigString(const std::string& yaml, const std::string& source, const std::string& base_dir) {
  auto root = ConfigNode::loadString(yaml, source);
  SceneConfig scene;
  scene.source = source;
  readDemSection(root.child("dem"), base_dir, scene);
  auto& b = scene.bed;
  if (root.has("bed")) {
    auto n = root.child("bed");
    auto box = n.numbers("box_m", 3, Range::positive());
    b.box_m = Eigen::Vector3d(box[0], box[1], box[2]);
    b.particle_count = static_cast<int>(n.integer("particle_count", 0, Range::closed(0, 5e7)));
    b.fill_height_m = n.number("fill_height_m", 0.3, Range::positive());
    b.estimated_solid_fraction = n.number("estimated_solid_fraction", 0.55, Range{0.0, 0.74, true, false});
    b.radius_min_m = n.number("radius_min_m", Range::positive());
    b.radius_max_m = n.number("radius_max_m", Range::closed(b.radius_min_m, 10.0));
    b.particle_material = n.text("particle_material");
    b.wall_material = n.text("wall_material");
    b.particle_shape = n.choice("particle_shape", "sphere", {"sphere", "paper_clump"});
    b.seed = static_cast<uint64_t>(n.integer("seed", Range::closed(0, 9.0e15)));
    b.deposition_time_step_factor = n.number("deposition_time_step_factor", 1.0, Range::closed(1.0, 4.0));
    b.settle_max_speed_mps = n.number("settle_max_speed_mps", 0.02, Range::positive());
    b.settle_check_interval_s = n.number("settle_check_interval_s", 0.02, Range::positive());
    b.settle_max_time_s = n.number("settle_max_time_s", 3.0, Range::positive());
    for (const auto& nm : {b.particle_material, b.wall_material})
      if (!scene.materials.hasMaterial(nm)) throw n.error(nm == b.particle_material ? "particle_material" : "wall_material", "names unknown material '" + nm + "'");
    if (b.particle_count == 0 && !n.has("fill_height_m")) throw n.error("fill_height_m", "is required when particle_count is absent or 0");
  }
  auto& s = scene.sensor;
  if (root.has("sensor")) {
    auto n = root.child("sensor");
    s.enabled = true;
    s.material = n.text("material");
    if (!scene.materials.hasMaterial(s.material)) throw n.error("material", "names unknown material '" + s.material + "'");
    s.mass_kg = n.number("mass_kg", Range::positive());
    for (const auto& sp : n.children("spheres")) {
      auto o = sp.numbers("offset_m", 3, Range::closed(-1, 1));
      s.spheres.push_back({Eigen::Vector3d(o[0], o[1], o[2]), sp.number("radius_m", Range{0.0, 1.0, true, false})});
    }
    auto c = n.numbers("center_xy_m", 2, Range::any());
    s.center_xy_m = Eigen::Vector2d(c[0], c[1]);
    s.depth_m = n.number("depth_m", Range::positive());
    s.trench_length_m = n.number("trench_length_m", Range::positive());
  }
  root.finish();
  auto e = scene.simulation.validate();
  for (auto& x : b.validate()) e.push_back("bed: " + x);
  for (auto& x : s.validate()) e.push_back(x);
  if (!e.empty()) {
    std::string msg;
    for (const auto& x : e) msg += (msg.empty() ? "" : "; ") + x;
    throw core::ConfigError(source + ": " + msg);
  }
  return scene;
}

SceneConfig loadSceneConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadSceneConfigString(ss.str(), path, dirOf(path));
}

std::string bedConfigText(const SceneConfig& sc, const std::vector<std::string>& extra_materials) {
  std::ostringstream o;
  o.precision(17);
  const auto& s = sc.simulation;
  o << "soilbin_dem_bed v" << Simulation::kCheckpointVersion << "\n";
  o << "dt " << s.time_step_s << " frac " << s.time_step_fraction_of_rayleigh << " g " << s.gravity_m_per_s2.transpose()
    << " skin " << s.neighbor_skin_m << " model " << static_cast<int>(s.model.damping_mode) << " "
    << static_cast<int>(s.model.cohesion_area) << " " << static_cast<int>(s.model.rolling_model)
    << " sort " << s.spatial_sort_interval << "\n";
  // only the materials that take part: the bed's particles and walls (a sensor's material
  // does not change a bed deposited without it), and those the caller adds
  const auto& m = sc.materials;
  std::vector<char> part(m.size(), 0);
  for (int a = 0; a < m.size(); ++a) {
    const std::string& name = m.material(a).name;
    part[a] = name == sc.bed.particle_material || name == sc.bed.wall_material ||
              std::find(extra_materials.begin(), extra_materials.end(), name) != extra_materials.end();
  }
  for (int a = 0; a < m.size(); ++a) {
    if (!part[a]) continue;
    const auto& x = m.material(a);
    o << "mat " << x.name << " " << x.density_kg_per_m3 << " " << x.youngs_modulus_pa << " " << x.shear_modulus_pa << " "
      << x.poisson_ratio << " " << x.yield_strength_pa << "\n";
  }
  for (int a = 0; a < m.size(); ++a)
    for (int b = a; b < m.size(); ++b)
      if (part[a] && part[b] && m.hasPair(a, b)) {
        const auto& p = m.pair(a, b);
        o << "pair " << m.material(a).name << " " << m.material(b).name << " " << p.restitution << " " << p.static_friction << " " << p.rolling_friction << " "
          << p.damping_factor << " " << p.stiffness_factor << " " << p.cohesion_energy_density_j_per_m3 << "\n";
      }
  for (const auto& e : sc.effects) {
    o << "effect " << e.type;
    for (const auto& kv : e.values) o << " " << kv.first << "=" << kv.second;
    o << "\n";
  }
  const auto& b = sc.bed;
  o << "bed " << b.box_m.transpose() << " n " << b.particle_count << " h " << b.fill_height_m << " phi "
    << b.estimated_solid_fraction << " r " << b.radius_min_m << " " << b.radius_max_m << " " << b.particle_material << " "
    << b.wall_material << " " << b.particle_shape << " seed " << b.seed << " dtf " << b.deposition_time_step_factor
    << " settle " << b.settle_max_speed_mps << " " << b.settle_check_interval_s << " " << b.settle_max_time_s << "\n";
  return o.str();
}

uint64_t bedConfigKey(const SceneConfig& sc) {
  const std::string t = bedConfigText(sc);
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : t) { h ^= c; h *= 1099511628211ull; }
  return h;
}

}  // namespace soilbin_twin::dem
