// SPDX-License-Identifier: MIT
// The particle-pair pass and the integration fused into it: the scalar pair loop and the
// SIMD path (chunks of touching pairs through the pair kernel, accumulated in list order),
// each sphere's geometry contacts and the contact effects (effects_pass.cpp) in the same
// pass, and the semi-implicit Euler update of the free spheres (on the fly after their
// chunk where no other thread can still add to them, the rest after the barrier).
#include "soilbin_twin/dem/engine/engine_state.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace soilbin_twin::dem {

using namespace engine;

// Pair and geometry contacts, effects included: pairSetup() before the threads start,
// pairPhase() by every thread of the team, then the integration, in one parallel region
// (forcesAndIntegration()).
void Simulation::Impl::pairSetup() {  // shared inputs of the pair phase
  const int N = n();
  for (auto& a : acc) a.resize(N);
  for (auto& rc : records) rc.clear();
  if (simd_pairs) {
    if (max_row < 0) {
      max_row = 0;
      for (int i = 0; i < N; ++i) max_row = std::max(max_row, nb_start[i + 1] - nb_start[i]);
    }
    if (e_rstar.size() != nb_j.size()) entryConstants();  // (sizes e_ct and e_pair too)
    usePartition(threads);  // the team size asked for; pairPhase() redoes it if the team differs
  }
  if (!geo_slots_valid) assignGeometrySlots();  // (after a checkpoint load or a new plane, without a rebuild)
  if (pair_effects) effectsIndex();
}

// Per list entry constants of the pair path, from the law's owners (contact_law.h):
// r* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j), c_t = tangentialDamping().
// Radii and masses only change with a rebuild, so they are computed once per rebuild.
void Simulation::Impl::entryConstants() {
  const int64_t M = static_cast<int64_t>(nb_j.size());
  e_rstar.resize(M);
  e_ct.resize(M);
  e_pair.resize(M);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t k = 0; k < M; ++k) {
    const int i = nb_i[k], j = nb_j[k];
    const double rs = r[i] + r[j];
    const double r_star = r[i] * r[j] / rs;
    const double m_star = m[i] * m[j] / (m[i] + m[j]);
    e_rstar[k] = r_star;
    e_ct[k] = tangentialDamping(law[mat[i] * material_count + mat[j]], r_star, m_star);
    e_pair[k] = mat[i] * material_count + mat[j];
  }
}

// One thread's share of the pair phase (inside a parallel region; needs geometryOf()
// for the wall and mesh contacts and the effects pass). Callers that read the
// accumulators of other threads next put a barrier after it. The SIMD path also
// integrates the spheres of its rows that no other thread's accumulator covers, chunk by
// chunk while their data are in cache, and returns true: the rest are left to
// integrateDeferred() after the barrier.
bool Simulation::Impl::pairPhase(int64_t& touching, int64_t& geo_count, double* md2) {
  const int N = n();
  const auto& opt = cfg.model;
  const double maxov = kernel_max_overlap;
  {
    const int tid = omp_get_thread_num();
    Flag& fl = flags[tid];
    auto& rec = records[tid];
    GeoScratch scratch;
    Acc* A = acc[tid].data();
    if (!simd_pairs || omp_get_num_threads() != threads) {  // (the same in every thread)
#pragma omp single
      usePartition(omp_get_num_threads());
    }  // (barrier)
    std::fill(A + acc_lo[tid], A + acc_hi[tid], Acc{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0});
    if (simd_pairs) {
      OnTheFlyIntegration otf;
      otf.in = integrationInputs();
      otf.from = deferredEnd(tid);
      otf.fl = &iflags[tid];
      otf.md2 = md2;
      pairBlockSimd(part[tid], part[tid + 1], tid, A, fl, rec, scratch, touching, geo_count, &otf);
      return true;
    }
    // the effects' batches: this thread's touching pairs (eb) and geometry records since geo_from
    engine::EffectBatch* eb = effects.empty() ? nullptr : &effect_batches[tid];
    size_t batched = 0, geo_from = rec.size();
    auto flushEffects = [&]() {
      if (pair_effects) pairBatchEffects(batched, *eb);
      if (geometry_effects) geometryEffects(rec, geo_from, *eb);
      batched = 0;
      geo_from = rec.size();
    };
    auto pairRow = [&](int i) {
      const Eigen::Vector3d xi = x[i], vi = v[i], wi = w[i];
      Eigen::Vector3d Fi = Eigen::Vector3d::Zero(), Ti = Eigen::Vector3d::Zero();
      double Mi = 0.0;
      const double ri = r[i], mi = m[i];
      const int mati = mat[i];
      for (int k = nb_start[i]; k < nb_start[i + 1]; ++k) {
        const int j = nb_j[k];
        const Eigen::Vector3d d = xi - x[j];
        const double rs = ri + r[j];
        const double d2 = d.squaredNorm();
        double* h = &hist[static_cast<size_t>(k) * history_size];
        if (d2 >= rs * rs) {
          if (touched[k]) {
            std::fill(h, h + history_size, 0.0);
            touched[k] = 0;
            if (pair_effects) clearPairEffect(k);  // (effectsIndex())
          }
          continue;
        }
        detail::SpherePair<detail::ScalarLanes> sp;
        detail::spherePair<detail::ScalarLanes>(detail::lanes(d), d2, ri, r[j], detail::lanes(vi), detail::lanes(wi),
                                                detail::lanes(v[j]), detail::lanes(w[j]), maxov, sp);
        if (sp.too_deep && beyondGuard(mati * material_count + mat[j], sp.delta, std::min(ri, r[j])))
          fl.set(i, kOverlap, sp.delta, kPartnerSphere, j);
        ContactGeometry g;
        g.delta = sp.delta;
        g.n = detail::eigen(sp.n);
        const Eigen::Vector3d ai = detail::eigen(sp.arm_i);
        const Eigen::Vector3d aj = detail::eigen(sp.arm_j);
        const Eigen::Vector3d point = xi + ai;
        g.v_rel = detail::eigen(sp.v_rel);
        g.w_rel = wi - w[j];
        g.r_star = ri * r[j] / rs;
        g.m_star = mi * m[j] / (mi + m[j]);
        g.arm_i = armTo(i, point, ri - 0.5 * g.delta);
        g.arm_j = armTo(j, point, r[j] - 0.5 * g.delta);
        ContactResult out;
        const LawConstants& lc = law[mati * material_count + mat[j]];
        contactForce(lc, tangentialDamping(lc, g.r_star, g.m_star), opt, g, dt, h, out);
        Fi += out.force;
        Ti += ai.cross(out.force) + out.torque_i;
        Mi += out.rolling_i;
        Acc& aj_acc = A[j];
        aj_acc.f -= out.force;
        aj_acc.t -= aj.cross(out.force) + out.torque_i;
        aj_acc.mr += out.rolling_j;
        touched[k] = 1;
        ++touching;
        if (pair_effects) {
          eb->ensure(batched + 1);
          eb->particle[batched] = i;
          eb->entry[batched] = k;
          eb->material_i[batched] = mati;
          eb->material_j[batched] = mat[j];
          eb->geometry[batched] = 0;
          eb->normal[batched] = g.n;
          eb->overlap[batched] = g.delta;
          eb->r_star[batched] = g.r_star;
          eb->point[batched] = point;
          eb->v_rel[batched] = g.v_rel;
          ++batched;
        }
      }
      A[i].f += Fi;
      A[i].t += Ti;
      A[i].mr += Mi;
      if (gslot[i] > 0) geo_count += geometryOf(i, fl, rec, scratch);
      if (eb && (batched >= static_cast<size_t>(kChunkTarget) || rec.size() - geo_from >= 256)) flushEffects();
    };
    if (row_blocks) {  // the SIMD path's rows (SimulationConfig::simd_pair_kernel false): its sums, to the bit
      for (int i = part[tid]; i < part[tid + 1]; ++i) pairRow(i);
    } else {
#pragma omp for schedule(static) nowait
      for (int i = 0; i < N; ++i) pairRow(i);
    }
    if (eb) flushEffects();  // (nowait: the caller's barrier follows)
  }
  return false;
}

// Particle pairs of the rows [b, e) through the SIMD kernel, then their geometry
// contacts. Same operations in the same order as the scalar loop in pairPhase(): the
// kernel evaluates contactForce() per lane (pair_kernel.h), the accumulation below adds
// in list order. A chunk holds whole rows (about kChunkTarget list entries); every loop
// runs flat over entries or contacts, without a per-row inner loop (its exit is a
// mispredicted branch per row).
void Simulation::Impl::pairBlockSimd(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                   int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf) {
  const bool fixed = kChunkTarget + max_row + 4 <= kFixedCap;
  if (cfg.model.rolling_model == RollingModel::kEpsd) {
    if (fixed) pairBlockSimdT<kFixedCap, true>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
    else pairBlockSimdT<0, true>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
  } else {
    if (fixed) pairBlockSimdT<kFixedCap, false>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
    else pairBlockSimdT<0, false>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
  }
}

// kCap 0: the stride is ch.cap at run time; kEpsd: RollingModel::kEpsd (7 history doubles
// per entry, the rolling spring torque through the kernel), else 4
template <int kCap, bool kEpsd>
void Simulation::Impl::pairBlockSimdT(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                                        int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf) {
  constexpr int HS = kEpsd ? kHistorySizeEpsd : kHistorySizeBase;  // = history_size
  constexpr int kFields = kEpsd ? detail::kInFieldsEpsd : detail::kInFields;
  PairChunk& ch = chunks[tid];
  if (kCap > 0) {  // (kEpsd is the configuration's: the same at every call)
    if (ch.cap != kCap) ch.reserve(kCap, pair_effects, kEpsd);
  } else if (ch.cap < kChunkTarget + max_row + 4) {
    ch.reserve(kChunkTarget + max_row + 4, pair_effects, kEpsd);
  }
  engine::EffectBatch* eb = effects.empty() ? nullptr : &effect_batches[tid];
  auto& row_f = row_sums[tid];
  if (static_cast<int>(row_f.size()) < kChunkTarget) row_f.resize(kChunkTarget);
  detail::PairKernelArgs ka;
  ka.coef = law.data();
  ka.dt = dt;
  ka.cohesion_area = cfg.model.cohesion_area;
  ka.epsd = kEpsd;
  ka.max_overlap_fraction = kernel_max_overlap;
  const bool any_clump = !clumps.empty();
  const size_t S = kCap > 0 ? static_cast<size_t>(kCap) : static_cast<size_t>(ch.cap);
  double* in = ch.in.data();         // shared with the kernel: not restrict
  const double* out = ch.out.data();
  const Eigen::Vector3d* __restrict X = x.data();
  const Eigen::Vector3d* __restrict V = v.data();
  const Eigen::Vector3d* __restrict W = w.data();
  const double* __restrict R = r.data();
  const double* __restrict ERs = e_rstar.data();
  const double* __restrict ECt = e_ct.data();
  const int32_t* __restrict EPair = e_pair.data();
  const int32_t* __restrict Body = body.data();
  const int32_t* __restrict NbS = nb_start.data();
  const int32_t* __restrict NbI = nb_i.data();
  const int32_t* __restrict NbJ = nb_j.data();
  uint8_t* __restrict Tch = touched.data();
  double* __restrict H = hist.data();
  int32_t* __restrict Ci = ch.ci.data();
  int32_t* __restrict Cj = ch.cj.data();
  int32_t* __restrict Ck = ch.ck.data();
  int32_t* Cp = ch.cpair.data();  // read by the kernel
  ChunkRowSum* __restrict RowF = row_f.data();
  const int32_t* GSlot = gslot.data();
  const int64_t* GKey = gkey.data();
  const double* GHist = ghist.data();
  const bool rolling = cfg.model.rolling_model == RollingModel::kConstantTorque;
  int row = b;
  while (row < e) {
    // rows [row0, row): at most kChunkTarget rows, about kChunkTarget entries
    const int row0 = row;
    const int k0 = NbS[row0];
    // (the first row r with NbS[r] - k0 >= kChunkTarget, NbS is sorted: a binary search)
    row = static_cast<int>(std::lower_bound(NbS + row0, NbS + std::min(e, row0 + kChunkTarget), k0 + kChunkTarget) - NbS);
    const int k1 = NbS[row];
    // the geometry slots of this chunk's spheres near geometry, read at its end: sparse
    // (about one sphere in eight), so the hardware prefetcher does not fetch them
    for (int i = row0; i < row; ++i)
      if (const size_t s = static_cast<size_t>(GSlot[i])) {
        __builtin_prefetch(GKey + s * kGeoSlots);
        __builtin_prefetch(GHist + s * kGeoSlots * HS);
      }
    // pass A: separation test, touching pairs compacted without a branch (slot n is
    // written always and kept only if touching); separated ones lose their history
    int n = 0;
    for (int k = k0; k < k1; ++k) {
      const int i = NbI[k], j = NbJ[k];
      const Eigen::Vector3d d = X[i] - X[j];
      const double rs = R[i] + R[j];
      const double d2 = d.squaredNorm();
      const bool apart = d2 >= rs * rs;
      __builtin_prefetch(H + static_cast<size_t>(k) * HS);  // read in pass B, written after the kernel
      if (apart & (Tch[k] != 0)) {
        std::fill(H + static_cast<size_t>(k) * HS, H + static_cast<size_t>(k + 1) * HS, 0.0);
        Tch[k] = 0;
        if (pair_effects) clearPairEffect(k);  // (effectsIndex())
      }
      double* col = in + n;
      col[detail::kDx * S] = d.x(); col[detail::kDy * S] = d.y(); col[detail::kDz * S] = d.z(); col[detail::kD2 * S] = d2;
      Ci[n] = i; Cj[n] = j; Ck[n] = k;
      n += apart ? 0 : 1;
    }
    // pass B: the rest of each touching pair's input
    // locals: the int stores to Cp could alias members
    const int pair0 = n > 0 ? EPair[Ck[0]] : 0;
    bool uniform = true;
    for (int c = 0; c < n; ++c) {
      const int i = Ci[c], j = Cj[c];
      double* col = in + c;
      col[detail::kRi * S] = R[i]; col[detail::kRj * S] = R[j];
      col[detail::kRstar * S] = ERs[Ck[c]]; col[detail::kCt * S] = ECt[Ck[c]];
      col[detail::kVix * S] = V[i].x(); col[detail::kViy * S] = V[i].y(); col[detail::kViz * S] = V[i].z();
      col[detail::kVjx * S] = V[j].x(); col[detail::kVjy * S] = V[j].y(); col[detail::kVjz * S] = V[j].z();
      col[detail::kWix * S] = W[i].x(); col[detail::kWiy * S] = W[i].y(); col[detail::kWiz * S] = W[i].z();
      col[detail::kWjx * S] = W[j].x(); col[detail::kWjy * S] = W[j].y(); col[detail::kWjz * S] = W[j].z();
      const double* h = H + static_cast<size_t>(Ck[c]) * HS;
      col[detail::kH0 * S] = h[0]; col[detail::kH1 * S] = h[1]; col[detail::kH2 * S] = h[2]; col[detail::kH3 * S] = h[3];
      if constexpr (kEpsd) {
        col[detail::kH4 * S] = h[4]; col[detail::kH5 * S] = h[5]; col[detail::kH6 * S] = h[6];
      }
      const int p = EPair[Ck[c]];  // Mat[i] * material_count + Mat[j]
      Cp[c] = p;
      uniform = uniform && p == pair0;
    }
    if (n > 0) {
      for (int c = n; c < ((n + 3) & ~3); ++c) {  // padding lanes: copies of the last contact
        for (int f = 0; f < kFields; ++f) in[f * S + c] = in[f * S + n - 1];
        Cp[c] = Cp[n - 1];
      }
      ka.n = n;
      ka.cap = ch.cap;
      ka.in = in;
      ka.out = ch.out.data();
      ka.cpair = Cp;
      ka.uniform = uniform;
      ka.pair = pair0;
      ka.contact_out = pair_effects ? ch.contact.data() : nullptr;
      detail::pairKernel(ka);
      // accumulate in list order, exactly as the scalar loop: the sums of row i over
      // its own entries (Fi = 0 + F1 + F2 ...) go to RowF[i - row0]; the partners' sums
      // A[j] -= F directly. A[i] += Fi for every row at the end (adding +0 to a row
      // without contacts changes nothing: A never holds -0).
      std::fill(RowF, RowF + (row - row0), ChunkRowSum{});
      const double uniform_mu_r = uniform ? law[pair0].mu_r : -1.0;
      // one copy of the loop without the clump-arm code (no clumps: the common case)
      auto scatter = [&](auto clump_tag) {
        constexpr bool kClump = decltype(clump_tag)::value;
        double fix = 0.0, fiy = 0.0, fiz = 0.0, tix = 0.0, tiy = 0.0, tiz = 0.0, mi = 0.0;  // Fi, Ti, Mi
        int prev = -1;
        for (int c = 0; c < n; ++c) {
          const int i = Ci[c], j = Cj[c], k = Ck[c];
          const bool first = i != prev;
          prev = i;
          double* h = H + static_cast<size_t>(k) * HS;
          h[0] = out[detail::kO0 * S + c]; h[1] = out[detail::kO1 * S + c];
          h[2] = out[detail::kO2 * S + c]; h[3] = out[detail::kO3 * S + c];
          if constexpr (kEpsd) {
            h[4] = out[detail::kO4 * S + c]; h[5] = out[detail::kO5 * S + c]; h[6] = out[detail::kO6 * S + c];
          }
          const double delta = out[detail::kDelta * S + c], fs = out[detail::kFs * S + c];
          if (out[detail::kOverlapFlag * S + c] != 0.0 && beyondGuard(EPair[k], delta, std::min(r[i], r[j])))
            fl.set(i, kOverlap, delta, kPartnerSphere, j);
          const Eigen::Vector3d F(out[detail::kFx * S + c], out[detail::kFy * S + c], out[detail::kFz * S + c]);
          const Eigen::Vector3d tI(out[detail::kTix * S + c], out[detail::kTiy * S + c], out[detail::kTiz * S + c]);
          const Eigen::Vector3d tJ(out[detail::kTjx * S + c], out[detail::kTjy * S + c], out[detail::kTjz * S + c]);
          double roll_i = 0.0, roll_j = 0.0;
          const double mu_r = uniform_mu_r >= 0.0 ? uniform_mu_r : law[Cp[c]].mu_r;
          if (rolling && mu_r > 0.0) {
            const double ri = in[detail::kRi * S + c], rj = in[detail::kRj * S + c];  // R[i], R[j]
            double arm_i = ri - 0.5 * delta, arm_j = rj - 0.5 * delta;
            if (kClump && (Body[i] >= 0 || Body[j] >= 0)) {  // clump elements: arm to the clump's centre of mass
              const Eigen::Vector3d d(in[detail::kDx * S + c], in[detail::kDy * S + c], in[detail::kDz * S + c]);
              const double dist = std::sqrt(in[detail::kD2 * S + c]);
              const Eigen::Vector3d nrm = dist > 0.0 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitZ();
              const Eigen::Vector3d point = X[i] + (-(R[i] - 0.5 * delta) * nrm);
              arm_i = armTo(i, point, arm_i);
              arm_j = armTo(j, point, arm_j);
            }
            roll_i = detail::rollingTorque<detail::ScalarLanes>(mu_r, fs, arm_i);
            roll_j = detail::rollingTorque<detail::ScalarLanes>(mu_r, fs, arm_j);
          }
          // Fi = 0 + F1 + F2 ... per row, as scalars (selects, no branch, no stack round trip)
          fix = (first ? 0.0 : fix) + F.x(); fiy = (first ? 0.0 : fiy) + F.y(); fiz = (first ? 0.0 : fiz) + F.z();
          tix = (first ? 0.0 : tix) + tI.x(); tiy = (first ? 0.0 : tiy) + tI.y(); tiz = (first ? 0.0 : tiz) + tI.z();
          mi = (first ? 0.0 : mi) + roll_i;
          ChunkRowSum& rs = RowF[i - row0];
          rs.f = Eigen::Vector3d(fix, fiy, fiz);
          rs.t = Eigen::Vector3d(tix, tiy, tiz);
          rs.mr = mi;
          Acc& aj_acc = A[j];
          aj_acc.f -= F;
          aj_acc.t -= tJ;
          aj_acc.mr += roll_j;
          Tch[k] = 1;
        }
      };
      if (any_clump) scatter(std::true_type{});
      else scatter(std::false_type{});
      touching += n;
      for (int i = row0; i < row; ++i) {
        const ChunkRowSum& rs = RowF[i - row0];
        A[i].f += rs.f;
        A[i].t += rs.t;
        A[i].mr += rs.mr;
      }
      if (pair_effects) pairChunkEffects(ch, n, S, *eb);
    }
    const size_t geo_from = rec.size();
    for (int i = row0; i < row; ++i)
      if (GSlot[i] > 0) geo_count += geometryOf(i, fl, rec, scratch);
    if (geometry_effects) geometryEffects(rec, geo_from, *eb);
    // (a flagged contact stops it: the blow-up report shows the sphere before the step)
    if (otf && fl.reason == kNone && row > otf->from)
      integrateRange(std::max(row0, otf->from), row, otf->in, *otf->fl, *otf->md2);
  }
}

// Pair phase, then integration, in one parallel region (one fork and join per step). A
// flag raised by the pair phase skips the rest of the integration; checkFlags() then
// reports it (spheres integrated on the fly before it keep their new state).
void Simulation::Impl::forcesAndIntegration() {
  pairSetup();
  int64_t touching = 0, geo_count = 0;
  double md2 = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : touching, geo_count) reduction(max : md2)
  {
    const bool on_the_fly = pairPhase(touching, geo_count, &md2);
#pragma omp barrier
    bool flagged = false;
    for (const Flag& fl : flags) flagged = flagged || fl.reason != kNone;
    if (!flagged) {  // the same decision in every thread
      if (on_the_fly) integrateDeferred(md2);
      else integratePhase(md2);
    }
  }
  stats.touching_pairs = touching;
  stats.geometry_contacts = geo_count;
  max_disp2 = md2;
}

engine::IntegrationInputs Simulation::Impl::integrationInputs() const {  // after the partition of this pass
  const int na = acc_used;
  return IntegrationInputs{dt, cfg.max_speed_mps * cfg.max_speed_mps, cfg.gravity_m_per_s2, na, n(),
                           na == 1 && acc_lo[0] <= 0 && acc_hi[0] >= n(), pair_effects,
                           frozen_count > 0 ? frozen.data() : nullptr};
}

// Integration of the spheres [i0, i1) (free spheres; clump elements only store their
// force, torque and rolling torque for integrateClumps(); frozen spheres are skipped). Reads every thread's
// accumulator through acc_ptr, with pair effects thread 0's sums plus the effect forces
// by list entry; flags go to fl, the largest squared displacement since the last
// rebuild to md2.
void Simulation::Impl::integrateRange(int i0, int i1, const IntegrationInputs& in, Flag& fl, double& md2) {
  if (in.frozen) {  // an active region freezes some spheres (a copy of the loop without the test otherwise)
    if (in.pair_effects) integrateRangeT<true, true>(i0, i1, in, fl, md2);
    else integrateRangeT<false, true>(i0, i1, in, fl, md2);
  } else {
    if (in.pair_effects) integrateRangeT<true, false>(i0, i1, in, fl, md2);
    else integrateRangeT<false, false>(i0, i1, in, fl, md2);
  }
}

template <bool kPairEffects, bool kFrozen>
void Simulation::Impl::integrateRangeT(int i0, int i1, const IntegrationInputs& in, Flag& fl, double& md2) {
  const double h = in.h;
  const Eigen::Vector3d grav = in.grav;
  const double vmax2 = in.vmax2;
  const int na = in.na;
  const bool one_full = in.one_full;
  // raw pointers: no reload of the vectors' data after every store (same arithmetic)
  const Acc* const* acc_p = acc_ptr.data();
  const int* lo_a = acc_lo.data();
  const int* hi_a = acc_hi.data();
  Eigen::Vector3d* __restrict X = x.data();
  Eigen::Vector3d* __restrict V = v.data();
  Eigen::Vector3d* __restrict W = w.data();
  const Eigen::Vector3d* __restrict XB = x_build.data();
  const int32_t* __restrict GS = gslot.data();
  const Eigen::Vector3d* __restrict FG = geo_force.data();
  const Eigen::Vector3d* __restrict TG = geo_torque.data();
  const double* __restrict MRG = geo_rolling.data();
  const double* __restrict IM = inv_m.data();
  const double* __restrict II = inv_i.data();
  const int32_t* __restrict Body = body.data();
  const int32_t* __restrict Elem = elem_slot.data();
  const uint8_t* __restrict Frozen = in.frozen;
  // the pairs' effect forces by list entry and the partner index (kPairEffects)
  const int32_t* __restrict PS = partner_start.data();
  const int32_t* __restrict NbS = nb_start.data();
  const EntryEffect* __restrict OEff = own_effect.data();
  const EntryEffect* __restrict PEff = partner_effect.data();
  for (int i = i0; i < i1; ++i) {
    // frozen (active region): held where it is at rest; the forces of its active
    // neighbours on it are dropped, it is a fixed obstacle to them
    if constexpr (kFrozen)
      if (Frozen[i]) continue;
    const int32_t s = GS[i];  // 0: slot 0's zeros
    Eigen::Vector3d F = FG[s], T = TG[s];
    double Mr = MRG[s];
    if constexpr (kPairEffects) {
      // thread 0's sums, then the pairs' effect forces and torques in list order: the
      // entries where i is the partner j (rows before i: minus), then i's own row. Every
      // record is added: one not touching holds +0 (effectsIndex()), which leaves these
      // sums as they are. (Scalars: Eigen temporaries here go through the stack and stall.)
      double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, qmr = 0.0;
      if (one_full || (i >= lo_a[0] && i < hi_a[0])) {
        const Acc& q0 = acc_p[0][i];
        fx = q0.f.x(); fy = q0.f.y(); fz = q0.f.z();
        tx = q0.t.x(); ty = q0.t.y(); tz = q0.t.z();
        qmr = q0.mr;
      }
      for (int p = PS[i]; p < PS[i + 1]; ++p) {
        const EntryEffect& e = PEff[p];
        fx -= e.force.x(); fy -= e.force.y(); fz -= e.force.z();
        tx -= e.torque.x(); ty -= e.torque.y(); tz -= e.torque.z();
      }
      for (int k = NbS[i]; k < NbS[i + 1]; ++k) {
        const EntryEffect& e = OEff[k];
        fx += e.force.x(); fy += e.force.y(); fz += e.force.z();
        tx += e.torque.x(); ty += e.torque.y(); tz += e.torque.z();
      }
      const Eigen::Vector3d qf(fx, fy, fz), qt(tx, ty, tz);
      F += qf;
      T += qt;
      Mr += qmr;
      for (int a = 1; a < na; ++a) {
        if (i < lo_a[a] || i >= hi_a[a]) continue;  // +0 there
        const Acc& q = acc_p[a][i];
        F += q.f;
        T += q.t;
        Mr += q.mr;
      }
    } else if (one_full) {
      const Acc& q = acc_p[0][i];
      F += q.f;
      T += q.t;
      Mr += q.mr;
    } else {
      for (int a = 0; a < na; ++a) {  // fixed thread order: deterministic for a given thread count
        if (i < lo_a[a] || i >= hi_a[a]) continue;  // +0 there
        const Acc& q = acc_p[a][i];
        F += q.f;
        T += q.t;
        Mr += q.mr;
      }
    }
    if (Body[i] >= 0) {
      const int32_t e = Elem[i];
      elem_f[e] = F; elem_t[e] = T; elem_mr[e] = Mr;
      continue;
    }
    Eigen::Vector3d vi = V[i] + (F * IM[i] + grav) * h;
    Eigen::Vector3d wi = W[i] + T * (II[i] * h);
    if (Mr > 0.0) {  // the rolling torque takes |w| down by dw, to 0 at most
      const double dw = Mr * II[i] * h, wn2 = wi.squaredNorm(), dw2 = dw * dw;
      // Most spheres of a bed at rest stop here; the square root only where the squares
      // do not decide |w| <= dw. dw2 normal: 0.999999 * dw2, rounded twice, is below the
      // exact dw^2, so wn2 below it gives sqrt(wn2) <= dw exactly (the same branch).
      if (dw2 >= std::numeric_limits<double>::min() && wn2 < 0.999999 * dw2) {
        wi.setZero();
      } else {
        const double wn = std::sqrt(wn2);  // = wi.norm()
        wi = wn <= dw ? Eigen::Vector3d::Zero() : Eigen::Vector3d(wi * (1.0 - dw / wn));
      }
    }
    const Eigen::Vector3d xi = X[i] + vi * h;
    V[i] = vi;
    W[i] = wi;
    X[i] = xi;
    const double v2 = vi.squaredNorm();
    // x * 0 is NaN exactly when x is infinite or NaN: one test for "xi, v2 or wi is not
    // finite" (the same condition as the allFinite() / isfinite() chain)
    const double z = ((xi.x() * 0.0 + xi.y() * 0.0) + (xi.z() * 0.0 + v2 * 0.0)) +
                     ((wi.x() * 0.0 + wi.y() * 0.0) + wi.z() * 0.0);
    if (z != z) fl.set(i, kNonFinite, v2);
    else if (v2 > vmax2) fl.set(i, kSpeed, std::sqrt(v2));
    md2 = std::max(md2, (xi - XB[i]).squaredNorm());
  }
}

// One thread's share of the integration (inside a parallel region, after the pair
// phase): the spheres of a static split, then (after a barrier) the clumps.
void Simulation::Impl::integratePhase(double& md2) {
  const IntegrationInputs in = integrationInputs();
  const int T = omp_get_num_threads(), tid = omp_get_thread_num();
  integrateRange(static_cast<int>(static_cast<int64_t>(in.n) * tid / T),
                 static_cast<int>(static_cast<int64_t>(in.n) * (tid + 1) / T), in, iflags[tid], md2);
  integrateClumps(md2);
}

// After the pair phase's barrier: every block's deferred rows, shared evenly by the team
// (any thread may integrate any sphere: it reads every accumulator), then the clumps.
void Simulation::Impl::integrateDeferred(double& md2) {
  const int T = omp_get_num_threads(), tid = omp_get_thread_num();
  int64_t total = 0;
  for (int t = 0; t < acc_used; ++t) total += deferredEnd(t) - part[t];
  const int64_t lo = total * tid / T, hi = total * (tid + 1) / T;
  const IntegrationInputs in = integrationInputs();
  int64_t pos = 0;  // position of block t's deferred rows in the concatenation
  for (int t = 0; t < acc_used; ++t) {
    const int64_t len = deferredEnd(t) - part[t];
    const int64_t a = std::max(lo, pos), b = std::min(hi, pos + len);
    if (a < b) integrateRange(part[t] + static_cast<int>(a - pos), part[t] + static_cast<int>(b - pos), in, iflags[tid], md2);
    pos += len;
  }
  integrateClumps(md2);
}

}  // namespace soilbin_twin::dem
