#include "granmod/dem/forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "granmod/core/error.hpp"
#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {

namespace {

/// Pairs per stress chunk: the Love-Weber sums run lane by lane within a chunk, then over the
/// chunks in order (a fixed tree: the same for any thread count).
constexpr std::size_t kChunkPairs = 64 * kPairLanes;

/// Doubles per packed record.
constexpr std::int32_t kRecord = sizeof(PackedParticle) / sizeof(double);
static_assert(sizeof(PackedParticle) == 64);

/// Image-shift vectors h * shift of the list's shift table.
void shift_vectors(const State& s, double* sx, double* sy) {
  for (std::size_t k = 0; k < s.list.shifts.size(); ++k) {
    const core::Vec2 v = s.cell.shift_vector(s.list.shifts[k]);
    sx[k] = v.x;
    sy[k] = v.y;
  }
}

/// Packs what the pair loop reads of each particle into one record (one cache line).
void pack(const State& s, ForceWorkspace& ws) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  ws.packed.resize(s.size());
  PackedParticle* out = ws.packed.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    out[i] = packed_particle(s, i);
  }
}

/// Inputs and outputs of the flat pair loop, indexed by pair.
struct PairArrays {
  const std::uint32_t *pi, *pj;
  const std::int32_t* shift;
  const double* rest;  // null: no rest overlaps
  double* spring;
  double* force;  // kForceStride<Friction> doubles per pair: fx, fy[, ft]
};

/// Doubles per pair in ForceWorkspace::pair_force.
template <bool Friction>
inline constexpr std::size_t kForceStride = Friction ? 4 : 2;

/// Per-lane Love-Weber partial sums of one chunk.
struct LaneStress {
  double xx[kPairLanes] = {}, xy[kPairLanes] = {}, yx[kPairLanes] = {}, yy[kPairLanes] = {};
};

/// The contact law (evaluate_as, contact_law.hpp) for the kPairLanes pairs from k0 (all of
/// them exist). Branch-free: the contact test and the Coulomb limit are selects, so the block
/// is one SIMD pass with gathers from the packed records.
template <bool Friction, bool Damped, bool Stress, bool Bonded>
inline void pair_block(const double* b, const PairArrays& a, std::size_t k0, const double* sx,
                       const double* sy, const core::Mat2& L, const ContactLaw& law, double dt,
                       LaneStress& st) {
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#pragma GCC unroll 1
#endif
  for (std::size_t l = 0; l < kPairLanes; ++l) {
    const std::size_t k = k0 + l;
    // record fields by offset (x y vx vy omega radius inv_mass): 32-bit gather indices
    const std::int32_t p = static_cast<std::int32_t>(a.pi[k]) * kRecord;
    const std::int32_t q = static_cast<std::int32_t>(a.pj[k]) * kRecord;
    const double dx = b[q] + sx[a.shift[k]] - b[p];
    const double dy = b[q + 1] + sy[a.shift[k]] - b[p + 1];
    const double r2 = dx * dx + dy * dy;
    const double rs = b[p + 5] + b[q + 5];
    const bool touch = Bonded || r2 < rs * rs;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    PairInput in;
    in.overlap = rs - r;
    if constexpr (Bonded) in.rest_overlap = a.rest[k];
    const double rvx = b[q + 2] - b[p + 2] + L.xx * dx + L.xy * dy;
    const double rvy = b[q + 3] - b[p + 3] + L.yx * dx + L.yy * dy;
    in.vn = rvx * nx + rvy * ny;
    if constexpr (Damped) in.meff = 1.0 / (b[p + 6] + b[q + 6]);
    if constexpr (Friction) {
      in.vt = ny * -rvx + nx * rvy - (b[q + 5] * b[q + 4] + b[p + 5] * b[p + 4]);
      in.spring = a.spring[k];
      in.dt = dt;
    }
    const PairOutput out = evaluate_as<Friction, Bonded>(law, in);
    const double fn = touch ? out.fn : 0.0;
    const double ft = touch ? out.ft : 0.0;
    // contacts that open lose their spring (also in a frictionless loop)
    a.spring[k] = touch ? (Friction ? out.spring : a.spring[k]) : 0.0;
    const double fx = fn * nx - ft * ny;
    const double fy = fn * ny + ft * nx;
    constexpr std::size_t kStride = kForceStride<Friction>;
    a.force[kStride * k] = fx;
    a.force[kStride * k + 1] = fy;
    if constexpr (Friction) a.force[kStride * k + 2] = ft;
    if constexpr (Stress) {
      st.xx[l] += fx * dx;
      st.xy[l] += fx * dy;
      st.yx[l] += fy * dx;
      st.yy[l] += fy * dy;
    }
  }
}

// A portable build (no AVX-512 at compile time) also carries AVX-512 and AVX2 versions of the
// pair blocks, chosen at load time for the CPU (GCC function multiversioning). Each is the same
// code, so the results stay bitwise identical for any thread count on a given machine; they
// may differ in the last bits between CPUs (fused multiply-adds).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX512F__)
#define GRANMOD_PAIR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define GRANMOD_PAIR_CLONES
#endif

/// The blocks of pairs [k0, k1) (k1 - k0 a multiple of kPairLanes).
template <bool Friction, bool Damped, bool Stress, bool Bonded>
GRANMOD_PAIR_CLONES void pair_range(const double* b, const PairArrays& a, std::size_t k0,
                                    std::size_t k1, const double* sx, const double* sy,
                                    const core::Mat2& L, const ContactLaw& law, double dt,
                                    LaneStress& st) {
  for (std::size_t k = k0; k < k1; k += kPairLanes) {
    pair_block<Friction, Damped, Stress, Bonded>(b, a, k, sx, sy, L, law, dt, st);
  }
}

template <bool Friction, bool Damped, bool Stress, bool Bonded>
void pair_loop(State& s, const ContactLaw& law, double dt, ForceWorkspace& ws) {
  const VerletList& list = s.list;
  const std::size_t np = list.size();
  if constexpr (Bonded) {
    if (list.rest.size() != np) {
      throw ComputeError("force loop: bonded contacts without rest overlaps");
    }
  }
  double sx[256], sy[256];
  shift_vectors(s, sx, sy);
  // the records as kRecord doubles each (PackedParticle is 8 doubles, standard layout)
  const auto* b = reinterpret_cast<const double*>(ws.packed.data());
  const core::Mat2 grad_v = s.strain_rate;
  const PairArrays a{list.pair_i.data(), list.j.data(),        list.pair_shift.data(),
                     list.rest.data(),   s.list.spring.data(), ws.pair_force.data()};
  const std::size_t full = np / kPairLanes * kPairLanes;
  const std::size_t chunks = (full + kChunkPairs - 1) / kChunkPairs;
  double* cs = ws.chunk_stress.data();
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(static) if (np > 3 * kParallelThreshold)
  for (std::ptrdiff_t c = 0; c < nc; ++c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kChunkPairs;
    const std::size_t k1 = std::min(full, k0 + kChunkPairs);
    LaneStress st;
    pair_range<Friction, Damped, Stress, Bonded>(b, a, k0, k1, sx, sy, grad_v, law, dt, st);
    if constexpr (Stress) {
      double* o = cs + 4 * static_cast<std::size_t>(c);
      o[0] = o[1] = o[2] = o[3] = 0.0;
      for (std::size_t l = 0; l < kPairLanes; ++l) {
        o[0] += st.xx[l];
        o[1] += st.xy[l];
        o[2] += st.yx[l];
        o[3] += st.yy[l];
      }
    }
  }
  // The last np % kPairLanes pairs: the same block on padded copies (dummy lanes discarded).
  const std::size_t tail = np - full;
  if (tail == 0) return;
  std::uint32_t pi[kPairLanes] = {}, pj[kPairLanes] = {};
  std::int32_t sh[kPairLanes] = {};
  constexpr std::size_t kStride = kForceStride<Friction>;
  double rest[kPairLanes] = {}, spring[kPairLanes] = {}, force[kStride * kPairLanes] = {};
  for (std::size_t l = 0; l < tail; ++l) {
    pi[l] = a.pi[full + l];
    pj[l] = a.pj[full + l];
    sh[l] = a.shift[full + l];
    if (Bonded) rest[l] = a.rest[full + l];
    spring[l] = a.spring[full + l];
  }
  const PairArrays t{pi, pj, sh, rest, spring, force};
  LaneStress st;
  pair_range<Friction, Damped, Stress, Bonded>(b, t, 0, kPairLanes, sx, sy, grad_v, law, dt, st);
  for (std::size_t l = 0; l < tail; ++l) {
    a.spring[full + l] = spring[l];
    for (std::size_t q = 0; q < kStride; ++q) {
      a.force[kStride * (full + l) + q] = force[kStride * l + q];
    }
  }
  if constexpr (Stress) {
    double* o = cs + 4 * chunks;
    o[0] = o[1] = o[2] = o[3] = 0.0;
    for (std::size_t l = 0; l < tail; ++l) {
      o[0] += st.xx[l];
      o[1] += st.xy[l];
      o[2] += st.yx[l];
      o[3] += st.yy[l];
    }
  }
}

/// Dispatches on the law (frictional, damped, bonded) and on want_stress.
template <bool Friction, bool Damped>
void pair_loop_for(State& s, const ContactLaw& law, double dt, ForceWorkspace& ws, bool stress) {
  if (law.bonded) {
    stress ? pair_loop<Friction, Damped, true, true>(s, law, dt, ws)
           : pair_loop<Friction, Damped, false, true>(s, law, dt, ws);
  } else {
    stress ? pair_loop<Friction, Damped, true, false>(s, law, dt, ws)
           : pair_loop<Friction, Damped, false, false>(s, law, dt, ws);
  }
}

/// Per-particle sums in a fixed order: its row (the pairs where it is first, +f_k, contiguous),
/// then its column (where it is second, -f_k); torque = R (sum of f_t), zero without friction;
/// then the optional half kick of the particle. Two loops instead of one over a signed index
/// list: no data-dependent branch on the sign.
template <bool Friction, bool Kick>
void gather(State& s, const ForceWorkspace& ws, const HalfKick& kick) {
  constexpr std::size_t kStride = kForceStride<Friction>;
  const VerletList& list = s.list;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  const std::uint32_t *row = list.row_start.data(), *col = list.col_start.data();
  const std::uint32_t* col_pair = list.col_pair.data();
  const double* pf = ws.pair_force.data();
  double *fx = s.fx.data(), *fy = s.fy.data(), *tq = s.torque.data();
  const double* rad = s.radius.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax = 0.0, ay = 0.0, at = 0.0;
    for (std::size_t k = row[i]; k < row[i + 1]; ++k) {
      ax += pf[kStride * k];
      ay += pf[kStride * k + 1];
      if constexpr (Friction) at += pf[kStride * k + 2];
    }
    for (std::uint32_t e = col[i]; e < col[i + 1]; ++e) {
      const std::size_t k = col_pair[e];
      ax -= pf[kStride * k];
      ay -= pf[kStride * k + 1];
      if constexpr (Friction) at += pf[kStride * k + 2];
    }
    fx[i] = ax;
    fy[i] = ay;
    tq[i] = rad[i] * at;
    if constexpr (Kick) half_kick_one(s, i, kick.h, kick.gb);
  }
}

}  // namespace

ForceSummary compute_forces(State& s, const ContactLaw& law, double dt, ForceWorkspace& ws,
                            bool want_stress, HalfKick kick) {
  const std::size_t n = s.size();
  const VerletList& list = s.list;
  if (list.row_start.size() != n + 1 || list.col_start.size() != n + 1 ||
      list.pair_i.size() != list.size() || list.pair_shift.size() != list.size()) {
    throw ComputeError("force loop: the neighbour list does not match the particles");
  }
  if (s.inv_mass.size() != n) refresh_masses(s);
  const std::size_t np = list.size();
  const bool fr = law.frictional();
  ws.pair_stride = fr ? kForceStride<true> : kForceStride<false>;
  ws.pair_force.resize(ws.pair_stride * np);
  ws.chunk_stress.resize(4 * (np / kChunkPairs + 2));
  s.fx.resize(n);
  s.fy.resize(n);
  s.torque.resize(n);
  if (!ws.packed_current || ws.packed.size() != n) pack(s, ws);
  ws.packed_current = false;
  const bool damped = law.gamma_n != 0.0 || (fr && law.gamma_t != 0.0);
  if (fr) {
    damped ? pair_loop_for<true, true>(s, law, dt, ws, want_stress)
           : pair_loop_for<true, false>(s, law, dt, ws, want_stress);
  } else {
    damped ? pair_loop_for<false, true>(s, law, dt, ws, want_stress)
           : pair_loop_for<false, false>(s, law, dt, ws, want_stress);
  }
  if (fr) {
    kick.enabled ? gather<true, true>(s, ws, kick) : gather<true, false>(s, ws, kick);
  } else {
    kick.enabled ? gather<false, true>(s, ws, kick) : gather<false, false>(s, ws, kick);
  }
  s.forces_valid = true;
  ForceSummary out;
  if (want_stress) {
    core::Mat2 sum;
    const std::size_t chunks = (np / kPairLanes * kPairLanes + kChunkPairs - 1) / kChunkPairs +
                               (np % kPairLanes != 0 ? 1 : 0);
    for (std::size_t c = 0; c < chunks; ++c) {  // fixed order: independent of the thread count
      sum.xx += ws.chunk_stress[4 * c];
      sum.xy += ws.chunk_stress[4 * c + 1];
      sum.yx += ws.chunk_stress[4 * c + 2];
      sum.yy += ws.chunk_stress[4 * c + 3];
    }
    out.stress_raw = (1.0 / s.cell.area()) * sum;
  }
  return out;
}

double contact_energy(const State& s, const ContactLaw& law) {
  const VerletList& list = s.list;
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const double dx = s.x[j] + sv.x - s.x[i], dy = s.y[j] + sv.y - s.y[i];
      const double overlap = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy);
      if (!law.bonded && !(overlap > 0.0)) continue;
      const double d = overlap - (list.rest.empty() ? 0.0 : list.rest[k]);
      e += 0.5 * law.kn * d * d;
      if (law.frictional()) e += 0.5 * law.kt * list.spring[k] * list.spring[k];
    }
  }
  return e;
}

core::Mat2 static_stress(const State& s, const ContactLaw& law) {
  const VerletList& list = s.list;
  core::Mat2 sum;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const core::Vec2 l{s.x[j] + sv.x - s.x[i], s.y[j] + sv.y - s.y[i]};
      const double r = core::norm(l);
      const double overlap = s.radius[i] + s.radius[j] - r;
      if (!law.bonded && !(overlap > 0.0)) continue;
      const core::Vec2 nrm = l / r;
      const double fn = -law.kn * (overlap - (list.rest.empty() ? 0.0 : list.rest[k]));
      const double ft = law.frictional() ? law.kt * list.spring[k] : 0.0;
      const core::Vec2 f = fn * nrm + ft * core::perp(nrm);
      sum += core::outer(f, l);
    }
  }
  return ((1.0 / s.cell.area()) * sum).sym();
}

}  // namespace granmod::dem
