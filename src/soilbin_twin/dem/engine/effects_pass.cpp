// SPDX-License-Identifier: MIT
// Contact effects (effects/contact_effect.h) inside the threaded pair pass: each thread
// hands the effects its chunks of touching contacts as batches (particle pairs right after
// the pair kernel or the scalar pair loop, geometry contacts after the chunk's geometry
// pass), in buffers sized once. A geometry contact's effect force goes into the sphere's
// geometry force and the mesh's contact record at once; a pair's waits by list entry and
// the integration folds it into both spheres' sums in list order (integrateRangeT() in
// pair_pass.cpp), the order of the serial pass this replaced, so the results did not change.
#include "soilbin_twin/dem/engine/engine_state.h"

namespace soilbin_twin::dem {

using namespace engine;

void EffectBatch::ensure(size_t n) {
  if (particle.size() >= n) return;
  particle.resize(n); entry.resize(n); material_i.resize(n); material_j.resize(n); geometry.resize(n);
  normal.resize(n); point.resize(n); v_rel.resize(n); force.resize(n); overlap.resize(n); r_star.resize(n);
}

ContactBatch EffectBatch::view(size_t n) const {
  ContactBatch b;
  b.size = n;
  b.particle = particle.data(); b.material_i = material_i.data(); b.material_j = material_j.data();
  b.geometry = geometry.data(); b.normal = normal.data(); b.overlap = overlap.data(); b.r_star = r_star.data();
  b.point = point.data(); b.v_rel = v_rel.data();
  return b;
}

size_t EffectBatch::bytes() const {
  return (particle.capacity() + entry.capacity() + material_i.capacity() + material_j.capacity()) * sizeof(int32_t) +
         geometry.capacity() + (normal.capacity() + point.capacity() + v_rel.capacity() + force.capacity()) * sizeof(Eigen::Vector3d) +
         (overlap.capacity() + r_star.capacity()) * sizeof(double);
}

void Simulation::Impl::useEffects() {
  pair_effects = geometry_effects = false;
  for (const auto& e : effects) {
    const EffectContacts c = e->contacts();
    pair_effects = pair_effects || c != EffectContacts::kGeometry;
    geometry_effects = geometry_effects || c != EffectContacts::kParticlePairs;
  }
  effect_batches.resize(effects.empty() ? 0 : threads);
}

namespace {

// Every effect acting on this kind of contact (all but `skip`) adds its force to force[0, b.size).
void runEffects(const std::vector<std::unique_ptr<ContactEffect>>& effects, EffectContacts skip, const ContactBatch& b,
                Eigen::Vector3d* force) {
  std::fill(force, force + b.size, Eigen::Vector3d::Zero());
  for (const auto& e : effects)
    if (e->contacts() != skip) e->accumulate(b, force);
}

// Entry k (spheres i, j) touches with effect force `force` at `point`: its two records
// (effectsIndex()). The torques are those the integration's fold computed from the contact
// point before: x_i and x_j do not change between the pair pass and their integration.
struct PairEffectStore {
  const Eigen::Vector3d* x;
  EntryEffect* own;
  EntryEffect* partner;
  const int32_t* partner_pos;
  void operator()(int k, int i, int j, const Eigen::Vector3d& point, const Eigen::Vector3d& force) const {
    own[k] = EntryEffect{force, (point - x[i]).cross(force)};
    partner[partner_pos[k]] = EntryEffect{force, (point - x[j]).cross(force)};
  }
};

}  // namespace

// At a rebuild (or any invalidateCaches()): the partner index, and every entry's effect
// records set to +0. From then on an entry's records are nonzero only while it touches:
// the pair passes write them for every touching pair (PairEffectStore) and set them back
// to +0 when the pair comes apart (clearPairEffect(), pair_pass.cpp), so the integration
// adds every record of a sphere without testing touched[k]. That adds +-0 where the old
// fold skipped: the same bits, because the sums it adds to are never -0 (they start at +0,
// and x + y or x - y is -0 in round to nearest only when x is -0).
void Simulation::Impl::effectsIndex() {
  const int N = n();
  const size_t M = nb_j.size();
  if (static_cast<int>(partner_start.size()) == N + 1) return;
  const EntryEffect zero{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  own_effect.assign(M, zero);
  partner_effect.assign(M, zero);
  partner_start.assign(N + 1, 0);
  for (size_t k = 0; k < M; ++k) ++partner_start[nb_j[k] + 1];
  for (int s = 0; s < N; ++s) partner_start[s + 1] += partner_start[s];
  partner_pos.resize(M);
  std::vector<int32_t> fill(partner_start.begin(), partner_start.end() - 1);
  for (size_t k = 0; k < M; ++k) partner_pos[k] = fill[nb_j[k]]++;  // ascending k for each partner
}

// The kernel chunk's touching pairs: particle, overlap and r* are read where the chunk
// holds them.
void Simulation::Impl::pairChunkEffects(const PairChunk& ch, int n, size_t S, EffectBatch& eb) {
  if (n == 0) return;
  eb.ensure(n);
  const double* in = ch.in.data();
  const double* out = ch.out.data();
  const double* co = ch.contact.data();
  const int32_t* Ci = ch.ci.data();
  const int32_t* Cj = ch.cj.data();
  const int32_t* Ck = ch.ck.data();
  const int32_t* Mat = mat.data();
  const Eigen::Vector3d* X = x.data();
  for (int c = 0; c < n; ++c) {
    const int i = Ci[c];
    const Eigen::Vector3d nrm(co[detail::kNx * S + c], co[detail::kNy * S + c], co[detail::kNz * S + c]);
    const double delta = out[detail::kDelta * S + c];
    const Eigen::Vector3d ai = -(in[detail::kRi * S + c] - 0.5 * delta) * nrm;  // as the kernel's lever arm
    const Eigen::Vector3d point = X[i] + ai;
    eb.material_i[c] = Mat[i];
    eb.material_j[c] = Mat[Cj[c]];
    eb.geometry[c] = 0;
    eb.normal[c] = nrm;
    eb.point[c] = point;
    eb.v_rel[c] = Eigen::Vector3d(co[detail::kVrx * S + c], co[detail::kVry * S + c], co[detail::kVrz * S + c]);
  }
  ContactBatch b = eb.view(n);
  b.particle = Ci;
  b.overlap = out + detail::kDelta * S;
  b.r_star = in + detail::kRstar * S;
  runEffects(effects, EffectContacts::kGeometry, b, eb.force.data());
  const PairEffectStore store{X, own_effect.data(), partner_effect.data(), partner_pos.data()};
  for (int c = 0; c < n; ++c) store(Ck[c], Ci[c], Cj[c], eb.point[c], eb.force[c]);
}

// The pairs' effect forces wait by list entry until the integration folds them into each
// sphere's sums (integrateRangeT()): then every sphere receives them in list order after
// all of thread 0's base forces, whichever thread evaluated them, so the results depend on
// the thread count only as the base forces' do.
void Simulation::Impl::pairBatchEffects(size_t n, EffectBatch& eb) {
  if (n == 0) return;
  runEffects(effects, EffectContacts::kGeometry, eb.view(n), eb.force.data());
  const PairEffectStore store{x.data(), own_effect.data(), partner_effect.data(), partner_pos.data()};
  for (size_t c = 0; c < n; ++c) {
    const int k = eb.entry[c];
    store(k, nb_i[k], nb_j[k], eb.point[c], eb.force[c]);
  }
}

void Simulation::Impl::geometryEffects(std::vector<GeoRecord>& rec, size_t from, EffectBatch& eb) {
  const size_t n = rec.size() - from;
  if (n == 0) return;
  eb.ensure(n);
  for (size_t c = 0; c < n; ++c) {
    const GeoRecord& g = rec[from + c];
    eb.particle[c] = g.particle;
    eb.entry[c] = -1;
    eb.material_i[c] = mat[g.particle];
    eb.material_j[c] = g.material_j;
    eb.geometry[c] = 1;
    eb.normal[c] = g.n;
    eb.overlap[c] = g.overlap;
    eb.r_star[c] = g.r_star;
    eb.point[c] = g.point;
    eb.v_rel[c] = g.v_rel;
  }
  runEffects(effects, EffectContacts::kParticlePairs, eb.view(n), eb.force.data());
  for (size_t c = 0; c < n; ++c) {
    GeoRecord& g = rec[from + c];
    const Eigen::Vector3d& add = eb.force[c];
    const int32_t s = gslot[g.particle];  // (> 0: it touches)
    geo_force[s] += add;
    geo_torque[s] += (g.point - x[g.particle]).cross(add);
    g.force += add;
  }
}

}  // namespace soilbin_twin::dem
