// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Internal to the engine: Simulation::Impl, its whole state declared here in one place
/// (grouped: settings, material pairs, spheres, clumps, geometry, neighbour list, per-thread
/// scratch, derived caches with their one invalidateCaches()), the small types the engine's
/// files share, and each phase's methods under the file that defines them. src/soilbin_twin/dem/README.md
/// lists those files in the order of a time step.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/engine/pair_kernel.h"
#include "soilbin_twin/dem/simulation.h"

namespace soilbin_twin::dem {
namespace engine {

constexpr int kGeoSlots = 12;                // geometry contacts remembered per sphere (a 12-facet cone tip)
constexpr uint64_t kPlaneKeyBit = 1ull << 62;
constexpr double kPi = 3.14159265358979323846;

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
inline std::string fmtVec(const Eigen::Vector3d& v) {
  return "(" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + ")";
}

/// Per-sphere force accumulator of one thread: force [N], torque about the sphere centre
/// [N m] and the summed standard rolling-torque magnitude [N m].
struct Acc {
  Eigen::Vector3d f, t;
  double mr;
};

/// Buffers of one chunk of touching particle pairs (pair_kernel.h): structure of arrays
/// with row stride `cap`, in[f * cap + c] = input field f of contact c.
struct PairChunk {
  int cap = 0;
  std::vector<double> in, out;
  std::vector<double> contact;  // the kernel's KernelContactOut fields, for the contact effects
  std::vector<int32_t> ci, cj, ck, cpair;  // i, j, list entry, material-pair index
  // epsd: with the rows of the EPSD rolling spring's history (detail::kInFieldsEpsd)
  void reserve(int capacity, bool contact_out, bool epsd) {
    cap = (capacity + 3) & ~3;
    in.assign(static_cast<size_t>(epsd ? detail::kInFieldsEpsd : detail::kInFields) * cap, 0.0);
    out.assign(static_cast<size_t>(epsd ? detail::kOutFieldsEpsd : detail::kOutFields) * cap, 0.0);
    contact.assign(contact_out ? static_cast<size_t>(detail::kContactOutFields) * cap : 0, 0.0);
    ci.assign(cap, 0); cj.assign(cap, 0); ck.assign(cap, 0); cpair.assign(cap, 0);
  }
  size_t bytes() const {
    return (in.capacity() + out.capacity() + contact.capacity()) * sizeof(double) +
           (ci.capacity() + cj.capacity() + ck.capacity() + cpair.capacity()) * sizeof(int32_t);
  }
};

/// One thread's buffers of a ContactBatch (effects_pass.cpp): sized once for the largest
/// batch, then reused, so the effects allocate nothing per step.
struct EffectBatch {
  std::vector<int32_t> particle, entry, material_i, material_j;  // entry: the pair's list entry
  std::vector<uint8_t> geometry;
  std::vector<Eigen::Vector3d> normal, point, v_rel, force;
  std::vector<double> overlap, r_star;
  void ensure(size_t n);  // room for n contacts
  ContactBatch view(size_t n) const;
  size_t bytes() const;
};

/// The contact effects' force on particle i of a touching pair and its torque about one
/// sphere's centre from the contact point, (point - x_s) x force, as the integration adds
/// them (effectsIndex()).
struct EntryEffect {
  Eigen::Vector3d force, torque;
};

/// Sums of one neighbour-list row over its own touching entries (pair kernel path).
struct ChunkRowSum {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
  double mr = 0.0;
  double pad_ = 0.0;  // 64 bytes: RowF[i - row0] is a shift, not three address instructions
};

/// Contact history of a pair keyed by its particle ids (carried through a spatial sort).
struct KeyedHistory {
  uint64_t key;
  double h[7];
  bool operator<(const KeyedHistory& o) const { return key < o.key; }
};

// The id key of a pair, the smaller id first, and whether (a, b) is in the other order:
// a keyed history is oriented from the smaller id, its tangential parts (s > 0) change sign.
inline uint64_t pairKey(uint32_t a, uint32_t b, bool& flip) {
  flip = a > b;
  return (static_cast<uint64_t>(a < b ? a : b) << 32) | (a < b ? b : a);
}
inline KeyedHistory keyedHistory(uint32_t a, uint32_t b, const double* h, int hs) {
  KeyedHistory kh{};
  bool flip;
  kh.key = pairKey(a, b, flip);
  for (int s = 0; s < hs; ++s) kh.h[s] = (flip && s > 0 ? -1.0 : 1.0) * h[s];
  return kh;
}
inline void unkeyHistory(const KeyedHistory& kh, bool flip, double* to, int hs) {
  for (int s = 0; s < hs; ++s) to[s] = (flip && s > 0 ? -1.0 : 1.0) * kh.h[s];
}

struct Plane {
  Eigen::Vector3d p, n;
  int material;
};

/// One particle-geometry contact of the step (mesh contacts; plane contacts too with effects).
struct GeoRecord {
  int32_t particle, mesh, material_j;
  Eigen::Vector3d n, point, force, torque_i, v_rel;
  double overlap, r_star;
};

/// A geometry contact candidate of one sphere (geometryOf()).
struct GeoCandidate {
  uint64_t key;
  Eigen::Vector3d c;
  int mesh, tri, type, feature;  // type 0 face, 1 edge, 2 vertex, 3 plane
  bool keep;
};

/// Per-thread scratch of geometryOf().
struct GeoScratch {
  GeoCandidate cand[48];
  int32_t covered[96];
  int64_t new_key[kGeoSlots];
  double new_hist[kGeoSlots * 7];
};

// Blow-up reasons, lowest storage index wins.
enum Reason : int { kNone = 0, kOverlap, kNonFinite, kSpeed, kGeoOverflow };

// What the flagged sphere touched when its overlap was too deep (Flag::partner_kind).
enum Partner : int { kNoPartner = 0, kPartnerSphere, kPartnerPlane, kPartnerMesh };

struct Flag {
  int index = std::numeric_limits<int>::max();
  int reason = kNone;
  double value = 0.0;
  int partner_kind = kNoPartner;  // Partner
  int partner = -1;               // storage index of the sphere, plane or mesh
  void set(int i, int r, double v, int kind = kNoPartner, int other = -1) {
    if (i < index) { index = i; reason = r; value = v; partner_kind = kind; partner = other; }
  }
};

/// Constants of the integration (integrationInputs(), integrateRange()).
struct IntegrationInputs {
  double h, vmax2;
  Eigen::Vector3d grav;
  int na, n;
  bool one_full;      // one accumulator covering every sphere (1 thread): no per-sphere range loop
  bool pair_effects;  // fold the pairs' effect forces into thread 0's sums (integrateRangeT())
  const uint8_t* frozen;  // per sphere, 1: frozen by the active region, not integrated; nullptr: none frozen
};

/// Rows [from, e) of a block whose spheres no other thread's accumulator covers are
/// integrated after their chunk: later rows read only partners j > row, so nothing reads
/// these spheres again in this step.
struct OnTheFlyIntegration {
  IntegrationInputs in;
  int from = 0;
  Flag* fl = nullptr;
  double* md2 = nullptr;
};

// Contact-history copies of hs doubles, without a memmove call for the common 4.
inline void histCopy(const double* from, double* to, int hs) {
  if (hs == 4) {
    to[0] = from[0]; to[1] = from[1]; to[2] = from[2]; to[3] = from[3];
  } else {
    for (int q = 0; q < hs; ++q) to[q] = from[q];
  }
}
inline void histZero(double* to, int hs) {
  if (hs == 4) {
    to[0] = 0.0; to[1] = 0.0; to[2] = 0.0; to[3] = 0.0;
  } else {
    for (int q = 0; q < hs; ++q) to[q] = 0.0;
  }
}

}  // namespace engine

struct Simulation::Impl {
  using Acc = engine::Acc;
  using Flag = engine::Flag;
  using GeoRecord = engine::GeoRecord;
  using GeoScratch = engine::GeoScratch;
  using IntegrationInputs = engine::IntegrationInputs;
  using EntryEffect = engine::EntryEffect;
  using OnTheFlyIntegration = engine::OnTheFlyIntegration;

  struct Clump {
    Eigen::Vector3d x, v, w;
    Eigen::Quaterniond q;
    double mass;
    Eigen::Vector3d inertia;
    std::vector<int32_t> element_ids;
    std::vector<Eigen::Vector3d> offsets;
    int material;
  };
  struct Mesh {
    TriangleMesh mesh;
    int material;
    BodyKinematics kin;
    std::function<BodyKinematics(double)> motion;
    std::vector<Eigen::Vector3d> world, world_at_build;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo, hi;
    int tri_offset = 0;
  };

  // ---- settings (fixed at construction) -------------------------------------------------
  MaterialTable materials;
  SimulationConfig cfg;
  std::vector<std::unique_ptr<ContactEffect>> effects;
  bool pair_effects = false, geometry_effects = false;  // some effect acts on particle pairs / on geometry
  int threads = 1;       // OpenMP team size
  int history_size = 4;  // doubles per contact (contactHistorySize())

  // ---- time -----------------------------------------------------------------------------
  double dt = 0.0;
  double time = 0.0;
  int64_t steps = 0;
  SimulationStats stats;

  // ---- material pairs and checks (prepare(); prepared = false after any scene change) ---
  bool prepared = false;
  int material_count = 0;
  std::vector<PairCoefficients> coef;  // per material pair a * material_count + b (mixPair())
  std::vector<LawConstants> law;       // the same as the law reads them (lawConstants())
  std::vector<double> pair_max_overlap;  // blow-up guard per material pair (cfg.pair_max_overlap_fraction)
  double kernel_max_overlap = 1.0;       // the smallest of them: what the pair kernels flag at
  /// The blow-up test of one contact against its own pair's guard (a flag site's re-check).
  bool beyondGuard(int material_pair, double delta, double r_min) const {
    return delta > pair_max_overlap[material_pair] * r_min;
  }
  bool simd_pairs = false;             // the contact options are the ones the pair kernel implements
  // the pair pass runs the row blocks of makePartition(): the SIMD path, and the scalar loop
  // forced in its place (SimulationConfig::simd_pair_kernel false); else omp for static
  bool row_blocks = false;

  // ---- spheres (structure of arrays in storage order, permuted by spatial sorts) --------
  std::vector<Eigen::Vector3d> x, v, w, x_build;  // position, velocity, spin, position at the last rebuild
  std::vector<double> r, m, inv_m, inv_i;
  std::vector<int32_t> id, mat, body, idx_of_id;  // particle id, material, clump (-1: free); index by id
  std::vector<uint8_t> fresh;                     // added since the last rebuild (initial-overlap check)
  int32_t next_id = 0;
  std::vector<int32_t> elem_slot;  // a clump element's place in elem_f, elem_t, elem_mr; -1: a free sphere
  // geometry slot of each sphere in the pool below; 0: none (assignGeometrySlots())
  std::vector<int32_t> gslot;

  // ---- clumps ---------------------------------------------------------------------------
  std::vector<Clump> clumps;
  std::vector<std::vector<int32_t>> clump_idx;  // storage indices of each clump's elements
  // the step's force, torque and rolling-torque sum of each clump element (integrateRange()
  // writes them, integrateClumps() reads them), clump after clump in element order: the
  // elements of clump c from clump_first[c] on (refreshClumpIndex())
  std::vector<Eigen::Vector3d> elem_f, elem_t;
  std::vector<double> elem_mr;
  std::vector<int32_t> clump_first;

  // ---- geometry -------------------------------------------------------------------------
  std::vector<engine::Plane> planes;
  std::vector<Mesh> meshes;
  std::vector<int32_t> tri_mesh, tri_local;  // mesh and local index of every triangle
  std::vector<int32_t> geo_start, geo_tri;   // mesh triangles within r + skin of each sphere (at the last rebuild)
  double mesh_disp = 0.0;                    // largest mesh vertex displacement since the last rebuild
  // The geometry pool, by slot (gslot): only the spheres that can touch a wall or mesh before
  // the next rebuild hold a slot (about one in ten on the bench scene). Per slot kGeoSlots contact
  // keys (-1: free; the used ones first) with history_size doubles each, and the step's
  // force, torque and rolling-torque sum from geometry. Slot 0 is everyone else's: keys -1,
  // zero history and forces, never written (geometryOf() and the effects write only slots
  // > 0), so the integration reads a sphere's geometry force without a test.
  std::vector<int64_t> gkey;
  std::vector<double> ghist;
  std::vector<Eigen::Vector3d> geo_force, geo_torque;
  std::vector<double> geo_rolling;
  bool geo_slots_valid = false;  // the slots were assigned for the current state (invalidateCaches() clears it)

  // ---- neighbour list (half list with a skin; rows sorted by partner) ------------------
  bool list_valid = false;
  bool force_rebuild = true;
  int64_t rebuilds = 0;
  double max_disp2 = 0.0;  // largest squared sphere displacement since the last rebuild
  std::vector<int32_t> nb_i, nb_j, nb_start;
  std::vector<double> hist;      // history_size doubles per entry
  std::vector<uint8_t> touched;  // the entry touched in the last step (its history is live)
  std::vector<engine::KeyedHistory> pending;  // history to carry into the next list by id

  // ---- active region (engine/active_region.cpp; evaluated at each rebuild) -------------
  ActiveRegion region;
  bool region_fresh = false;     // set since the last rebuild: freeze outside the box whatever the speed
  std::vector<uint8_t> frozen;   // per sphere, 1: frozen; empty until a region is first set
  std::vector<uint8_t> woke;     // per sphere, 1: woken at this rebuild (its dormant pairs come back)
  int64_t frozen_count = 0;      // spheres frozen now
  // history of the touching pairs of two frozen spheres (not listed), by particle id, sorted
  std::vector<engine::KeyedHistory> dormant;

  // ---- per-thread scratch ---------------------------------------------------------------
  std::vector<std::vector<Acc>> acc;  // one accumulator array per thread
  int acc_used = 1;                   // threads that filled acc in the last pair pass
  std::vector<std::vector<GeoRecord>> records;
  std::vector<Flag> flags;   // the pair phase's
  std::vector<Flag> iflags;  // the integration's
  std::vector<engine::PairChunk> chunks;                   // SIMD pair path
  std::vector<std::vector<engine::ChunkRowSum>> row_sums;  // a chunk's row sums
  std::vector<engine::EffectBatch> effect_batches;         // contact effects
  // the effects' force on i of each touching pair with its torque about i, by list entry,
  // and with its torque about j, by the entry's place among j's partner entries
  // (partner_pos); +0 where the entry does not touch (effectsIndex())
  std::vector<engine::EntryEffect> own_effect, partner_effect;
  // list entries (~500 contacts) per kernel call: the chunk buffers stay in L2
  // (bench/dem/README.md has the measurements)
  static constexpr int kChunkTarget = 1024;
  // the chunks' row stride as a compile-time constant when the longest row allows it
  // (max_row <= 64): every field at a fixed offset from one pointer; chosen so that no
  // two of the kernel's fields 4K-alias (bench/dem/README.md)
  static constexpr int kFixedCap = detail::kPairChunkStride;  // kChunkTarget + 68
  static_assert(kFixedCap > kChunkTarget + 4 && kFixedCap % 4 == 0, "chunk stride");

  // ---- derived caches: recomputed on use after invalidateCaches() ----------------------
  int max_row = -1;  // longest neighbour-list row; -1: recount
  // per list entry constants of the pair kernel (entryConstants()): r*, c_t and the
  // material-pair index; empty: recompute (e_rstar keys all three; all three are cleared,
  // so that resize() allocates the list's size, not twice the last one)
  std::vector<double> e_rstar, e_ct;
  std::vector<int32_t> e_pair;
  // row blocks of the threads and the index range [acc_lo, acc_hi) each thread's
  // accumulator can receive (makePartition()), for the rebuild and team size they were made for
  std::vector<int> part, acc_lo, acc_hi;
  std::vector<const Acc*> acc_ptr;
  int64_t part_rebuild = -1;
  int part_threads = 0;
  // with pair effects: the entries where sphere s is the partner j, in list order, take the
  // places partner_start[s] ... of partner_effect; partner_pos[k] is entry k's place; empty:
  // rebuild (effectsIndex())
  std::vector<int32_t> partner_start, partner_pos;
  // The one invalidation of the caches above: after a rebuild, a permutation, a checkpoint
  // load, new planes or new pair constants.
  void invalidateCaches() {
    max_row = -1;
    e_rstar.clear();
    e_ct.clear();
    e_pair.clear();
    part_rebuild = -1;
    geo_slots_valid = false;
    partner_start.clear();
  }

  int n() const { return static_cast<int>(x.size()); }
  const PairCoefficients& pc(int a, int b) const { return coef[a * material_count + b]; }
  // distance from a contact point to the centre of mass of sphere i's body
  double armTo(int i, const Eigen::Vector3d& point, double fallback) const {
    return body[i] >= 0 ? (point - clumps[body[i]].x).norm() : fallback;
  }

  // ---- simulation.cpp: scene, preparation, the step sequence, blow-up reports ----------
  void refreshClumpIndex();
  void rebuildIdIndex();
  int pushSphere(const Eigen::Vector3d& p, double rad, int material, const Eigen::Vector3d& vel,
                 const Eigen::Vector3d& om, int clump, double mass);
  void prepare();
  void oneStep();
  void checkFlags(const char* phase, std::vector<Flag>& raised);
  std::string describePartner(const Flag& f) const;  // the other side of a flagged contact

  // ---- engine/geometry_contacts.cpp: wall and mesh contacts ----------------------------
  void updateMeshes();
  void findGeometryCandidates();  // at a rebuild: geo_start, geo_tri, the geometry slots
  // The spheres near geometry get a slot, the others none: a sphere is near if it has
  // geometry history, or is active and has mesh candidates or lies within r + skin of a
  // plane. The others cannot touch geometry before the next rebuild (every sphere stays
  // within skin / 2 of its place at the last one), so they skip geometryOf() and their
  // geometry force is slot 0's zero. Repacks the pool in storage order, each kept slot
  // with its content. At a rebuild, and before a pair pass after invalidateCaches().
  void assignGeometrySlots();
  void resizeGeometryPool(size_t slots);  // an empty pool of that many slots (keys -1, zeros)
  int64_t geometryOf(int i, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& sc);
  void reduceMeshForces();

  // ---- engine/neighbor_list.cpp: neighbour list, history carry-over, partition ---------
  bool needRebuild() const;
  void rebuild();
  void collectHistory();
  void permute(const std::vector<int>& new_to_old);
  void makePartition(int T);
  void usePartition(int T);
  int deferredEnd(int t) const;

  // ---- engine/active_region.cpp: frozen spheres, dormant pair history ------------------
  // at a rebuild, before the new list: the new frozen set; the history of the old list's
  // pairs that become frozen-frozen goes to `dormant` (from the old rows when merging)
  void updateFrozen(bool merge, const std::vector<int32_t>& old_start, const std::vector<int32_t>& old_j,
                    const std::vector<double>& old_hist, const std::vector<uint8_t>& old_touched);
  // after the new list has its carried history: woken spheres' dormant pairs restored
  void restoreDormant();
  bool listsPair(int i, int j) const {  // frozen-frozen pairs are not listed (new spheres are, for the overlap check)
    return frozen_count == 0 || !frozen[i] || !frozen[j] || fresh[i] || fresh[j];
  }

  // ---- engine/pair_pass.cpp: pair pass and (fused) integration -------------------------
  void pairSetup();
  void entryConstants();
  bool pairPhase(int64_t& touching, int64_t& geo_count, double* md2);
  void pairBlockSimd(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                     int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf);
  template <int kCap, bool kEpsd>
  void pairBlockSimdT(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                      int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf);
  void forcesAndIntegration();
  IntegrationInputs integrationInputs() const;
  void integrateRange(int i0, int i1, const IntegrationInputs& in, Flag& fl, double& md2);
  template <bool kPairEffects, bool kFrozen>
  void integrateRangeT(int i0, int i1, const IntegrationInputs& in, Flag& fl, double& md2);
  void integratePhase(double& md2);
  void integrateDeferred(double& md2);

  // ---- engine/clump_integration.cpp ----------------------------------------------------
  void integrateClumps(double& md2);

  // ---- engine/effects_pass.cpp: contact effects inside the pair pass ------------------
  void useEffects();    // at construction: which contacts the effects act on
  void effectsIndex();  // before a pair pass with pair effects: partner index, entry buffers
  // the effects' forces on the kernel chunk's n touching pairs, kept by list entry
  void pairChunkEffects(const engine::PairChunk& ch, int n, size_t stride, engine::EffectBatch& eb);
  // the same for the scalar pair loop's contacts collected in eb (n of them)
  void pairBatchEffects(size_t n, engine::EffectBatch& eb);
  // entry k came apart: both records back to +0
  void clearPairEffect(int k) {
    own_effect[k] = partner_effect[partner_pos[k]] = engine::EntryEffect{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  }
  // the effects' forces on the geometry contacts rec[from, end)
  void geometryEffects(std::vector<GeoRecord>& rec, size_t from, engine::EffectBatch& eb);
};

}  // namespace soilbin_twin::dem
