// SPDX-License-Identifier: MIT
// The engine's public API and the sequence of a time step (oneStep()); the phases live in
// engine/ (src/soilbin_twin/dem/README.md lists the files in the order of a time step), the state in
// engine/engine_state.h.
#include "soilbin_twin/dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "soilbin_twin/dem/engine/engine_state.h"
#include "soilbin_twin/dem/time_step.h"

namespace soilbin_twin::dem {

using namespace engine;

std::vector<std::string> SimulationConfig::validate() const {
  std::vector<std::string> e;
  if (!(time_step_s >= 0) || !std::isfinite(time_step_s)) e.push_back("time_step_s = " + fmt(time_step_s) + " must be >= 0 (0: from the Rayleigh step)");
  if (!(time_step_fraction_of_rayleigh > 0 && time_step_fraction_of_rayleigh <= 1))
    e.push_back("time_step_fraction_of_rayleigh = " + fmt(time_step_fraction_of_rayleigh) + " must be in (0, 1]");
  if (!gravity_m_per_s2.allFinite()) e.push_back("gravity_m_per_s2 must be finite");
  if (!(neighbor_skin_m > 0) || !std::isfinite(neighbor_skin_m)) e.push_back("neighbor_skin_m = " + fmt(neighbor_skin_m) + " must be > 0");
  if (!(min_steps_per_contact_period >= 4)) e.push_back("min_steps_per_contact_period = " + fmt(min_steps_per_contact_period) + " must be >= 4");
  if (!(max_speed_mps > 0)) e.push_back("max_speed_mps must be > 0");
  if (!(max_overlap_fraction > 0 && max_overlap_fraction < 1)) e.push_back("max_overlap_fraction must be in (0, 1)");
  for (const auto& p : pair_max_overlap_fraction)
    if (!(p.max_overlap_fraction > 0 && p.max_overlap_fraction < 2))
      e.push_back("pair_max_overlap_fraction (" + p.material_a + ", " + p.material_b + ") = " + fmt(p.max_overlap_fraction) +
                  " must be in (0, 2)");
  if (!(initial_overlap_tolerance_m >= 0)) e.push_back("initial_overlap_tolerance_m must be >= 0");
  if (threads < 0) e.push_back("threads must be >= 0");
  if (spatial_sort_interval < 0) e.push_back("spatial_sort_interval must be >= 0");
  return e;
}

void Simulation::Impl::refreshClumpIndex() {
  clump_idx.resize(clumps.size());
  clump_first.resize(clumps.size());
  int32_t slots = 0;
  for (size_t c = 0; c < clumps.size(); ++c) {
    clump_idx[c].clear();
    clump_first[c] = slots;
    for (int e : clumps[c].element_ids) {
      const int i = idx_of_id[e];
      clump_idx[c].push_back(i);
      elem_slot[i] = slots++;
    }
  }
  if (elem_f.size() != static_cast<size_t>(slots)) {  // (new vectors: capacity = size)
    std::vector<Eigen::Vector3d>(slots, Eigen::Vector3d::Zero()).swap(elem_f);
    std::vector<Eigen::Vector3d>(slots, Eigen::Vector3d::Zero()).swap(elem_t);
    std::vector<double>(slots, 0.0).swap(elem_mr);
  }
}

void Simulation::Impl::rebuildIdIndex() {
  idx_of_id.assign(next_id, -1);
  for (int i = 0; i < n(); ++i) idx_of_id[id[i]] = i;
  refreshClumpIndex();
}

int Simulation::Impl::pushSphere(const Eigen::Vector3d& p, double rad, int material, const Eigen::Vector3d& vel,
               const Eigen::Vector3d& om, int clump, double mass) {
  if (!(rad > 0) || !std::isfinite(rad)) throw std::invalid_argument("sphere radius must be > 0, got " + fmt(rad));
  if (!p.allFinite() || !vel.allFinite() || !om.allFinite()) throw std::invalid_argument("sphere state must be finite");
  if (material < 0 || material >= materials.size()) throw std::invalid_argument("unknown material index " + std::to_string(material));
  x.push_back(p); v.push_back(vel); w.push_back(om); x_build.push_back(p);
  r.push_back(rad); m.push_back(mass);
  inv_m.push_back(1.0 / mass);
  inv_i.push_back(1.0 / (0.4 * mass * rad * rad));
  id.push_back(next_id); mat.push_back(material); body.push_back(clump); fresh.push_back(1);
  elem_slot.push_back(-1);  // (a clump element's: refreshClumpIndex())
  if (!frozen.empty()) { frozen.push_back(0); woke.push_back(0); }  // active until the next rebuild decides
  gslot.push_back(0);  // no geometry slot until the next rebuild (it is due) gives one
  geo_slots_valid = false;
  idx_of_id.push_back(n() - 1);
  force_rebuild = true;
  prepared = false;
  return next_id++;
}

// ---------------------------------------------------------------- preparation
void Simulation::Impl::prepare() {
  if (prepared) return;
  material_count = materials.size();
  coef.assign(material_count * material_count, PairCoefficients{});
  law.assign(material_count * material_count, LawConstants{});
  for (int a = 0; a < material_count; ++a)
    for (int b = 0; b < material_count; ++b)
      if (materials.hasPair(a, b)) coef[a * material_count + b] = mixPair(materials.material(a), materials.material(b), materials.pair(a, b));
  for (int q = 0; q < material_count * material_count; ++q) law[q] = lawConstants(coef[q]);
  // blow-up guard per material pair; the kernels flag with the smallest, the flag sites
  // re-check a flagged contact against its own pair's (a flag is rare)
  pair_max_overlap.assign(material_count * material_count, cfg.max_overlap_fraction);
  kernel_max_overlap = cfg.max_overlap_fraction;
  for (const auto& p : cfg.pair_max_overlap_fraction) {
    for (const auto& name : {p.material_a, p.material_b})
      if (!materials.hasMaterial(name))
        throw std::invalid_argument("pair_max_overlap_fraction names unknown material '" + name + "'");
    const int a = materials.index(p.material_a), b = materials.index(p.material_b);
    pair_max_overlap[a * material_count + b] = pair_max_overlap[b * material_count + a] = p.max_overlap_fraction;
    kernel_max_overlap = std::min(kernel_max_overlap, p.max_overlap_fraction);
  }
  // smallest sphere per particle material, and whether two bodies of it can touch (the
  // elements of one clump never do: a lone sensor clump needs no sensor-sensor pair)
  std::vector<double> rmin(material_count, std::numeric_limits<double>::infinity());
  std::vector<int> first_body(material_count, -2);
  std::vector<char> self_pair(material_count, 0);
  for (int i = 0; i < n(); ++i) {
    rmin[mat[i]] = std::min(rmin[mat[i]], r[i]);
    const int bid = body[i] >= 0 ? body[i] : -3 - i;  // free spheres are bodies of their own
    if (first_body[mat[i]] == -2) first_body[mat[i]] = bid;
    else if (first_body[mat[i]] != bid) self_pair[mat[i]] = 1;
  }
  auto needed = [&](int a, int b) { return a != b || self_pair[a]; };
  std::vector<int> geo_mats;
  for (const auto& p : planes) geo_mats.push_back(p.material);
  for (const auto& me : meshes) geo_mats.push_back(me.material);
  // pair table completeness
  for (int a = 0; a < material_count; ++a) {
    if (std::isinf(rmin[a])) continue;
    for (int b = 0; b < material_count; ++b)
      if (!std::isinf(rmin[b]) && needed(a, b) && !materials.hasPair(a, b)) materials.pair(a, b);  // throws, naming both
    for (int g : geo_mats)
      if (!materials.hasPair(a, g)) materials.pair(a, g);
  }
  if (cfg.time_step_s > 0) {
    dt = cfg.time_step_s;
  } else {
    double tr = std::numeric_limits<double>::infinity();
    for (int a = 0; a < material_count; ++a)
      if (!std::isinf(rmin[a])) {
        const auto& ma = materials.material(a);
        tr = std::min(tr, rayleighTimeStep(rmin[a], ma.density_kg_per_m3, ma.shear_modulus_pa, ma.poisson_ratio));
      }
    if (std::isinf(tr)) throw std::invalid_argument("no spheres: cannot derive the time step from the Rayleigh step (set time_step_s)");
    dt = cfg.time_step_fraction_of_rayleigh * tr;
  }
  // stiffness check
  auto check = [&](int a, int b, double rs, double ms, const std::string& what) {
    checkContactTimeStep(dt, cfg.min_steps_per_contact_period, stiffestSpring(pc(a, b), rs), ms,
                         what + " (" + materials.material(a).name + ", " + materials.material(b).name + ")");
  };
  for (int a = 0; a < material_count; ++a) {
    if (std::isinf(rmin[a])) continue;
    const double ma = materials.material(a).density_kg_per_m3 * 4.0 / 3.0 * kPi * std::pow(rmin[a], 3);
    for (int b = a; b < material_count; ++b) {
      if (std::isinf(rmin[b]) || !needed(a, b)) continue;
      const double mb = materials.material(b).density_kg_per_m3 * 4.0 / 3.0 * kPi * std::pow(rmin[b], 3);
      check(a, b, rmin[a] * rmin[b] / (rmin[a] + rmin[b]), ma * mb / (ma + mb), "sphere-sphere pair");
    }
    for (int g : geo_mats) check(a, g, rmin[a], ma, "sphere-geometry pair");
  }
  invalidateCaches();
  simd_pairs = cfg.model.damping_mode == DampingMode::kTangential && cfg.simd_pair_kernel;
  row_blocks = simd_pairs || !cfg.simd_pair_kernel;
  chunks.resize(threads);
  row_sums.resize(threads);
  prepared = true;
}

std::string Simulation::Impl::describePartner(const Flag& f) const {
  using namespace engine;
  const int p = f.partner;
  switch (f.partner_kind) {
    case kPartnerSphere:
      return "particle id " + std::to_string(id[p]) + " (" + materials.material(mat[p]).name + ", radius " + fmt(r[p]) +
             " m" + (body[p] >= 0 ? ", element of clump " + std::to_string(body[p]) : std::string()) + ") at " +
             fmtVec(x[p]) + " m";
    case kPartnerPlane:
      return "wall plane " + std::to_string(p) + " (" + materials.material(planes[p].material).name + ")";
    case kPartnerMesh:
      return "mesh " + std::to_string(p) + " (" + materials.material(meshes[p].material).name + ", " +
             std::to_string(meshes[p].mesh.triangleCount()) + " triangles) at " + fmtVec(meshes[p].kin.position) + " m";
    default:
      return "its neighbour";
  }
}

void Simulation::Impl::checkFlags(const char* phase, std::vector<Flag>& raised) {
  Flag worst;
  for (auto& fl : raised) {
    if (fl.reason != kNone) worst.set(fl.index, fl.reason, fl.value, fl.partner_kind, fl.partner);
    fl = Flag{};
  }
  if (worst.reason == kNone) return;
  const int i = worst.index;
  std::string why;
  switch (worst.reason) {
    case kOverlap:
      why = "overlap " + fmt(worst.value) + " m with " + describePartner(worst) + " exceeds max_overlap_fraction = " +
            fmt(cfg.max_overlap_fraction) + " of the radius (time step too large or particles pushed together)";
      break;
    case kNonFinite: why = "non-finite position or velocity"; break;
    case kSpeed: why = "speed " + fmt(worst.value) + " m/s exceeds max_speed_mps = " + fmt(cfg.max_speed_mps); break;
    case kGeoOverflow: why = "touches more than " + std::to_string(kGeoSlots) + " wall/mesh features at once"; break;
  }
  const std::string msg = "DEM blow-up at step " + std::to_string(steps) + ", t = " + fmt(time) + " s (" + phase +
                          "): particle id " + std::to_string(id[i]) + " (" + materials.material(mat[i]).name + ", radius " + fmt(r[i]) + " m" +
                          (body[i] >= 0 ? ", element of clump " + std::to_string(body[i]) : std::string()) + ") at " +
                          fmtVec(x[i]) + " m, velocity " + fmtVec(v[i]) + " m/s: " + why;
  throw BlowUpError(msg, id[i], x[i], v[i], time, steps, why);
}

void Simulation::Impl::oneStep() {
  updateMeshes();
  if (needRebuild()) rebuild();
  forcesAndIntegration();  // pair and geometry contacts, effects, integration
  checkFlags("contact forces", flags);
  reduceMeshForces();
  time += dt;
  ++steps;
  checkFlags("integration", iflags);
}

// ==================================================================== Simulation
Simulation::Simulation(MaterialTable materials, SimulationConfig config,
                       std::vector<std::unique_ptr<ContactEffect>> effects)
    : impl_(std::make_unique<Impl>()) {
  auto e = config.validate();
  auto em = materials.validate();
  e.insert(e.end(), em.begin(), em.end());
  if (!e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw std::invalid_argument("invalid DEM setup: " + s);
  }
  for (const auto& ef : effects)
    if (!ef) throw std::invalid_argument("null contact effect");
  impl_->materials = std::move(materials);
  impl_->cfg = config;
  impl_->effects = std::move(effects);
  impl_->threads = config.threads > 0 ? config.threads : omp_get_max_threads();
  impl_->history_size = contactHistorySize(config.model);
  impl_->resizeGeometryPool(1);  // slot 0
  impl_->records.resize(impl_->threads);
  impl_->acc.resize(impl_->threads);
  impl_->flags.resize(impl_->threads);
  impl_->iflags.resize(impl_->threads);
  impl_->useEffects();
}

Simulation::~Simulation() = default;

int Simulation::addSphere(const Eigen::Vector3d& p, double radius, int material, const Eigen::Vector3d& vel,
                          const Eigen::Vector3d& om) {
  if (material >= 0 && material < impl_->materials.size() && !(radius > 0))
    throw std::invalid_argument("sphere radius must be > 0, got " + fmt(radius));
  const double rho = material >= 0 && material < impl_->materials.size() ? impl_->materials.material(material).density_kg_per_m3 : 1.0;
  return impl_->pushSphere(p, radius, material, vel, om, -1, rho * 4.0 / 3.0 * kPi * radius * radius * radius);
}

int Simulation::addClump(const ClumpTemplate& ct, int material, const Eigen::Isometry3d& T, const Eigen::Vector3d& vel,
                         const Eigen::Vector3d& om) {
  auto& I = *impl_;
  if (material < 0 || material >= I.materials.size()) throw std::invalid_argument("unknown material index " + std::to_string(material));
  if (ct.spheres().empty() || !(ct.mass() > 0)) throw std::invalid_argument("clump template is empty");
  Impl::Clump c;
  c.x = T.translation();
  c.q = Eigen::Quaterniond(T.linear()).normalized();
  c.v = vel;
  c.w = om;
  c.mass = ct.mass();
  c.inertia = ct.principalInertia();
  c.material = material;
  const int ci = static_cast<int>(I.clumps.size());
  const Eigen::Matrix3d R = c.q.toRotationMatrix();
  for (const auto& s : ct.spheres()) {
    const Eigen::Vector3d arm = R * s.offset_m;
    c.element_ids.push_back(I.pushSphere(c.x + arm, s.radius_m, material, vel + om.cross(arm), om, ci, c.mass));
    c.offsets.push_back(s.offset_m);
  }
  I.clumps.push_back(std::move(c));
  I.refreshClumpIndex();
  return ci;
}

int Simulation::addPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, int material) {
  auto& I = *impl_;
  if (material < 0 || material >= I.materials.size()) throw std::invalid_argument("unknown material index " + std::to_string(material));
  if (!(normal.norm() > 0) || !point.allFinite() || !normal.allFinite()) throw std::invalid_argument("plane needs a finite point and a non-zero normal");
  I.planes.push_back({point, normal.normalized(), material});
  I.invalidateCaches();  // (every sphere checks the geometry until the next rebuild)
  I.prepared = false;
  return static_cast<int>(I.planes.size()) - 1;
}

void Simulation::addOpenBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int material) {
  if (!((hi - lo).array() > 0).all()) throw std::invalid_argument("box needs hi > lo in every axis");
  addPlane(lo, Eigen::Vector3d::UnitZ(), material);
  addPlane(lo, Eigen::Vector3d::UnitX(), material);
  addPlane(hi, -Eigen::Vector3d::UnitX(), material);
  addPlane(lo, Eigen::Vector3d::UnitY(), material);
  addPlane(hi, -Eigen::Vector3d::UnitY(), material);
}

int Simulation::addMesh(const TriangleMesh& mesh, int material, const BodyKinematics& k) {
  auto& I = *impl_;
  if (material < 0 || material >= I.materials.size()) throw std::invalid_argument("unknown material index " + std::to_string(material));
  Impl::Mesh me;
  me.mesh = mesh;
  me.material = material;
  me.kin = k;
  me.tri_offset = static_cast<int>(I.tri_mesh.size());
  const int mi = static_cast<int>(I.meshes.size());
  for (int t = 0; t < mesh.triangleCount(); ++t) { I.tri_mesh.push_back(mi); I.tri_local.push_back(t); }
  I.meshes.push_back(std::move(me));
  I.force_rebuild = true;
  I.prepared = false;
  I.updateMeshes();
  return mi;
}

void Simulation::setMeshKinematics(int mesh, const BodyKinematics& k) {
  if (mesh < 0 || mesh >= meshCount()) throw std::out_of_range("mesh index " + std::to_string(mesh));
  if (!k.position.allFinite() || !k.velocity.allFinite() || !k.angular_velocity.allFinite())
    throw std::invalid_argument("mesh kinematics must be finite");
  impl_->meshes[mesh].kin = k;
  impl_->meshes[mesh].kin.orientation.normalize();
}

void Simulation::setMeshMotion(int mesh, std::function<BodyKinematics(double)> motion) {
  if (mesh < 0 || mesh >= meshCount()) throw std::out_of_range("mesh index " + std::to_string(mesh));
  impl_->meshes[mesh].motion = std::move(motion);
}

int Simulation::removeSpheres(const std::function<bool(const Eigen::Vector3d&, double)>& remove) {
  auto& I = *impl_;
  std::vector<int> keep;
  for (int i = 0; i < I.n(); ++i)
    if (I.body[i] >= 0 || !remove(I.x[i], I.r[i])) keep.push_back(i);
  const int removed = I.n() - static_cast<int>(keep.size());
  if (removed == 0) return 0;
  if (I.list_valid) I.collectHistory();
  I.permute(keep);
  I.force_rebuild = true;
  I.prepared = false;
  return removed;
}

void Simulation::removeClump(int c) {
  if (c < 0 || c >= clumpCount()) throw std::out_of_range("clump index " + std::to_string(c));
  std::vector<char> remove(clumpCount(), 0);
  remove[c] = 1;
  removeClumps(remove);
}

int Simulation::removeClumps(const std::vector<char>& remove) {
  auto& I = *impl_;
  if (remove.size() != static_cast<std::size_t>(clumpCount()))
    throw std::invalid_argument("removeClumps: " + std::to_string(remove.size()) + " flags for " +
                                std::to_string(clumpCount()) + " clumps");
  std::vector<int> renumbered(remove.size(), -1);  // old clump index -> new (-1: removed)
  int next = 0;
  for (std::size_t c = 0; c < remove.size(); ++c)
    if (!remove[c]) renumbered[c] = next++;
  const int removed = clumpCount() - next;
  if (removed == 0) return 0;
  std::vector<int> keep;
  for (int i = 0; i < I.n(); ++i)
    if (I.body[i] < 0 || !remove[static_cast<std::size_t>(I.body[i])]) keep.push_back(i);
  if (I.list_valid) I.collectHistory();
  decltype(I.clumps) kept;
  for (std::size_t c = 0; c < remove.size(); ++c)
    if (!remove[c]) kept.push_back(std::move(I.clumps[c]));
  I.clumps = std::move(kept);
  I.permute(keep);
  for (auto& b : I.body)
    if (b >= 0) b = renumbered[static_cast<std::size_t>(b)];
  I.refreshClumpIndex();
  I.force_rebuild = true;
  I.prepared = false;
  return removed;
}

void Simulation::step(int64_t nsteps) {
  auto& I = *impl_;
  I.prepare();
  for (int64_t s = 0; s < nsteps; ++s) I.oneStep();
}

double Simulation::timeStep() {
  impl_->prepare();
  return impl_->dt;
}

double Simulation::rayleighStep() const {
  const auto& I = *impl_;
  double tr = std::numeric_limits<double>::infinity();
  for (int i = 0; i < I.n(); ++i) {
    const auto& ma = I.materials.material(I.mat[i]);
    tr = std::min(tr, rayleighTimeStep(I.r[i], ma.density_kg_per_m3, ma.shear_modulus_pa, ma.poisson_ratio));
  }
  return tr;
}

double Simulation::time() const { return impl_->time; }
int64_t Simulation::stepCount() const { return impl_->steps; }
int Simulation::sphereCount() const { return impl_->n(); }
const std::vector<Eigen::Vector3d>& Simulation::positions() const { return impl_->x; }
const std::vector<Eigen::Vector3d>& Simulation::velocities() const { return impl_->v; }
const std::vector<Eigen::Vector3d>& Simulation::angularVelocities() const { return impl_->w; }
const std::vector<double>& Simulation::radii() const { return impl_->r; }
const std::vector<int32_t>& Simulation::ids() const { return impl_->id; }
const std::vector<int32_t>& Simulation::sphereMaterials() const { return impl_->mat; }
const std::vector<int32_t>& Simulation::sphereClump() const { return impl_->body; }
int Simulation::clumpCount() const { return static_cast<int>(impl_->clumps.size()); }
int Simulation::meshCount() const { return static_cast<int>(impl_->meshes.size()); }
const SimulationStats& Simulation::stats() const { return impl_->stats; }
const MaterialTable& Simulation::materials() const { return impl_->materials; }
const SimulationConfig& Simulation::config() const { return impl_->cfg; }

int Simulation::indexOfId(int i) const {
  return i >= 0 && i < static_cast<int>(impl_->idx_of_id.size()) ? impl_->idx_of_id[i] : -1;
}

BodyKinematics Simulation::clumpState(int c) const {
  if (c < 0 || c >= clumpCount()) throw std::out_of_range("clump index " + std::to_string(c));
  const auto& cl = impl_->clumps[c];
  BodyKinematics k;
  k.position = cl.x;
  k.orientation = cl.q;
  k.velocity = cl.v;
  k.angular_velocity = cl.w;
  return k;
}

double Simulation::clumpMass(int c) const {
  if (c < 0 || c >= clumpCount()) throw std::out_of_range("clump index " + std::to_string(c));
  return impl_->clumps[c].mass;
}

const BodyKinematics& Simulation::meshKinematics(int mesh) const {
  if (mesh < 0 || mesh >= meshCount()) throw std::out_of_range("mesh index " + std::to_string(mesh));
  return impl_->meshes[mesh].kin;
}
Eigen::Vector3d Simulation::meshForce(int mesh) const {
  if (mesh < 0 || mesh >= meshCount()) throw std::out_of_range("mesh index " + std::to_string(mesh));
  return impl_->meshes[mesh].force;
}
Eigen::Vector3d Simulation::meshTorque(int mesh) const {
  if (mesh < 0 || mesh >= meshCount()) throw std::out_of_range("mesh index " + std::to_string(mesh));
  return impl_->meshes[mesh].torque;
}

double Simulation::kineticEnergy() const {
  const auto& I = *impl_;
  double e = 0.0;
  for (int i = 0; i < I.n(); ++i)
    if (I.body[i] < 0) e += 0.5 * I.m[i] * I.v[i].squaredNorm() + 0.5 / I.inv_i[i] * I.w[i].squaredNorm();
  for (const auto& c : I.clumps) {
    const Eigen::Vector3d wb = c.q.toRotationMatrix().transpose() * c.w;
    e += 0.5 * c.mass * c.v.squaredNorm() + 0.5 * wb.dot(c.inertia.cwiseProduct(wb));
  }
  return e;
}

double Simulation::maxSpeed() const {
  double s = 0.0;
  for (const auto& v : impl_->v) s = std::max(s, v.norm());
  return s;
}

double Simulation::coordinationNumber() const {
  const auto& I = *impl_;
  if (I.n() == 0) return 0.0;
  int64_t c = 0;
  for (size_t k = 0; k < I.touched.size(); ++k)
    if (I.touched[k] && I.nb_i[k] < I.n() && I.nb_j[k] < I.n()) {
      const double d = (I.x[I.nb_i[k]] - I.x[I.nb_j[k]]).norm();
      if (d < I.r[I.nb_i[k]] + I.r[I.nb_j[k]]) ++c;
    }
  return 2.0 * static_cast<double>(c) / I.n();
}

double Simulation::bytesPerSphere() const { return memoryAccount().total(); }

Simulation::MemoryAccount Simulation::memoryAccount() const {
  const auto& I = *impl_;
  MemoryAccount a;
  if (I.n() == 0) return a;
  auto b = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  a.sphere_arrays = b(I.x) + b(I.v) + b(I.w) + b(I.x_build) + b(I.r) + b(I.m) + b(I.inv_m) + b(I.inv_i) + b(I.id) +
                    b(I.mat) + b(I.body) + b(I.idx_of_id) + b(I.fresh) + b(I.gslot) + b(I.elem_slot) + b(I.elem_f) +
                    b(I.elem_t) + b(I.elem_mr);
  for (const auto& q : I.acc) a.thread_accumulators += b(q);
  a.pair_history = b(I.hist) + b(I.touched);
  a.geometry_history = b(I.gkey) + b(I.ghist) + b(I.geo_force) + b(I.geo_torque) + b(I.geo_rolling);
  a.neighbour_list = b(I.nb_i) + b(I.nb_j) + b(I.nb_start) + b(I.e_rstar) + b(I.e_ct) + b(I.e_pair) + b(I.geo_start) +
                     b(I.geo_tri);
  for (const auto& c : I.chunks) a.other += static_cast<double>(c.bytes());
  for (const auto& c : I.row_sums) a.other += b(c);
  for (const auto& e : I.effect_batches) a.other += static_cast<double>(e.bytes());
  a.other += b(I.own_effect) + b(I.partner_effect) + b(I.partner_start) + b(I.partner_pos);
  const double n = I.n();
  for (double* p : {&a.sphere_arrays, &a.thread_accumulators, &a.pair_history, &a.geometry_history, &a.neighbour_list, &a.other})
    *p /= n;
  return a;
}

uint64_t Simulation::stateHash() const {
  const auto& I = *impl_;
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) { h ^= c[k]; h *= 1099511628211ull; }
  };
  for (int idv = 0; idv < static_cast<int>(I.idx_of_id.size()); ++idv) {
    const int i = I.idx_of_id[idv];
    if (i < 0) continue;
    mix(&idv, sizeof(idv));
    mix(I.x[i].data(), 24); mix(I.v[i].data(), 24); mix(I.w[i].data(), 24);
  }
  for (const auto& c : I.clumps) {
    mix(c.x.data(), 24); mix(c.v.data(), 24); mix(c.w.data(), 24); mix(c.q.coeffs().data(), 32);
  }
  mix(&I.time, sizeof(I.time));
  return h;
}

}  // namespace soilbin_twin::dem
