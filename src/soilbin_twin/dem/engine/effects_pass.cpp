// SPDX-License-Identifier: MIT
// Contact effects (effects/contact_effect.h) inside the threaded pair pass: each thread
// hands the effects its chunks of touching contacts as batches (particle pairs right after
// the pair kernel or the scalar pair loop, geometry contacts after the chunk's geometry
// pass), in buffers sized once, and applies their forces at the contact points before any
// of the chunk's spheres is integrated. A pair's effect force goes into the thread's own
// accumulator like the pair's base force, a geometry contact's into the sphere's geometry
// force and the mesh's contact record.
#include "soilbin_twin/dem/engine/engine_state.h"

namespace soilbin_twin::dem {

using namespace engine;

void EffectBatch::ensure(size_t n) {
  if (particle.size() >= n) return;
  particle.resize(n); partner.resize(n); material_i.resize(n); material_j.resize(n); geometry.resize(n);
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
  return (particle.capacity() + partner.capacity() + material_i.capacity() + material_j.capacity()) * sizeof(int32_t) +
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

void Simulation::Impl::pairChunkEffects(const PairChunk& ch, int n, size_t S, Acc* A, EffectBatch& eb) {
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
    eb.partner[c] = j;
    eb.material_i[c] = mat[i];
    eb.material_j[c] = mat[j];
    eb.geometry[c] = 0;
    eb.normal[c] = nrm;
    eb.overlap[c] = delta;
    eb.r_star[c] = in[detail::kRstar * S + c];
    eb.point[c] = x[i] + ai;
    eb.v_rel[c] = Eigen::Vector3d(co[detail::kVrx * S + c], co[detail::kVry * S + c], co[detail::kVrz * S + c]);
  }
  pairBatchEffects(n, A, eb);
}

void Simulation::Impl::pairBatchEffects(size_t n, Acc* A, EffectBatch& eb) {
  if (n == 0) return;
  runEffects(effects, EffectContacts::kGeometry, n, eb);
  for (size_t c = 0; c < n; ++c) {
    const int i = eb.particle[c], j = eb.partner[c];
    const Eigen::Vector3d& add = eb.force[c];
    const Eigen::Vector3d& pt = eb.point[c];
    A[i].f += add;
    A[i].t += (pt - x[i]).cross(add);
    A[j].f -= add;
    A[j].t -= (pt - x[j]).cross(add);
  }
}

void Simulation::Impl::geometryEffects(std::vector<GeoRecord>& rec, size_t from, EffectBatch& eb) {
  const size_t n = rec.size() - from;
  if (n == 0) return;
  eb.ensure(n);
  for (size_t c = 0; c < n; ++c) {
    const GeoRecord& g = rec[from + c];
    eb.particle[c] = g.particle;
    eb.partner[c] = static_cast<int32_t>(from + c);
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
