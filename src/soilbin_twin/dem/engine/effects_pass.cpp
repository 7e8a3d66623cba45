// SPDX-License-Identifier: MIT
// Contact effects (effects/contact_effect.h) inside the threaded pair pass: each thread
// hands the effects its chunks of touching contacts as batches (particle pairs right after
// the pair kernel or the scalar pair loop, geometry contacts after the chunk's geometry
// pass), in buffers sized once. A geometry contact's effect force goes into the sphere's
// geometry force and the mesh's contact record at once; a pair's waits by list entry and
// the integration folds it into both spheres' sums in list order (foldPairEffects()), the
// order of the serial pass this replaced, so the results did not change.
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

// Every effect acting on this kind of contact adds its force to eb.force[0, n).
void runEffects(const std::vector<std::unique_ptr<ContactEffect>>& effects, EffectContacts skip, size_t n,
                EffectBatch& eb) {
  std::fill(eb.force.begin(), eb.force.begin() + n, Eigen::Vector3d::Zero());
  const ContactBatch b = eb.view(n);
  for (const auto& e : effects)
    if (e->contacts() != skip) e->accumulate(b, eb.force.data());
}

}  // namespace

void Simulation::Impl::effectsIndex() {
  const int N = n();
  const size_t M = nb_j.size();
  if (entry_effect_force.size() != M) {  // (at a rebuild only)
    entry_effect_force.resize(M);
    entry_effect_point.resize(M);
  }
  if (static_cast<int>(partner_start.size()) == N + 1) return;
  partner_start.assign(N + 1, 0);
  for (size_t k = 0; k < M; ++k) ++partner_start[nb_j[k] + 1];
  for (int s = 0; s < N; ++s) partner_start[s + 1] += partner_start[s];
  partner_entries.resize(M);
  std::vector<int32_t> fill(partner_start.begin(), partner_start.end() - 1);
  for (size_t k = 0; k < M; ++k) partner_entries[fill[nb_j[k]]++] = static_cast<int32_t>(k);  // ascending k
}

void Simulation::Impl::pairChunkEffects(const PairChunk& ch, int n, size_t S, EffectBatch& eb) {
  if (n == 0) return;
  eb.ensure(n);
  const double* in = ch.in.data();
  const double* out = ch.out.data();
  const double* co = ch.contact.data();
  for (int c = 0; c < n; ++c) {
    const int i = ch.ci[c], j = ch.cj[c];
    const Eigen::Vector3d nrm(co[detail::kNx * S + c], co[detail::kNy * S + c], co[detail::kNz * S + c]);
    const double delta = out[detail::kDelta * S + c];
    const Eigen::Vector3d ai = -(in[detail::kRi * S + c] - 0.5 * delta) * nrm;  // as the kernel's lever arm
    eb.particle[c] = i;
    eb.entry[c] = ch.ck[c];
    eb.material_i[c] = mat[i];
    eb.material_j[c] = mat[j];
    eb.geometry[c] = 0;
    eb.normal[c] = nrm;
    eb.overlap[c] = delta;
    eb.r_star[c] = in[detail::kRstar * S + c];
    eb.point[c] = x[i] + ai;
    eb.v_rel[c] = Eigen::Vector3d(co[detail::kVrx * S + c], co[detail::kVry * S + c], co[detail::kVrz * S + c]);
  }
  pairBatchEffects(n, eb);
}

// The pairs' effect forces wait by list entry until the integration folds them into each
// sphere's sums (foldPairEffects()): then every sphere receives them in list order after
// all of thread 0's base forces, whichever thread evaluated them, so the results depend on
// the thread count only as the base forces' do.
void Simulation::Impl::pairBatchEffects(size_t n, EffectBatch& eb) {
  if (n == 0) return;
  runEffects(effects, EffectContacts::kGeometry, n, eb);
  for (size_t c = 0; c < n; ++c) {
    entry_effect_force[eb.entry[c]] = eb.force[c];
    entry_effect_point[eb.entry[c]] = eb.point[c];
  }
}

// In list order: first the entries where s is the partner j (rows before s), then s's own
// row; the torque about s's centre from the contact point.
void Simulation::Impl::foldPairEffects(int s, const Eigen::Vector3d& xs, Acc& q) const {
  for (int p = partner_start[s]; p < partner_start[s + 1]; ++p) {
    const int k = partner_entries[p];
    if (!touched[k]) continue;
    const Eigen::Vector3d& add = entry_effect_force[k];
    q.f -= add;
    q.t -= (entry_effect_point[k] - xs).cross(add);
  }
  for (int k = nb_start[s]; k < nb_start[s + 1]; ++k) {
    if (!touched[k]) continue;
    const Eigen::Vector3d& add = entry_effect_force[k];
    q.f += add;
    q.t += (entry_effect_point[k] - xs).cross(add);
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
  runEffects(effects, EffectContacts::kParticlePairs, n, eb);
  for (size_t c = 0; c < n; ++c) {
    GeoRecord& g = rec[from + c];
    const Eigen::Vector3d& add = eb.force[c];
    geo_force[g.particle] += add;
    geo_torque[g.particle] += (g.point - x[g.particle]).cross(add);
    g.force += add;
  }
}

}  // namespace soilbin_twin::dem
