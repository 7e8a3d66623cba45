// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <type_traits>

#include "soilbin_twin/dem/pair_kernel.h"
#include "soilbin_twin/dem/time_step.h"

namespace soilbin_twin::dem {
namespace {

constexpr int kGeoSlots = 12;                // geometry contacts remembered per sphere (a 12-facet cone tip)
constexpr uint64_t kPlaneKeyBit = 1ull << 62;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
std::string fmtVec(const Eigen::Vector3d& v) {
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
  std::vector<int32_t> ci, cj, ck, cpair;  // i, j, list entry, material-pair index
  void reserve(int capacity) {
    cap = (capacity + 3) & ~3;
    in.assign(static_cast<size_t>(detail::kInFields) * cap, 0.0);
    out.assign(static_cast<size_t>(detail::kOutFields) * cap, 0.0);
    ci.assign(cap, 0); cj.assign(cap, 0); ck.assign(cap, 0); cpair.assign(cap, 0);
  }
  size_t bytes() const {
    return (in.capacity() + out.capacity()) * sizeof(double) +
           (ci.capacity() + cj.capacity() + ck.capacity() + cpair.capacity()) * sizeof(int32_t);
  }
};

/// Sums of one neighbour-list row over its own touching entries (pair kernel path).
struct ChunkRowSum {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
  double mr = 0.0;
  double pad_ = 0.0;  // 64 bytes: RowF[i - row0] is a shift, not three address instructions
};

struct KeyedHistory {
  uint64_t key;
  double h[7];
  bool operator<(const KeyedHistory& o) const { return key < o.key; }
};

struct Plane {
  Eigen::Vector3d p, n;
  int material;
};

struct GeoRecord {
  int32_t particle, mesh, material_j;
  Eigen::Vector3d n, point, force, torque_i, v_rel;
  double overlap, r_star;
};

// Blow-up reasons, lowest storage index wins.
enum Reason : int { kNone = 0, kOverlap, kNonFinite, kSpeed, kGeoOverflow };

struct Flag {
  int index = std::numeric_limits<int>::max();
  int reason = kNone;
  double value = 0.0;
  void set(int i, int r, double v) {
    if (i < index) { index = i; reason = r; value = v; }
  }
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

template <class T>
void permuteVec(std::vector<T>& v, const std::vector<int>& new_to_old, size_t stride = 1) {
  std::vector<T> out(new_to_old.size() * stride);
  for (size_t i = 0; i < new_to_old.size(); ++i)
    for (size_t s = 0; s < stride; ++s) out[i * stride + s] = v[new_to_old[i] * stride + s];
  v.swap(out);
}

template <class T>
void put(std::ostream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T>
void putVec(std::ostream& o, const std::vector<T>& v) {
  uint64_t n = v.size();
  put(o, n);
  if (n) o.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * n);
}
template <class T>
void get(std::istream& i, T& v) { i.read(reinterpret_cast<char*>(&v), sizeof(T)); }
template <class T>
void getVec(std::istream& i, std::vector<T>& v) {
  uint64_t n = 0;
  get(i, n);
  if (n > (1ull << 34)) throw std::runtime_error("corrupt checkpoint (array size)");
  v.resize(n);
  if (n) i.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
}

}  // namespace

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
  if (!(initial_overlap_tolerance_m >= 0)) e.push_back("initial_overlap_tolerance_m must be >= 0");
  if (threads < 0) e.push_back("threads must be >= 0");
  if (spatial_sort_interval < 0) e.push_back("spatial_sort_interval must be >= 0");
  return e;
}

struct Simulation::Impl {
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

  MaterialTable materials;
  SimulationConfig cfg;
  std::vector<std::unique_ptr<ContactEffect>> effects;
  int nt = 1;
  int hs = 4;
  bool prepared = false;
  double dt = 0.0;
  double time = 0.0;
  int64_t steps = 0;
  SimulationStats stats;
  std::vector<PairCoefficients> coef;  // per material pair (mixPair())
  std::vector<LawConstants> law;       // the same as the law reads them (lawConstants())
  int nm = 0;

  // spheres
  std::vector<Eigen::Vector3d> x, v, w, x_build, fg, tg, f, t;
  std::vector<double> r, m, inv_m, inv_i, mrg, mr;
  std::vector<int32_t> id, mat, body, idx_of_id;
  std::vector<uint8_t> fresh;
  std::vector<int64_t> gkey;
  std::vector<double> ghist;
  int32_t next_id = 0;

  std::vector<Clump> clumps;
  std::vector<std::vector<int32_t>> clump_idx;
  std::vector<Plane> planes;
  std::vector<Mesh> meshes;
  std::vector<int32_t> tri_mesh, tri_local;

  // neighbour list
  bool list_valid = false;
  bool force_rebuild = true;
  int64_t rebuilds = 0;
  double max_disp2 = 0.0, mesh_disp = 0.0;
  std::vector<int32_t> nb_i, nb_j, nb_start;
  std::vector<double> hist;
  std::vector<uint8_t> touched;
  std::vector<std::vector<Acc>> acc;  // one accumulator array per thread
  int acc_used = 1;                   // threads that filled acc in the last pair pass
  std::vector<KeyedHistory> pending;
  std::vector<int32_t> geo_start, geo_tri;
  std::vector<std::vector<GeoRecord>> records;  // per thread
  std::vector<Flag> flags;                      // per thread: the pair phase's
  std::vector<Flag> iflags;                     // per thread: the integration's
  // SIMD pair path (pair_kernel.h): one chunk buffer per thread, and whether the contact
  // options are the ones the kernel implements
  std::vector<PairChunk> chunks;
  std::vector<std::vector<ChunkRowSum>> row_sums;  // per thread: a chunk's row sums
  bool simd_pairs = false;
  int max_row = -1;  // longest neighbour-list row; -1: recount
  // geo_near[i]: sphere i was within r + skin of a plane, had mesh candidates or geometry
  // history at the last rebuild; the others cannot touch geometry before the next rebuild
  // (they move less than skin / 2), keep fg = tg = mrg = 0 and skip geometryOf().
  // Empty (or stale size): every sphere is checked.
  std::vector<uint8_t> geo_near;
  // list entries (~500 contacts) per kernel call. Measured on the bench (tool case, 1
  // thread, per CPU-second): 96 -> 192 +4.5%, -> 512 +6% over 96 at the fixed stride,
  // -> 1024 or 2048 another +3%, 4096 and 8192 slower again (the buffers leave L2).
  static constexpr int kChunkTarget = 1024;

  int n() const { return static_cast<int>(x.size()); }

  const PairCoefficients& pc(int a, int b) const { return coef[a * nm + b]; }

  void refreshClumpIndex() {
    clump_idx.resize(clumps.size());
    for (size_t c = 0; c < clumps.size(); ++c) {
      clump_idx[c].clear();
      for (int e : clumps[c].element_ids) clump_idx[c].push_back(idx_of_id[e]);
    }
  }

  void rebuildIdIndex() {
    idx_of_id.assign(next_id, -1);
    for (int i = 0; i < n(); ++i) idx_of_id[id[i]] = i;
    refreshClumpIndex();
  }

  int pushSphere(const Eigen::Vector3d& p, double rad, int material, const Eigen::Vector3d& vel,
                 const Eigen::Vector3d& om, int clump, double mass) {
    if (!(rad > 0) || !std::isfinite(rad)) throw std::invalid_argument("sphere radius must be > 0, got " + fmt(rad));
    if (!p.allFinite() || !vel.allFinite() || !om.allFinite()) throw std::invalid_argument("sphere state must be finite");
    if (material < 0 || material >= materials.size()) throw std::invalid_argument("unknown material index " + std::to_string(material));
    x.push_back(p); v.push_back(vel); w.push_back(om); x_build.push_back(p);
    fg.emplace_back(Eigen::Vector3d::Zero()); tg.emplace_back(Eigen::Vector3d::Zero());
    f.emplace_back(Eigen::Vector3d::Zero()); t.emplace_back(Eigen::Vector3d::Zero());
    r.push_back(rad); m.push_back(mass);
    inv_m.push_back(1.0 / mass);
    inv_i.push_back(1.0 / (0.4 * mass * rad * rad));
    mrg.push_back(0.0); mr.push_back(0.0);
    id.push_back(next_id); mat.push_back(material); body.push_back(clump); fresh.push_back(1);
    for (int s = 0; s < kGeoSlots; ++s) gkey.push_back(-1);
    ghist.resize(ghist.size() + kGeoSlots * hs, 0.0);
    idx_of_id.push_back(n() - 1);
    force_rebuild = true;
    prepared = false;
    return next_id++;
  }

  // ---------------------------------------------------------------- preparation
  void prepare() {
    if (prepared) return;
    nm = materials.size();
    coef.assign(nm * nm, PairCoefficients{});
    law.assign(nm * nm, LawConstants{});
    for (int a = 0; a < nm; ++a)
      for (int b = 0; b < nm; ++b)
        if (materials.hasPair(a, b)) coef[a * nm + b] = mixPair(materials.material(a), materials.material(b), materials.pair(a, b));
    for (int q = 0; q < nm * nm; ++q) law[q] = lawConstants(coef[q]);
    // smallest sphere per particle material, and whether two bodies of it can touch (the
    // elements of one clump never do: a lone sensor clump needs no sensor-sensor pair)
    std::vector<double> rmin(nm, std::numeric_limits<double>::infinity());
    std::vector<int> first_body(nm, -2);
    std::vector<char> self_pair(nm, 0);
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
    for (int a = 0; a < nm; ++a) {
      if (std::isinf(rmin[a])) continue;
      for (int b = 0; b < nm; ++b)
        if (!std::isinf(rmin[b]) && needed(a, b) && !materials.hasPair(a, b)) materials.pair(a, b);  // throws, naming both
      for (int g : geo_mats)
        if (!materials.hasPair(a, g)) materials.pair(a, g);
    }
    if (cfg.time_step_s > 0) {
      dt = cfg.time_step_s;
    } else {
      double tr = std::numeric_limits<double>::infinity();
      for (int a = 0; a < nm; ++a)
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
    for (int a = 0; a < nm; ++a) {
      if (std::isinf(rmin[a])) continue;
      const double ma = materials.material(a).density_kg_per_m3 * 4.0 / 3.0 * kPi * std::pow(rmin[a], 3);
      for (int b = a; b < nm; ++b) {
        if (std::isinf(rmin[b]) || !needed(a, b)) continue;
        const double mb = materials.material(b).density_kg_per_m3 * 4.0 / 3.0 * kPi * std::pow(rmin[b], 3);
        check(a, b, rmin[a] * rmin[b] / (rmin[a] + rmin[b]), ma * mb / (ma + mb), "sphere-sphere pair");
      }
      for (int g : geo_mats) check(a, g, rmin[a], ma, "sphere-geometry pair");
    }
    e_rstar.clear();
    simd_pairs = cfg.model.damping_mode == DampingMode::kTangential && cfg.model.rolling_model != RollingModel::kEpsd && hs == 4;
    chunks.resize(nt);
    row_sums.resize(nt);
    prepared = true;
  }

  // ---------------------------------------------------------------- meshes
  void updateMeshes() {
    mesh_disp = 0.0;
    for (auto& me : meshes) {
      if (me.motion) me.kin = me.motion(time);
      me.kin.orientation.normalize();
      const Eigen::Matrix3d R = me.kin.orientation.toRotationMatrix();
      const auto& vs = me.mesh.vertices();
      me.world.resize(vs.size());
      me.lo = Eigen::Vector3d::Constant(1e300);
      me.hi = -me.lo;
      double d2 = 0.0;
      for (size_t k = 0; k < vs.size(); ++k) {
        me.world[k] = R * vs[k] + me.kin.position;
        me.lo = me.lo.cwiseMin(me.world[k]);
        me.hi = me.hi.cwiseMax(me.world[k]);
        if (me.world_at_build.size() == vs.size()) d2 = std::max(d2, (me.world[k] - me.world_at_build[k]).squaredNorm());
        else d2 = 1e300;
      }
      mesh_disp = std::max(mesh_disp, std::sqrt(d2));
    }
  }

  // ---------------------------------------------------------------- neighbour list
  void collectHistory() {
    pending.clear();
    const size_t M = nb_i.size();
    for (size_t k = 0; k < M; ++k) {
      if (!touched[k]) continue;
      const int i = nb_i[k], j = nb_j[k];
      if (i >= n() || j >= n()) continue;
      KeyedHistory kh{};
      const uint32_t a = id[i], b = id[j];
      const bool flip = a > b;
      kh.key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      for (int s = 0; s < hs; ++s) kh.h[s] = (flip && s > 0 ? -1.0 : 1.0) * hist[k * hs + s];
      pending.push_back(kh);
    }
    std::sort(pending.begin(), pending.end());
  }

  void permute(const std::vector<int>& new_to_old) {
    permuteVec(x, new_to_old); permuteVec(v, new_to_old); permuteVec(w, new_to_old);
    permuteVec(x_build, new_to_old); permuteVec(fg, new_to_old); permuteVec(tg, new_to_old);
    permuteVec(f, new_to_old); permuteVec(t, new_to_old);
    permuteVec(r, new_to_old); permuteVec(m, new_to_old); permuteVec(inv_m, new_to_old);
    permuteVec(inv_i, new_to_old); permuteVec(mrg, new_to_old); permuteVec(mr, new_to_old);
    permuteVec(id, new_to_old); permuteVec(mat, new_to_old); permuteVec(body, new_to_old);
    permuteVec(fresh, new_to_old);
    permuteVec(gkey, new_to_old, kGeoSlots);
    permuteVec(ghist, new_to_old, kGeoSlots * hs);
    rebuildIdIndex();
    list_valid = false;
    nb_i.clear(); nb_j.clear(); touched.clear(); hist.clear();
  }

  void rebuild() {
    // Contact history carried to the new list. Between spatial sorts the storage order is
    // unchanged, so a row-by-row merge of the old and the new list (both sorted by j)
    // moves it, in parallel; otherwise (sort due, spheres removed) it goes through the
    // id-keyed table (collectHistory). Both give the same values.
    const bool sort_due = cfg.spatial_sort_interval > 0 && rebuilds % cfg.spatial_sort_interval == 0;
    const bool merge = list_valid && pending.empty() && !sort_due && static_cast<int>(nb_start.size()) == n() + 1 &&
                       touched.size() == nb_j.size() && hist.size() == nb_j.size() * static_cast<size_t>(hs);
    std::vector<int32_t> old_start, old_j;
    std::vector<double> old_hist;
    std::vector<uint8_t> old_touched;
    if (merge) {
      old_start.swap(nb_start);
      old_j.swap(nb_j);
      old_hist.swap(hist);
      old_touched.swap(touched);
    } else if (list_valid) {
      collectHistory();
    }
    const int N = n();
    const double skin = cfg.neighbor_skin_m;
    double rmax = 0.0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int i = 0; i < N; ++i) {
      rmax = std::max(rmax, r[i]);
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    if (N == 0) { lo.setZero(); hi.setZero(); }
    double h = 2.0 * rmax + skin;
    Eigen::Vector3d ext = hi - lo;
    auto dims = [&](double hh) {
      return Eigen::Vector3i(std::max(1, static_cast<int>(ext.x() / hh) + 1), std::max(1, static_cast<int>(ext.y() / hh) + 1),
                             std::max(1, static_cast<int>(ext.z() / hh) + 1));
    };
    Eigen::Vector3i nc = dims(h);
    while (static_cast<double>(nc.x()) * nc.y() * nc.z() > 4.0 * N + 1000.0) { h *= 1.26; nc = dims(h); }
    const double inv_h = 1.0 / h;
    auto cellOf = [&](const Eigen::Vector3d& p) {
      int cx = std::min(nc.x() - 1, static_cast<int>((p.x() - lo.x()) * inv_h));
      int cy = std::min(nc.y() - 1, static_cast<int>((p.y() - lo.y()) * inv_h));
      int cz = std::min(nc.z() - 1, static_cast<int>((p.z() - lo.z()) * inv_h));
      return (cz * nc.y() + cy) * nc.x() + cx;
    };
    const int ncell = nc.x() * nc.y() * nc.z();
    std::vector<int> cell_start(ncell + 1, 0), cell_list(N), cell(N);
    auto bin = [&]() {
      std::fill(cell_start.begin(), cell_start.end(), 0);
      for (int i = 0; i < N; ++i) { cell[i] = cellOf(x[i]); ++cell_start[cell[i] + 1]; }
      for (int c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
      std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
      for (int i = 0; i < N; ++i) cell_list[fill[cell[i]]++] = i;
    };
    bin();
    if (cfg.spatial_sort_interval > 0 && rebuilds % cfg.spatial_sort_interval == 0 && N > 0) {
      std::vector<int> perm(cell_list);
      bool identity = true;
      for (int i = 0; i < N; ++i) identity = identity && perm[i] == i;
      if (!identity) {
        permute(perm);
        bin();
      }
    }
    // candidate pairs: count, prefix, fill (same loop order both times: deterministic)
    nb_start.assign(N + 1, 0);
    auto scan = [&](int i, auto&& emit) {
      const Eigen::Vector3d xi = x[i];
      const int c = cell[i];
      const int cx = c % nc.x(), cy = (c / nc.x()) % nc.y(), cz = c / (nc.x() * nc.y());
      for (int dz = -1; dz <= 1; ++dz) {
        const int zz = cz + dz;
        if (zz < 0 || zz >= nc.z()) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int yy = cy + dy;
          if (yy < 0 || yy >= nc.y()) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = cx + dx;
            if (xx < 0 || xx >= nc.x()) continue;
            const int cc = (zz * nc.y() + yy) * nc.x() + xx;
            for (int s = cell_start[cc]; s < cell_start[cc + 1]; ++s) {
              const int j = cell_list[s];
              if (j <= i) continue;
              if (body[i] >= 0 && body[i] == body[j]) continue;
              const double cut = r[i] + r[j] + skin;
              if ((xi - x[j]).squaredNorm() < cut * cut) emit(j);
            }
          }
        }
      }
    };
#pragma omp parallel for num_threads(nt) schedule(static)
    for (int i = 0; i < N; ++i) {
      int cnt = 0;
      scan(i, [&](int) { ++cnt; });
      nb_start[i + 1] = cnt;
    }
    for (int i = 0; i < N; ++i) nb_start[i + 1] += nb_start[i];
    const int64_t M = nb_start[N];
    nb_i.assign(M, 0);
    nb_j.assign(M, 0);
#pragma omp parallel for num_threads(nt) schedule(static)
    for (int i = 0; i < N; ++i) {
      int k = nb_start[i];
      scan(i, [&](int j) { nb_i[k] = i; nb_j[k] = j; ++k; });
      // sort each row by partner index so the order does not depend on the cell grid
      std::sort(nb_j.begin() + nb_start[i], nb_j.begin() + nb_start[i + 1]);
    }
    hist.assign(M * hs, 0.0);
    touched.assign(M, 0);
    if (merge) {
#pragma omp parallel for num_threads(nt) schedule(static)
      for (int i = 0; i < N; ++i) {
        int a = old_start[i];
        const int ae = old_start[i + 1];
        for (int k = nb_start[i]; k < nb_start[i + 1]; ++k) {
          const int j = nb_j[k];
          while (a < ae && old_j[a] < j) ++a;
          if (a < ae && old_j[a] == j && old_touched[a]) {
            histCopy(&old_hist[static_cast<size_t>(a) * hs], &hist[static_cast<size_t>(k) * hs], hs);
            touched[k] = 1;
          }
        }
      }
    }
    if (!pending.empty()) {
#pragma omp parallel for num_threads(nt) schedule(static)
      for (int64_t k = 0; k < M; ++k) {
        const uint32_t a = id[nb_i[k]], b = id[nb_j[k]];
        const bool flip = a > b;
        KeyedHistory q;
        q.key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
        auto it = std::lower_bound(pending.begin(), pending.end(), q);
        if (it == pending.end() || it->key != q.key) continue;
        for (int s = 0; s < hs; ++s) hist[k * hs + s] = (flip && s > 0 ? -1.0 : 1.0) * it->h[s];
        touched[k] = 1;
      }
    }
    pending.clear();
    // initial-overlap check of newly added spheres
    for (int64_t k = 0; k < M; ++k) {
      const int i = nb_i[k], j = nb_j[k];
      if (!fresh[i] && !fresh[j]) continue;
      const double d = (x[i] - x[j]).norm();
      const double ov = r[i] + r[j] - d;
      if (ov > cfg.initial_overlap_tolerance_m && !touched[k])
        throw std::invalid_argument("initial spheres overlap: particle ids " + std::to_string(id[i]) + " at " + fmtVec(x[i]) +
                                    " and " + std::to_string(id[j]) + " at " + fmtVec(x[j]) + " overlap by " + fmt(ov) +
                                    " m (tolerance " + fmt(cfg.initial_overlap_tolerance_m) + " m)");
    }
    std::fill(fresh.begin(), fresh.end(), 0);
    // geometry candidates (mesh triangles within r + skin)
    geo_start.assign(N + 1, 0);
    auto geoScan = [&](int i, auto&& emit) {
      const Eigen::Vector3d xi = x[i];
      const double cut = r[i] + skin;
      for (size_t mi = 0; mi < meshes.size(); ++mi) {
        const auto& me = meshes[mi];
        if ((xi.array() < me.lo.array() - cut).any() || (xi.array() > me.hi.array() + cut).any()) continue;
        for (int tI = 0; tI < me.mesh.triangleCount(); ++tI) {
          const auto& tv = me.mesh.triangle(tI);
          const Eigen::Vector3d& a = me.world[tv[0]];
          const Eigen::Vector3d& b = me.world[tv[1]];
          const Eigen::Vector3d& c = me.world[tv[2]];
          const Eigen::Vector3d tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
          if ((xi.array() < tlo.array() - cut).any() || (xi.array() > thi.array() + cut).any()) continue;
          TriangleFeature ft;
          const Eigen::Vector3d cp = closestPointOnTriangle(xi, a, b, c, &ft);
          if ((xi - cp).squaredNorm() < cut * cut) emit(me.tri_offset + tI);
        }
      }
    };
    if (!meshes.empty()) {
#pragma omp parallel for num_threads(nt) schedule(static)
      for (int i = 0; i < N; ++i) {
        int cnt = 0;
        geoScan(i, [&](int) { ++cnt; });
        geo_start[i + 1] = cnt;
      }
      for (int i = 0; i < N; ++i) geo_start[i + 1] += geo_start[i];
      geo_tri.assign(geo_start[N], 0);
#pragma omp parallel for num_threads(nt) schedule(static)
      for (int i = 0; i < N; ++i) {
        int k = geo_start[i];
        geoScan(i, [&](int g) { geo_tri[k++] = g; });
      }
    } else {
      geo_tri.clear();
    }
    geo_near.assign(N, 0);
    for (int i = 0; i < N; ++i) {
      bool near = (geo_start[i + 1] > geo_start[i]) || gkey[static_cast<size_t>(i) * kGeoSlots] != -1;
      for (size_t p = 0; p < planes.size() && !near; ++p) near = (x[i] - planes[p].p).dot(planes[p].n) < r[i] + skin;
      geo_near[i] = near ? 1 : 0;
      if (!near) { fg[i].setZero(); tg[i].setZero(); mrg[i] = 0.0; }
    }
    x_build = x;
    for (auto& me : meshes) me.world_at_build = me.world;
    max_disp2 = 0.0;
    mesh_disp = 0.0;
    list_valid = true;
    force_rebuild = false;
    ++rebuilds;
    stats.neighbor_rebuilds = rebuilds;
    stats.list_entries = M;
    max_row = -1;
    e_rstar.clear();  // entryConstants() at the next pair pass (prepare() may still change kcoef)
  }

  bool needRebuild() const {
    if (!list_valid || force_rebuild) return true;
    const double d = std::sqrt(max_disp2);
    return 2.0 * d > cfg.neighbor_skin_m || d + mesh_disp > cfg.neighbor_skin_m;
  }

  // ---------------------------------------------------------------- forces
  double armTo(int i, const Eigen::Vector3d& point, double fallback) const {
    return body[i] >= 0 ? (point - clumps[body[i]].x).norm() : fallback;
  }

  // Pair and geometry contacts: pairSetup() before the threads start, pairPhase() by
  // every thread of the team, the counters after. The steps without effects run the pair
  // phase and the integration in one parallel region (forcesAndIntegration()).
  void pairForces() {
    pairSetup();
    int64_t touching = 0, geo_count = 0;
#pragma omp parallel num_threads(nt) reduction(+ : touching, geo_count)
    pairPhase(touching, geo_count);
    stats.touching_pairs = touching;
    stats.geometry_contacts = geo_count;
  }

  void pairSetup() {  // shared inputs of the pair phase
    const int N = n();
    for (auto& a : acc) a.resize(N);
    for (auto& rc : records) rc.clear();
    if (simd_pairs) {
      if (max_row < 0) {
        max_row = 0;
        for (int i = 0; i < N; ++i) max_row = std::max(max_row, nb_start[i + 1] - nb_start[i]);
      }
      if (e_rstar.size() != nb_j.size()) entryConstants();  // (sizes e_ct and e_pair too)
      usePartition(nt);  // the team size asked for; pairPhase() redoes it if the team differs
    }
  }

  // Rows [part[t], deferredEnd(t)) of block t are covered by an earlier block's
  // accumulator too: integrated after the pair phase (integrateDeferred()).
  int deferredEnd(int t) const {
    int end = part[t];
    for (int a = 0; a < t; ++a) end = std::max(end, acc_hi[a]);
    return std::min(end, part[t + 1]);
  }

  // After the pair phase's barrier: every block's deferred rows, shared evenly by the team
  // (any thread may integrate any sphere: it reads every accumulator), then the clumps.
  void integrateDeferred(double& md2) {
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

  void usePartition(int T) {
    acc_used = T;
    makePartition(T);
    acc_ptr.resize(T);
    for (int a = 0; a < T; ++a) acc_ptr[a] = acc[a].data();
  }

  // One thread's share of the pair phase (inside a parallel region; needs geometryOf,
  // below, for the wall and mesh contacts). Callers that read the accumulators of other
  // threads next put a barrier after it. With md2 (forcesAndIntegration()), the SIMD path
  // also integrates the spheres of its rows that no other thread's accumulator covers,
  // chunk by chunk while their data are in cache, and returns true: the rest are left to
  // integrateDeferred() after the barrier.
  bool pairPhase(int64_t& touching, int64_t& geo_count, double* md2 = nullptr) {
    const int N = n();
    const auto& opt = cfg.model;
    const double maxov = cfg.max_overlap_fraction;
    {
      const int tid = omp_get_thread_num();
      Flag& fl = flags[tid];
      auto& rec = records[tid];
      GeoScratch scratch;
      Acc* A = acc[tid].data();
      if (!simd_pairs || omp_get_num_threads() != nt) {  // (the same in every thread)
#pragma omp single
        usePartition(omp_get_num_threads());
      }  // (barrier)
      std::fill(A + acc_lo[tid], A + acc_hi[tid], Acc{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0});
      if (simd_pairs) {
        OnTheFlyIntegration otf;
        if (md2) {
          otf.in = integrationInputs();
          otf.from = deferredEnd(tid);
          otf.fl = &iflags[tid];
          otf.md2 = md2;
        }
        pairBlockSimd(part[tid], part[tid + 1], tid, A, fl, rec, scratch, touching, geo_count, md2 ? &otf : nullptr);
        return md2 != nullptr;
      } else
#pragma omp for schedule(static)
      for (int i = 0; i < N; ++i) {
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
          double* h = &hist[static_cast<size_t>(k) * hs];
          if (d2 >= rs * rs) {
            if (touched[k]) {
              std::fill(h, h + hs, 0.0);
              touched[k] = 0;
            }
            continue;
          }
          detail::SpherePair<detail::ScalarLanes> sp;
          detail::spherePair<detail::ScalarLanes>(detail::lanes(d), d2, ri, r[j], detail::lanes(vi), detail::lanes(wi),
                                                  detail::lanes(v[j]), detail::lanes(w[j]), maxov, sp);
          if (sp.too_deep) fl.set(i, kOverlap, sp.delta);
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
          const LawConstants& lc = law[mati * nm + mat[j]];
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
        }
        A[i].f += Fi;
        A[i].t += Ti;
        A[i].mr += Mi;
        geo_count += geometryOf(i, fl, rec, scratch);
      }
    }
    return false;
  }

  struct Cand {
    uint64_t key;
    Eigen::Vector3d c;
    int mesh, tri, type, feature;  // type 0 face, 1 edge, 2 vertex
    bool keep;
  };

  struct GeoScratch {
    Cand cand[48];
    int32_t covered[96];
    int64_t new_key[kGeoSlots];
    double new_hist[kGeoSlots * 7];
  };

  // Per list entry constants of the pair path, exactly as contactForce() derives them:
  // r* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j), K1 = (5 min Y) r*,
  // k_t = stiffness_factor K1, c_t = (damping_factor 2) sqrt(m* k_t). Radii and masses
  // only change with a rebuild, so they are computed once per rebuild.
  std::vector<double> e_rstar, e_ct;
  std::vector<int32_t> e_pair;  // material-pair index mat_i * nm + mat_j
  void entryConstants() {
    const int64_t M = static_cast<int64_t>(nb_j.size());
    e_rstar.resize(M);
    e_ct.resize(M);
    e_pair.resize(M);
#pragma omp parallel for num_threads(nt) schedule(static)
    for (int64_t k = 0; k < M; ++k) {
      const int i = nb_i[k], j = nb_j[k];
      const double rs = r[i] + r[j];
      const double r_star = r[i] * r[j] / rs;
      const double m_star = m[i] * m[j] / (m[i] + m[j]);
      e_rstar[k] = r_star;
      e_ct[k] = tangentialDamping(law[mat[i] * nm + mat[j]], r_star, m_star);
      e_pair[k] = mat[i] * nm + mat[j];
    }
  }

  // Row blocks of the threads and the index range [acc_lo, acc_hi) each thread's
  // accumulator can receive (its rows and their partners j > i); integrate() adds only
  // those ranges (the rest is +0, adding it changes nothing). The SIMD path balances the
  // blocks by a cost estimate per row (3 + list entries), a function of the neighbour list
  // only (so a run continued from a checkpoint splits as the uninterrupted one), and the
  // results depend only on the state and the thread count. The scalar path keeps omp for
  // schedule(static) with full ranges.
  std::vector<int> part, acc_lo, acc_hi;
  std::vector<const Acc*> acc_ptr;
  int64_t part_rebuild = -1;
  int part_threads = 0;
  void makePartition(int T) {
    const int N = n();
    if (part_rebuild == rebuilds && part_threads == T && static_cast<int>(part.size()) == T + 1 && part[T] == N) return;
    part_rebuild = rebuilds;
    part_threads = T;
    part.assign(T + 1, 0);
    acc_lo.assign(T, 0);
    acc_hi.assign(T, N);
    if (!simd_pairs) {  // not used for rows; the accumulators are full
      part[T] = N;
      return;
    }
    std::vector<int64_t> cum(N + 1, 0);
    for (int i = 0; i < N; ++i) cum[i + 1] = cum[i] + 3 + (nb_start[i + 1] - nb_start[i]);
    for (int t = 1; t < T; ++t) {
      const int64_t target = cum[N] * t / T;
      part[t] = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
      part[t] = std::max(part[t - 1], std::min(part[t], N));
    }
    part[T] = N;
    for (int t = 0; t < T; ++t) {
      const int b = part[t], e = part[t + 1];
      int hi = e;
      for (int i = b; i < e; ++i)
        if (nb_start[i + 1] > nb_start[i]) hi = std::max(hi, nb_j[nb_start[i + 1] - 1] + 1);  // rows are sorted
      acc_lo[t] = effects.empty() ? b : 0;  // effects add into acc[0] anywhere
      acc_hi[t] = effects.empty() ? hi : N;
    }
  }

  // The chunk's row stride as a compile-time constant when the longest row allows it
  // (max_row <= 64): the gather and scatter then address every field at a fixed offset
  // from one pointer (no stride arithmetic, no spilled field pointers). 1092 doubles:
  // 8736 bytes, 544 modulo 4 KiB (no two of the 28 fields 4K-alias).
  static constexpr int kFixedCap = detail::kPairChunkStride;  // kChunkTarget + 68
  static_assert(kFixedCap > kChunkTarget + 4 && kFixedCap % 4 == 0, "chunk stride");

  // Constants of the integration (integrationInputs(), integrateRange()).
  struct IntegrationInputs {
    double h, vmax2;
    Eigen::Vector3d grav;
    int na, n;
    bool one_full;  // one accumulator covering every sphere (1 thread): no per-sphere range loop
  };
  // Rows [from, e) of a block whose spheres no other thread's accumulator covers are
  // integrated after their chunk: later rows read only partners j > row, so nothing reads
  // these spheres again in this step.
  struct OnTheFlyIntegration {
    IntegrationInputs in;
    int from = 0;
    Flag* fl = nullptr;
    double* md2 = nullptr;
  };
  // Particle pairs of the rows [b, e) through the SIMD kernel, then their geometry
  // contacts. Same operations in the same order as the scalar loop in pairPhase(): the
  // kernel evaluates contactForce() per lane (pair_kernel.h), the accumulation below adds
  // in list order. A chunk holds whole rows (about kChunkTarget list entries); every loop
  // runs flat over entries or contacts, without a per-row inner loop (its exit is a
  // mispredicted branch per row).
  void pairBlockSimd(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                     int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf) {
    if (kChunkTarget + max_row + 4 <= kFixedCap)
      pairBlockSimdT<kFixedCap>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
    else
      pairBlockSimdT<0>(b, e, tid, A, fl, rec, scratch, touching, geo_count, otf);
  }
  template <int kCap>  // 0: the stride is ch.cap at run time
  void pairBlockSimdT(int b, int e, int tid, Acc* A, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& scratch,
                      int64_t& touching, int64_t& geo_count, OnTheFlyIntegration* otf) {
    PairChunk& ch = chunks[tid];
    if (kCap > 0) {
      if (ch.cap != kCap) ch.reserve(kCap);
    } else if (ch.cap < kChunkTarget + max_row + 4) {
      ch.reserve(kChunkTarget + max_row + 4);
    }
    auto& row_f = row_sums[tid];
    if (static_cast<int>(row_f.size()) < kChunkTarget) row_f.resize(kChunkTarget);
    detail::PairKernelArgs ka;
    ka.coef = law.data();
    ka.dt = dt;
    ka.cohesion_area = cfg.model.cohesion_area;
    ka.max_overlap_fraction = cfg.max_overlap_fraction;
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
    const bool all_near = geo_near.size() != x.size();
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
        if (all_near || geo_near[i]) {
          __builtin_prefetch(GKey + static_cast<size_t>(i) * kGeoSlots);
          __builtin_prefetch(GHist + static_cast<size_t>(i) * kGeoSlots * 4);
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
        __builtin_prefetch(H + static_cast<size_t>(k) * 4);  // read in pass B, written after the kernel
        if (apart & (Tch[k] != 0)) {
          std::fill(H + static_cast<size_t>(k) * 4, H + static_cast<size_t>(k + 1) * 4, 0.0);
          Tch[k] = 0;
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
        const double* h = H + static_cast<size_t>(Ck[c]) * 4;
        col[detail::kH0 * S] = h[0]; col[detail::kH1 * S] = h[1]; col[detail::kH2 * S] = h[2]; col[detail::kH3 * S] = h[3];
        const int p = EPair[Ck[c]];  // Mat[i] * nm + Mat[j]
        Cp[c] = p;
        uniform = uniform && p == pair0;
      }
      if (n > 0) {
        for (int c = n; c < ((n + 3) & ~3); ++c) {  // padding lanes: copies of the last contact
          for (int f = 0; f < detail::kInFields; ++f) in[f * S + c] = in[f * S + n - 1];
          Cp[c] = Cp[n - 1];
        }
        ka.n = n;
        ka.cap = ch.cap;
        ka.in = in;
        ka.out = ch.out.data();
        ka.cpair = Cp;
        ka.uniform = uniform;
        ka.pair = pair0;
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
            double* h = H + static_cast<size_t>(k) * 4;
            h[0] = out[detail::kO0 * S + c]; h[1] = out[detail::kO1 * S + c];
            h[2] = out[detail::kO2 * S + c]; h[3] = out[detail::kO3 * S + c];
            const double delta = out[detail::kDelta * S + c], fs = out[detail::kFs * S + c];
            if (out[detail::kOverlapFlag * S + c] != 0.0) fl.set(i, kOverlap, delta);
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
      }
      for (int i = row0; i < row; ++i)
        if (all_near || geo_near[i]) geo_count += geometryOf(i, fl, rec, scratch);
      // (a flagged contact stops it: the blow-up report shows the sphere before the step)
      if (otf && fl.reason == kNone && row > otf->from)
        integrateRange(std::max(row0, otf->from), row, otf->in, *otf->fl, *otf->md2);
    }
  }

  // Geometry (wall and mesh) contacts of sphere i: forces into fg/tg/mrg, history slots,
  // mesh contact records. Returns the number of geometry contacts.
  int64_t geometryOf(int i, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& sc) {
    const auto& opt = cfg.model;
    const bool record_planes = !effects.empty();
    Cand* cand = sc.cand;
    int32_t* covered = sc.covered;
    int64_t* new_key = sc.new_key;
    double* new_hist = sc.new_hist;
    int64_t count = 0;
    fg[i].setZero();
    tg[i].setZero();
    mrg[i] = 0.0;
    const Eigen::Vector3d xi = x[i];
    const double ri = r[i];
    int nc = 0;
    for (size_t p = 0; p < planes.size(); ++p) {
      const double s = (xi - planes[p].p).dot(planes[p].n);
      if (s < ri && nc < 48) cand[nc++] = Cand{kPlaneKeyBit | p, xi - s * planes[p].n, -1, static_cast<int>(p), 3, 0, true};
    }
    if (!meshes.empty()) {
      for (int q = geo_start[i]; q < geo_start[i + 1]; ++q) {
        const int gt = geo_tri[q];
        const int mi = tri_mesh[gt], tI = tri_local[gt];
        const auto& me = meshes[mi];
        const auto& tv = me.mesh.triangle(tI);
        TriangleFeature ft;
        const Eigen::Vector3d cp = closestPointOnTriangle(xi, me.world[tv[0]], me.world[tv[1]], me.world[tv[2]], &ft);
        if ((xi - cp).squaredNorm() >= ri * ri || nc >= 48) continue;
        Cand c{0, cp, mi, tI, 0, tI, true};
        switch (ft) {
          case TriangleFeature::kFace: c.type = 0; c.feature = tI; break;
          case TriangleFeature::kEdge0: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[0]; break;
          case TriangleFeature::kEdge1: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[1]; break;
          case TriangleFeature::kEdge2: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[2]; break;
          case TriangleFeature::kVertex0: c.type = 2; c.feature = tv[0]; break;
          case TriangleFeature::kVertex1: c.type = 2; c.feature = tv[1]; break;
          case TriangleFeature::kVertex2: c.type = 2; c.feature = tv[2]; break;
        }
        c.key = (static_cast<uint64_t>(mi + 1) << 40) | (static_cast<uint64_t>(c.type) << 36) | static_cast<uint64_t>(c.feature);
        cand[nc++] = c;
      }
      // De-duplication across shared edges and vertices: faces always count; an edge
      // counts once and only if no face of a triangle sharing it touches; a vertex counts
      // once and only if no touching face or edge belongs to a triangle around it.
      int ncov = 0;
      for (int a = 0; a < nc; ++a)
        if (cand[a].type == 0 && ncov < 96) covered[ncov++] = meshes[cand[a].mesh].tri_offset + cand[a].tri;
      const int nface_cov = ncov;
      for (int a = 0; a < nc; ++a) {
        if (cand[a].type != 1) continue;
        const auto& me = meshes[cand[a].mesh];
        bool drop = false;
        for (int b = 0; b < a && !drop; ++b) drop = cand[b].keep && cand[b].key == cand[a].key;
        for (int et : me.mesh.edgeTriangles(cand[a].feature))
          for (int q = 0; q < nface_cov && !drop; ++q) drop = covered[q] == me.tri_offset + et;
        cand[a].keep = !drop;
        if (!drop)
          for (int et : me.mesh.edgeTriangles(cand[a].feature))
            if (ncov < 96) covered[ncov++] = me.tri_offset + et;
      }
      for (int a = 0; a < nc; ++a) {
        if (cand[a].type != 2) continue;
        const auto& me = meshes[cand[a].mesh];
        bool drop = false;
        for (int b = 0; b < a && !drop; ++b) drop = cand[b].keep && cand[b].key == cand[a].key;
        for (int vt : me.mesh.vertexTriangles(cand[a].feature))
          for (int q = 0; q < ncov && !drop; ++q) drop = covered[q] == me.tri_offset + vt;
        cand[a].keep = !drop;
      }
    }
    int nk = 0;
    const int64_t* old_key = &gkey[static_cast<size_t>(i) * kGeoSlots];
    const double* old_hist = &ghist[static_cast<size_t>(i) * kGeoSlots * hs];
    for (int a = 0; a < nc; ++a) {
      if (!cand[a].keep) continue;
      if (nk >= kGeoSlots) { fl.set(i, kGeoOverflow, nc); break; }
      const Cand& c = cand[a];
      double* h = &new_hist[nk * hs];
      histZero(h, hs);
      for (int s = 0; s < kGeoSlots && old_key[s] != -1; ++s)  // the used slots come first
        if (old_key[s] == static_cast<int64_t>(c.key)) { histCopy(old_hist + s * hs, h, hs); break; }
      new_key[nk] = static_cast<int64_t>(c.key);
      ++nk;
      Eigen::Vector3d dvec = xi - c.c;
      const double dist = dvec.norm();
      ContactGeometry g;
      int gmat;
      Eigen::Vector3d vgeo, wgeo;
      if (c.type == 3) {
        g.n = planes[c.tri].n;
        g.delta = ri - (xi - planes[c.tri].p).dot(g.n);
        gmat = planes[c.tri].material;
        vgeo.setZero();
        wgeo.setZero();
      } else {
        const auto& me = meshes[c.mesh];
        if (!(dist > 1e-12 * ri)) { fl.set(i, kOverlap, ri); continue; }
        g.n = dvec / dist;
        g.delta = ri - dist;
        gmat = me.material;
        wgeo = me.kin.angular_velocity;
        vgeo = me.kin.velocity + wgeo.cross(c.c - me.kin.position);
      }
      if (g.delta > cfg.max_overlap_fraction * ri) fl.set(i, kOverlap, g.delta);
      const Eigen::Vector3d ai = c.c - xi;
      g.r_star = ri;
      g.m_star = m[i];
      g.geometry = true;
      g.arm_i = armTo(i, c.c, ai.norm());
      g.arm_j = 0.0;
      g.v_rel = v[i] + w[i].cross(ai) - vgeo;
      g.w_rel = w[i] - wgeo;
      ContactResult out;
      const LawConstants& lc = law[mat[i] * nm + gmat];
      contactForce(lc, tangentialDamping(lc, g.r_star, g.m_star), opt, g, dt, h, out);
      fg[i] += out.force;
      tg[i] += ai.cross(out.force) + out.torque_i;
      mrg[i] += out.rolling_i;
      ++count;
      if (c.mesh >= 0 || record_planes)
        rec.push_back(GeoRecord{i, c.mesh, gmat, g.n, c.c, out.force, out.torque_i, g.v_rel, g.delta, ri});
    }
    int64_t* ok = &gkey[static_cast<size_t>(i) * kGeoSlots];
    double* oh = &ghist[static_cast<size_t>(i) * kGeoSlots * hs];
    if (nk == 0 && ok[0] == -1) return count;  // no geometry contact before or now: nothing to write
    // The slots are always written as [nk keys, then -1 with zero history]: beyond the old
    // and the new count they already hold -1 and zeros (no stores there: they were up to
    // 8 cache lines per sphere, mostly misses)
    int old_n = 0;
    while (old_n < kGeoSlots && ok[old_n] != -1) ++old_n;
    const int ns = std::max(nk, old_n);
    for (int s = 0; s < ns; ++s) {
      ok[s] = s < nk ? new_key[s] : -1;
      if (s < nk) histCopy(new_hist + s * hs, oh + s * hs, hs);
      else histZero(oh + s * hs, hs);
    }
    return count;
  }

  void applyEffects() {
    // Batch of every touching contact: pair entries first (entry order), then geometry
    // records (particle order).
    std::vector<int64_t> entries;
    for (int64_t k = 0; k < static_cast<int64_t>(touched.size()); ++k)
      if (touched[k]) entries.push_back(k);
    std::vector<const GeoRecord*> geo;
    for (const auto& rec : records)
      for (const auto& g : rec) geo.push_back(&g);
    const size_t B = entries.size() + geo.size();
    std::vector<int32_t> part(B), mi(B), mj(B);
    std::vector<uint8_t> isg(B);
    std::vector<Eigen::Vector3d> nrm(B), pt(B), vr(B), add(B, Eigen::Vector3d::Zero());
    std::vector<double> ov(B), rst(B);
    for (size_t c = 0; c < entries.size(); ++c) {
      const int64_t k = entries[c];
      const int i = nb_i[k], j = nb_j[k];
      const Eigen::Vector3d d = x[i] - x[j];
      const double dist = d.norm();
      part[c] = i; mi[c] = mat[i]; mj[c] = mat[j]; isg[c] = 0;
      nrm[c] = d / dist;
      ov[c] = r[i] + r[j] - dist;
      rst[c] = r[i] * r[j] / (r[i] + r[j]);
      const Eigen::Vector3d ai = -(r[i] - 0.5 * ov[c]) * nrm[c], aj = (r[j] - 0.5 * ov[c]) * nrm[c];
      pt[c] = x[i] + ai;
      vr[c] = v[i] + w[i].cross(ai) - v[j] - w[j].cross(aj);
    }
    for (size_t q = 0; q < geo.size(); ++q) {
      const size_t c = entries.size() + q;
      const GeoRecord& g = *geo[q];
      part[c] = g.particle; mi[c] = mat[g.particle]; mj[c] = g.material_j; isg[c] = 1;
      nrm[c] = g.n; ov[c] = g.overlap; rst[c] = g.r_star; pt[c] = g.point; vr[c] = g.v_rel;
    }
    ContactBatch b;
    b.size = B;
    b.particle = part.data(); b.material_i = mi.data(); b.material_j = mj.data(); b.geometry = isg.data();
    b.normal = nrm.data(); b.overlap = ov.data(); b.r_star = rst.data(); b.point = pt.data(); b.v_rel = vr.data();
    for (const auto& e : effects) e->accumulate(b, add.data());
    for (size_t c = 0; c < entries.size(); ++c) {
      const int64_t k = entries[c];
      const int i = nb_i[k], j = nb_j[k];
      Acc* A = acc[0].data();
      A[i].f += add[c];
      A[i].t += (pt[c] - x[i]).cross(add[c]);
      A[j].f -= add[c];
      A[j].t -= (pt[c] - x[j]).cross(add[c]);
    }
    for (size_t q = 0; q < geo.size(); ++q) {
      const size_t c = entries.size() + q;
      GeoRecord& g = const_cast<GeoRecord&>(*geo[q]);
      fg[g.particle] += add[c];
      tg[g.particle] += (g.point - x[g.particle]).cross(add[c]);
      g.force += add[c];
    }
  }

  void integrate() {
    double md2 = 0.0;
#pragma omp parallel num_threads(nt) reduction(max : md2)
    integratePhase(md2);
    max_disp2 = md2;
  }

  // Pair phase, then integration, in one parallel region (one fork and join per step, not
  // two; same operations, so the same results as pairForces() then integrate()). A flag
  // raised by the pair phase skips the rest of the integration; checkFlags() then reports
  // it (spheres integrated on the fly before it keep their new state).
  void forcesAndIntegration() {
    pairSetup();
    int64_t touching = 0, geo_count = 0;
    double md2 = 0.0;
#pragma omp parallel num_threads(nt) reduction(+ : touching, geo_count) reduction(max : md2)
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

  IntegrationInputs integrationInputs() const {  // after the partition of this pass
    const int na = acc_used;
    return IntegrationInputs{dt, cfg.max_speed_mps * cfg.max_speed_mps, cfg.gravity_m_per_s2, na, n(),
                             na == 1 && acc_lo[0] <= 0 && acc_hi[0] >= n()};
  }
  // Integration of the spheres [i0, i1) (free spheres; clump elements only store their
  // force, torque and rolling torque for integrateClumps()). Reads every thread's
  // accumulator through acc_ptr; flags go to fl, the largest squared displacement since
  // the last rebuild to md2.
  void integrateRange(int i0, int i1, const IntegrationInputs& in, Flag& fl, double& md2) {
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
    const Eigen::Vector3d* __restrict FG = fg.data();
    const Eigen::Vector3d* __restrict TG = tg.data();
    const double* __restrict MRG = mrg.data();
    const double* __restrict IM = inv_m.data();
    const double* __restrict II = inv_i.data();
    const int32_t* __restrict Body = body.data();
    for (int i = i0; i < i1; ++i) {
      Eigen::Vector3d F = FG[i], T = TG[i];
      double Mr = MRG[i];
      if (one_full) {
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
        f[i] = F; t[i] = T; mr[i] = Mr;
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
  void integratePhase(double& md2) {
    const IntegrationInputs in = integrationInputs();
    const int T = omp_get_num_threads(), tid = omp_get_thread_num();
    integrateRange(static_cast<int>(static_cast<int64_t>(in.n) * tid / T),
                   static_cast<int>(static_cast<int64_t>(in.n) * (tid + 1) / T), in, iflags[tid], md2);
    integrateClumps(md2);
  }

  // Clumps from their elements' forces (inside a parallel region, after every sphere's
  // integrateRange(): starts with a barrier).
  void integrateClumps(double& md2) {
    if (clumps.empty()) return;
#pragma omp barrier
    const double h = dt;
    const Eigen::Vector3d grav = cfg.gravity_m_per_s2;
    const double vmax2 = cfg.max_speed_mps * cfg.max_speed_mps;
    const int C = static_cast<int>(clumps.size());
    Flag& fl = iflags[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (int c = 0; c < C; ++c) {
      Clump& cl = clumps[c];
      const auto& idx = clump_idx[c];
      Eigen::Vector3d F = cl.mass * grav, T = Eigen::Vector3d::Zero();
      double Mr = 0.0;
      for (int e : idx) {
        F += f[e];
        T += (x[e] - cl.x).cross(f[e]) + t[e];
        Mr += mr[e];
      }
      cl.v += F * (h / cl.mass);
      cl.x += cl.v * h;
      Eigen::Matrix3d R = cl.q.toRotationMatrix();
      Eigen::Vector3d wb = R.transpose() * cl.w;
      const Eigen::Vector3d Tb = R.transpose() * T;
      wb += h * (Tb - wb.cross(cl.inertia.cwiseProduct(wb))).cwiseQuotient(cl.inertia);
      const double wn = wb.norm();
      if (Mr > 0.0 && wn > 0.0) {
        const Eigen::Vector3d nw = wb - h * Mr * (wb / wn).cwiseQuotient(cl.inertia);
        wb = nw.dot(wb) <= 0.0 ? Eigen::Vector3d::Zero() : nw;
      }
      const double ang = wb.norm() * h;
      if (ang > 0.0) cl.q = (cl.q * Eigen::Quaterniond(Eigen::AngleAxisd(ang, wb.normalized()))).normalized();
      R = cl.q.toRotationMatrix();
      cl.w = R * wb;
      for (size_t q = 0; q < idx.size(); ++q) {
        const int e = idx[q];
        const Eigen::Vector3d arm = R * cl.offsets[q];
        x[e] = cl.x + arm;
        v[e] = cl.v + cl.w.cross(arm);
        w[e] = cl.w;
        const double v2 = v[e].squaredNorm();
        if (!x[e].allFinite() || !std::isfinite(v2)) fl.set(e, kNonFinite, v2);
        else if (v2 > vmax2) fl.set(e, kSpeed, std::sqrt(v2));
        md2 = std::max(md2, (x[e] - x_build[e]).squaredNorm());
      }
    }
  }

  void reduceMeshForces() {
    for (auto& me : meshes) { me.force.setZero(); me.torque.setZero(); }
    for (const auto& rec : records)
      for (const auto& g : rec) {
        if (g.mesh < 0) continue;
        auto& me = meshes[g.mesh];
        me.force -= g.force;
        me.torque += (g.point - me.kin.position).cross(-g.force) - g.torque_i;
      }
  }

  void checkFlags(const char* phase, std::vector<Flag>& raised) {
    Flag worst;
    for (auto& fl : raised) {
      if (fl.reason != kNone) worst.set(fl.index, fl.reason, fl.value);
      fl = Flag{};
    }
    if (worst.reason == kNone) return;
    const int i = worst.index;
    std::string why;
    switch (worst.reason) {
      case kOverlap: why = "overlap " + fmt(worst.value) + " m exceeds max_overlap_fraction = " + fmt(cfg.max_overlap_fraction) + " of the radius (time step too large or particles pushed together)"; break;
      case kNonFinite: why = "non-finite position or velocity"; break;
      case kSpeed: why = "speed " + fmt(worst.value) + " m/s exceeds max_speed_mps = " + fmt(cfg.max_speed_mps); break;
      case kGeoOverflow: why = "touches more than " + std::to_string(kGeoSlots) + " wall/mesh features at once"; break;
    }
    const std::string msg = "DEM blow-up at step " + std::to_string(steps) + ", t = " + fmt(time) + " s (" + phase +
                            "): particle id " + std::to_string(id[i]) + " (radius " + fmt(r[i]) + " m" +
                            (body[i] >= 0 ? ", element of clump " + std::to_string(body[i]) : std::string()) + ") at " +
                            fmtVec(x[i]) + " m, velocity " + fmtVec(v[i]) + " m/s: " + why;
    throw BlowUpError(msg, id[i], x[i], v[i], time, steps, why);
  }

  void oneStep() {
    updateMeshes();
    if (needRebuild()) rebuild();
    if (effects.empty()) {
      forcesAndIntegration();
      checkFlags("contact forces", flags);
    } else {
      pairForces();  // pair and geometry contacts in one pass over the spheres
      checkFlags("contact forces", flags);
      applyEffects();
      integrate();
    }
    reduceMeshForces();
    time += dt;
    ++steps;
    checkFlags("integration", iflags);
  }
};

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
  impl_->nt = config.threads > 0 ? config.threads : omp_get_max_threads();
  impl_->hs = contactHistorySize(config.model);
  impl_->records.resize(impl_->nt);
  impl_->acc.resize(impl_->nt);
  impl_->flags.resize(impl_->nt);
  impl_->iflags.resize(impl_->nt);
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
  I.geo_near.clear();  // every sphere checks the geometry until the next rebuild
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
  auto& I = *impl_;
  if (c < 0 || c >= clumpCount()) throw std::out_of_range("clump index " + std::to_string(c));
  std::vector<int> keep;
  for (int i = 0; i < I.n(); ++i)
    if (I.body[i] != c) keep.push_back(i);
  if (I.list_valid) I.collectHistory();
  I.clumps.erase(I.clumps.begin() + c);
  I.permute(keep);
  for (auto& b : I.body)
    if (b > c) --b;
  I.refreshClumpIndex();
  I.force_rebuild = true;
  I.prepared = false;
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

double Simulation::bytesPerSphere() const {
  const auto& I = *impl_;
  if (I.n() == 0) return 0.0;
  auto b = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  double s = b(I.x) + b(I.v) + b(I.w) + b(I.x_build) + b(I.fg) + b(I.tg) + b(I.f) + b(I.t) + b(I.r) + b(I.m) +
             b(I.inv_m) + b(I.inv_i) + b(I.mrg) + b(I.mr) + b(I.id) + b(I.mat) + b(I.body) + b(I.idx_of_id) +
             b(I.fresh) + b(I.gkey) + b(I.ghist) + b(I.nb_i) + b(I.nb_j) + b(I.nb_start) +
             b(I.hist) + b(I.touched) + b(I.geo_start) + b(I.geo_tri) + b(I.geo_near) + b(I.e_rstar) + b(I.e_ct) + b(I.e_pair);
  for (const auto& a : I.acc) s += b(a);
  for (const auto& c : I.chunks) s += static_cast<double>(c.bytes());
  for (const auto& c : I.row_sums) s += b(c);
  return s / I.n();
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

void Simulation::saveCheckpoint(const std::string& path, uint64_t key) const {
  const auto& I = *impl_;
  if (!I.meshes.empty()) throw std::runtime_error("saveCheckpoint: tool meshes are present; checkpoints hold beds (spheres, clumps, walls) only");
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) throw std::runtime_error(path + ": cannot write checkpoint");
  o.write("SBDEMCKP", 8);
  put(o, kCheckpointVersion);
  put(o, key);
  const int32_t hs = I.hs;
  put(o, hs);
  put(o, I.time); put(o, I.steps); put(o, I.next_id); put(o, I.rebuilds); put(o, I.max_disp2);
  uint8_t lv = I.list_valid ? 1 : 0;
  put(o, lv);
  putVec(o, I.x); putVec(o, I.v); putVec(o, I.w); putVec(o, I.x_build); putVec(o, I.r); putVec(o, I.m);
  putVec(o, I.inv_m); putVec(o, I.inv_i); putVec(o, I.id); putVec(o, I.mat); putVec(o, I.body); putVec(o, I.fresh);
  putVec(o, I.gkey); putVec(o, I.ghist);
  uint64_t nc = I.clumps.size();
  put(o, nc);
  for (const auto& c : I.clumps) {
    put(o, c.x); put(o, c.v); put(o, c.w);
    Eigen::Vector4d q = c.q.coeffs();
    put(o, q); put(o, c.mass); put(o, c.inertia); put(o, c.material);
    putVec(o, c.element_ids); putVec(o, c.offsets);
  }
  uint64_t np = I.planes.size();
  put(o, np);
  for (const auto& p : I.planes) { put(o, p.p); put(o, p.n); put(o, p.material); }
  putVec(o, I.nb_i); putVec(o, I.nb_j); putVec(o, I.nb_start); putVec(o, I.hist); putVec(o, I.touched);
  putVec(o, I.pending);
  o.write("SBDEMEND", 8);
  if (!o) throw std::runtime_error(path + ": write failed");
}

void Simulation::loadCheckpoint(const std::string& path, uint64_t key) {
  auto& I = *impl_;
  if (I.n() != 0 || !I.planes.empty() || !I.meshes.empty()) throw std::runtime_error("loadCheckpoint: the engine must be empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "SBDEMCKP", 8) != 0) throw std::runtime_error(path + ": not a soilbin DEM checkpoint");
  uint32_t ver = 0;
  get(in, ver);
  if (ver != kCheckpointVersion)
    throw std::runtime_error(path + ": checkpoint version " + std::to_string(ver) + ", this build reads version " + std::to_string(kCheckpointVersion));
  uint64_t k = 0;
  get(in, k);
  if (k != key) {
    std::ostringstream s;
    s << std::hex << path << ": checkpoint made by configuration key " << k << ", expected " << key;
    throw std::runtime_error(s.str());
  }
  int32_t hs = 0;
  get(in, hs);
  if (hs != I.hs) throw std::runtime_error(path + ": checkpoint history layout (" + std::to_string(hs) + " values per contact) does not match the contact model (" + std::to_string(I.hs) + ")");
  get(in, I.time); get(in, I.steps); get(in, I.next_id); get(in, I.rebuilds); get(in, I.max_disp2);
  uint8_t lv = 0;
  get(in, lv);
  getVec(in, I.x); getVec(in, I.v); getVec(in, I.w); getVec(in, I.x_build); getVec(in, I.r); getVec(in, I.m);
  getVec(in, I.inv_m); getVec(in, I.inv_i); getVec(in, I.id); getVec(in, I.mat); getVec(in, I.body); getVec(in, I.fresh);
  getVec(in, I.gkey); getVec(in, I.ghist);
  for (int mi : I.mat)
    if (mi < 0 || mi >= I.materials.size()) throw std::runtime_error(path + ": checkpoint refers to material " + std::to_string(mi) + " not in the table");
  uint64_t nc = 0;
  get(in, nc);
  I.clumps.resize(nc);
  for (auto& c : I.clumps) {
    get(in, c.x); get(in, c.v); get(in, c.w);
    Eigen::Vector4d q;
    get(in, q);
    c.q.coeffs() = q;
    get(in, c.mass); get(in, c.inertia); get(in, c.material);
    getVec(in, c.element_ids); getVec(in, c.offsets);
  }
  uint64_t np = 0;
  get(in, np);
  I.planes.resize(np);
  for (auto& p : I.planes) { get(in, p.p); get(in, p.n); get(in, p.material); }
  getVec(in, I.nb_i); getVec(in, I.nb_j); getVec(in, I.nb_start); getVec(in, I.hist); getVec(in, I.touched);
  getVec(in, I.pending);
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "SBDEMEND", 8) != 0) throw std::runtime_error(path + ": checkpoint truncated or corrupt");
  const size_t N = I.x.size();
  if (I.v.size() != N || I.r.size() != N || I.id.size() != N || I.gkey.size() != N * kGeoSlots)
    throw std::runtime_error(path + ": checkpoint arrays have inconsistent sizes");
  I.fg.assign(N, Eigen::Vector3d::Zero()); I.tg.assign(N, Eigen::Vector3d::Zero());
  I.f.assign(N, Eigen::Vector3d::Zero()); I.t.assign(N, Eigen::Vector3d::Zero());
  I.mrg.assign(N, 0.0); I.mr.assign(N, 0.0);
  I.rebuildIdIndex();
  I.list_valid = lv != 0;
  if (I.list_valid) {
    const int64_t M = static_cast<int64_t>(I.nb_i.size());
    I.geo_start.assign(N + 1, 0);
    I.geo_tri.clear();
    I.stats.list_entries = M;
  }
  I.force_rebuild = !I.list_valid;
  I.prepared = false;
  I.max_row = -1;
  I.geo_near.clear();
  I.part_rebuild = -1;
  I.e_rstar.clear();
}

}  // namespace soilbin_twin::dem
