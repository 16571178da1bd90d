#include "granmod/dem/forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <omp.h>
#include <unistd.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "granmod/core/error.hpp"
#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {

namespace {

/// Pairs per stress chunk: the Love-Weber sums run lane by lane within a chunk, then over the
/// chunks in order (a fixed tree: the same for any thread count).
constexpr std::size_t kChunkPairs = 64 * kPairLanes;

/// Doubles per packed record, and per position record (x, y, R: fields 0, 1 and kRadius).
constexpr std::int32_t kRecord = sizeof(PackedParticle) / sizeof(double);
constexpr std::int32_t kPositionRecord = sizeof(PackedPosition) / sizeof(double);
constexpr std::int32_t kRadius = 5;
static_assert(sizeof(PackedParticle) == 64 && sizeof(PackedPosition) == 32);

/// Where field f of a record of `Stride` doubles lies (a position record has no velocities).
template <std::int32_t Stride>
constexpr std::int32_t field_offset(std::int32_t f) {
  return Stride == kPositionRecord && f == kRadius ? 2 : f;
}

/// Image-shift vectors h * shift of the list's shift table.
void shift_vectors(const State& s, double* sx, double* sy) {
  for (std::size_t k = 0; k < s.list.shifts.size(); ++k) {
    const core::Vec2 v = s.cell.shift_vector(s.list.shifts[k]);
    sx[k] = v.x;
    sy[k] = v.y;
  }
}

/// Packs what the pair loop reads of each particle into its record, make(s, i)
/// (packed_particle: one cache line; packed_position: half of one).
template <class Record>
void pack_records(const State& s, std::vector<Record>& out,
                  Record (*make)(const State&, std::size_t)) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  out.resize(s.size());
  Record* o = out.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    o[i] = make(s, i);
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
inline constexpr std::size_t kForceStride = Friction ? 3 : 2;

/// Per-lane partial sums of one chunk (with want_stress): the Love-Weber sum f (x) l, the sum of
/// |f| over the pairs and their count (the pairs with a force).
enum : std::size_t { kSxx, kSxy, kSyx, kSyy, kForceSum, kForceCount, kChunkSums };
struct LaneSums {
  double v[kChunkSums][kPairLanes] = {};
};

/// A chunk's sums from its lanes (the first `lanes`), lane by lane.
void store_chunk_sums(const LaneSums& st, std::size_t lanes, double* out) {
  for (std::size_t q = 0; q < kChunkSums; ++q) {
    out[q] = 0.0;
    for (std::size_t l = 0; l < lanes; ++l) out[q] += st.v[q][l];
  }
}

/// The two records of each lane's pair as the block reads them: in place from the records of
/// Stride doubles (the compiler's gathers), or from a transposed copy (TransposedRecords).
template <std::int32_t Stride>
struct RecordsInPlace {
  const double* b;
  const PairArrays& a;
  const double *sx, *sy;
  std::size_t k0;
  double p(std::size_t l, std::int32_t field) const {
    return b[static_cast<std::int32_t>(a.pi[k0 + l]) * Stride + field_offset<Stride>(field)];
  }
  double q(std::size_t l, std::int32_t field) const {
    return b[static_cast<std::int32_t>(a.pj[k0 + l]) * Stride + field_offset<Stride>(field)];
  }
  double shift_x(std::size_t l) const { return sx[a.shift[k0 + l]]; }
  double shift_y(std::size_t l) const { return sy[a.shift[k0 + l]]; }
  template <bool Friction>
  void store_force(std::size_t l, double fx, double fy, double ft) const {
    constexpr std::size_t kStride = kForceStride<Friction>;
    a.force[kStride * (k0 + l)] = fx;
    a.force[kStride * (k0 + l) + 1] = fy;
    if constexpr (Friction) a.force[kStride * (k0 + l) + 2] = ft;
  }
};

/// Field by field (structure of arrays) for the kPairLanes lanes of one block.
struct alignas(64) TransposedRecords {
  double pf[kRecord][kPairLanes], qf[kRecord][kPairLanes], shx[kPairLanes], shy[kPairLanes];
  double p(std::size_t l, std::int32_t field) const {
    return pf[static_cast<std::size_t>(field)][l];
  }
  double q(std::size_t l, std::int32_t field) const {
    return qf[static_cast<std::size_t>(field)][l];
  }
  double shift_x(std::size_t l) const { return shx[l]; }
  double shift_y(std::size_t l) const { return shy[l]; }
  // the pair forces lane by lane (written to ws.pair_force by store_forces)
  alignas(64) double fx[kPairLanes], fy[kPairLanes], ft[kPairLanes];
  template <bool>
  void store_force(std::size_t l, double x, double y, double t) {
    fx[l] = x;
    fy[l] = y;
    ft[l] = t;
  }
};

/// The contact law (evaluate_as, contact_law.hpp) for the kPairLanes pairs from k0 (all of
/// them exist). Branch-free: the contact test and the Coulomb limit are selects, so the block
/// is one SIMD pass over the lanes, reading the records r (x y vx vy omega radius inv_mass).
template <bool Friction, bool Damped, bool Stress, bool Bonded, class Records>
[[gnu::always_inline]] inline void pair_block(Records& r, const PairArrays& a, std::size_t k0,
                                              const core::Mat2& L, const ContactLaw& law, double dt,
                                              LaneSums& st) {
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#pragma GCC unroll 1
#endif
  for (std::size_t l = 0; l < kPairLanes; ++l) {
    const std::size_t k = k0 + l;
    const double dx = r.q(l, 0) + r.shift_x(l) - r.p(l, 0);
    const double dy = r.q(l, 1) + r.shift_y(l) - r.p(l, 1);
    const double r2 = dx * dx + dy * dy;
    const double rs = r.p(l, kRadius) + r.q(l, kRadius);
    const bool touch = Bonded || r2 < rs * rs;
    const double dist = std::sqrt(r2);
    const double inv_r = 1.0 / dist;
    const double nx = dx * inv_r, ny = dy * inv_r;
    PairInput in;
    in.overlap = rs - dist;
    if constexpr (Bonded) in.rest_overlap = a.rest[k];
    if constexpr (Damped || Friction) {  // the velocities (not in a position record)
      const double rvx = r.q(l, 2) - r.p(l, 2) + L.xx * dx + L.xy * dy;
      const double rvy = r.q(l, 3) - r.p(l, 3) + L.yx * dx + L.yy * dy;
      in.vn = rvx * nx + rvy * ny;
      if constexpr (Damped) in.meff = 1.0 / (r.p(l, 6) + r.q(l, 6));
      if constexpr (Friction) {
        in.vt = ny * -rvx + nx * rvy - (r.q(l, 5) * r.q(l, 4) + r.p(l, 5) * r.p(l, 4));
        in.spring = a.spring[k];
        in.dt = dt;
      }
    }
    const PairOutput out = evaluate_as<Friction, Bonded>(law, in);
    const double fn = touch ? out.fn : 0.0;
    const double ft = touch ? out.ft : 0.0;
    // contacts that open lose their spring (also in a frictionless loop)
    a.spring[k] = touch ? (Friction ? out.spring : a.spring[k]) : 0.0;
    const double fx = fn * nx - ft * ny;
    const double fy = fn * ny + ft * nx;
    r.template store_force<Friction>(l, fx, fy, ft);
    if constexpr (Stress) {
      st.v[kSxx][l] += fx * dx;
      st.v[kSxy][l] += fx * dy;
      st.v[kSyx][l] += fy * dx;
      st.v[kSyy][l] += fy * dy;
      const double f = Friction ? std::sqrt(fn * fn + ft * ft) : std::fabs(fn);
      st.v[kForceSum][l] += f;
      st.v[kForceCount][l] += f > 0.0 ? 1.0 : 0.0;  // exact in a double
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

/// Whether the law variant reads position records (no velocities, no masses).
template <bool Friction, bool Damped>
inline constexpr bool kReadsPositions = !Friction && !Damped;

/// Doubles per record the law variant reads.
template <bool Friction, bool Damped>
inline constexpr std::int32_t kStrideFor =
    kReadsPositions<Friction, Damped> ? kPositionRecord : kRecord;

/// The blocks of pairs [k0, k1) (k1 - k0 a multiple of kPairLanes).
template <bool Friction, bool Damped, bool Stress, bool Bonded>
GRANMOD_PAIR_CLONES void pair_range(const double* b, const PairArrays& a, std::size_t k0,
                                    std::size_t k1, const double* sx, const double* sy,
                                    const core::Mat2& L, const ContactLaw& law, double dt,
                                    LaneSums& st) {
  for (std::size_t k = k0; k < k1; k += kPairLanes) {
    RecordsInPlace<kStrideFor<Friction, Damped>> r{b, a, sx, sy, k};
    pair_block<Friction, Damped, Stress, Bonded>(r, a, k, L, law, dt, st);
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GRANMOD_TRANSPOSED_RECORDS 1
// The AVX-512 of x86-64-v4 added to the build's own target (a native build keeps its other
// features, so pair_block inlines into the loop in any build).
#define GRANMOD_AVX512 __attribute__((target("avx512f,avx512bw,avx512cd,avx512dq,avx512vl,fma")))
// GCC 12's AVX-512 shuffle intrinsics pass an undefined vector as their unused merge source,
// which -Wmaybe-uninitialized reports inside the header (GCC bug 105593, fixed in GCC 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

/// Reads the records of 8 particles (one 64-byte line each, one register) and transposes them
/// to 8 registers of one field each (3 x 8 two-source shuffles instead of 56 scalar loads).
GRANMOD_AVX512 inline void transpose_records(const double* b, const std::uint32_t* index,
                                             double (&out)[kRecord][kPairLanes]) {
  static_assert(kRecord == 8 && kPairLanes == 8, "an 8 x 8 transposition");
  __m512d r[8];
  for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(b + std::size_t{index[l]} * kRecord);
  __m512d t[8];
  for (int l = 0; l < 8; l += 2) {
    t[l] = _mm512_unpacklo_pd(r[l], r[l + 1]);      // fields 0 2 4 6 of lanes l, l+1
    t[l + 1] = _mm512_unpackhi_pd(r[l], r[l + 1]);  // fields 1 3 5 7
  }
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  __m512d u[8];
  for (int g = 0; g < 8; g += 4) {                              // lanes g..g+3
    u[g] = _mm512_permutex2var_pd(t[g], lo, t[g + 2]);          // fields 0, 4
    u[g + 1] = _mm512_permutex2var_pd(t[g + 1], lo, t[g + 3]);  // fields 1, 5
    u[g + 2] = _mm512_permutex2var_pd(t[g], hi, t[g + 2]);      // fields 2, 6
    u[g + 3] = _mm512_permutex2var_pd(t[g + 1], hi, t[g + 3]);  // fields 3, 7
  }
  const __m512i first = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
  const __m512i second = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  for (int f = 0; f < 4; ++f) {
    _mm512_store_pd(out[f], _mm512_permutex2var_pd(u[f], first, u[f + 4]));
    _mm512_store_pd(out[f + 4], _mm512_permutex2var_pd(u[f], second, u[f + 4]));
  }
}

/// The same for position records (x, y, R, pad; 4 doubles): two to a register, 4 unpacks and
/// 3 two-source shuffles for the 8 records; fields 0, 1 and kRadius of out are written.
GRANMOD_AVX512 inline void transpose_positions(const double* b, const std::uint32_t* index,
                                               double (&out)[kRecord][kPairLanes]) {
  static_assert(kPositionRecord == 4 && kPairLanes == 8, "8 records of 4 doubles");
  __m512d r[4];
  for (int l = 0; l < 4; ++l) {
    const double* lo = b + std::size_t{index[2 * l]} * kPositionRecord;
    const double* hi = b + std::size_t{index[2 * l + 1]} * kPositionRecord;
    r[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(lo)), _mm256_load_pd(hi), 1);
  }
  // r[l] = x y R p of records 2l and 2l + 1; within 128-bit lanes:
  const __m512d xr01 = _mm512_unpacklo_pd(r[0], r[1]);  // x0 x2 R0 R2 x1 x3 R1 R3
  const __m512d yp01 = _mm512_unpackhi_pd(r[0], r[1]);  // y0 y2 p0 p2 y1 y3 p1 p3
  const __m512d xr45 = _mm512_unpacklo_pd(r[2], r[3]);  // the same for records 4 to 7
  const __m512d yp45 = _mm512_unpackhi_pd(r[2], r[3]);
  const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
  const __m512i second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  _mm512_store_pd(out[0], _mm512_permutex2var_pd(xr01, first, xr45));
  _mm512_store_pd(out[1], _mm512_permutex2var_pd(yp01, first, yp45));
  _mm512_store_pd(out[kRadius], _mm512_permutex2var_pd(xr01, second, xr45));
}

/// Writes the lanes' forces to the interleaved pair slots (fx, fy[, ft]) of pairs k..k+7: each
/// output register takes its fx and fy by one two-source permutation and its ft by a masked one.
template <bool Friction>
GRANMOD_AVX512 inline void store_forces(const TransposedRecords& r, double* force) {
  const __m512d fx = _mm512_load_pd(r.fx), fy = _mm512_load_pd(r.fy);
  if constexpr (Friction) {
    const __m512d ft = _mm512_load_pd(r.ft);
    const __m512d o0 = _mm512_permutex2var_pd(fx, _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10), fy);
    const __m512d o1 = _mm512_permutex2var_pd(fx, _mm512_setr_epi64(0, 3, 11, 0, 4, 12, 0, 5), fy);
    const __m512d o2 = _mm512_permutex2var_pd(fx, _mm512_setr_epi64(13, 0, 6, 14, 0, 7, 15, 0), fy);
    _mm512_storeu_pd(
        force, _mm512_mask_permutexvar_pd(o0, 0x24, _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 0, 0), ft));
    _mm512_storeu_pd(force + 8, _mm512_mask_permutexvar_pd(
                                    o1, 0x49, _mm512_setr_epi64(2, 0, 0, 3, 0, 0, 4, 0), ft));
    _mm512_storeu_pd(force + 16, _mm512_mask_permutexvar_pd(
                                     o2, 0x92, _mm512_setr_epi64(0, 5, 0, 0, 6, 0, 0, 7), ft));
  } else {
    _mm512_storeu_pd(force,
                     _mm512_permutex2var_pd(fx, _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), fy));
    _mm512_storeu_pd(force + 8,
                     _mm512_permutex2var_pd(fx, _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), fy));
  }
}

/// The AVX-512 transpositions and force stores (for transposed_blocks).
struct Avx512 {
  template <bool Positions>
  GRANMOD_AVX512 static void transpose(const double* b, const std::uint32_t* index,
                                       double (&out)[kRecord][kPairLanes]) {
    if constexpr (Positions) {
      transpose_positions(b, index, out);
    } else {
      transpose_records(b, index, out);
    }
  }
  GRANMOD_AVX512 static void shifts(const std::int32_t* shift, const double* sx, const double* sy,
                                    TransposedRecords& r) {
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(shift));
    _mm512_store_pd(r.shx, _mm512_i32gather_pd(i, sx, 8));
    _mm512_store_pd(r.shy, _mm512_i32gather_pd(i, sy, 8));
  }
  template <bool Friction>
  GRANMOD_AVX512 static void store(const TransposedRecords& r, double* force) {
    store_forces<Friction>(r, force);
  }
};

// AVX2 with FMA (x86-64-v3) added to the build's own target, for CPUs without AVX-512.
#define GRANMOD_AVX2 __attribute__((target("avx2,fma")))

/// The AVX2 transpositions and force stores: 4 lanes per pass, each pair of fields of 4 records
/// read as two 128-bit halves per register (r0 | r2 and r1 | r3) and split by one unpack each.
struct Avx2 {
  template <bool Positions>
  GRANMOD_AVX2 static void transpose(const double* b, const std::uint32_t* index,
                                     double (&out)[kRecord][kPairLanes]) {
    constexpr std::int32_t kStride = Positions ? kPositionRecord : kRecord;
    for (std::size_t g = 0; g < kPairLanes; g += 4) {
      const double* r[4];
      for (std::size_t l = 0; l < 4; ++l) r[l] = b + std::size_t{index[g + l]} * kStride;
      for (std::int32_t f = 0; f < kStride; f += 2) {  // fields f and f + 1 of the 4 lanes
        const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_pd(r[0] + f)),
                                               _mm_load_pd(r[2] + f), 1);
        const __m256d c = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_pd(r[1] + f)),
                                               _mm_load_pd(r[3] + f), 1);
        // a position record's fields 2 and 3 are R and the pad
        const auto lo = static_cast<std::size_t>(Positions && f == 2 ? kRadius : f);
        _mm256_store_pd(&out[lo][g], _mm256_unpacklo_pd(a, c));
        if (!Positions || f == 0) _mm256_store_pd(&out[lo + 1][g], _mm256_unpackhi_pd(a, c));
      }
    }
  }
  GRANMOD_AVX2 static void shifts(const std::int32_t* shift, const double* sx, const double* sy,
                                  TransposedRecords& r) {
    for (std::size_t l = 0; l < kPairLanes; ++l) {
      r.shx[l] = sx[shift[l]];
      r.shy[l] = sy[shift[l]];
    }
  }
  template <bool Friction>
  GRANMOD_AVX2 static void store(const TransposedRecords& r, double* force) {
    if constexpr (Friction) {
      for (std::size_t l = 0; l < kPairLanes; ++l) {
        force[3 * l] = r.fx[l];
        force[3 * l + 1] = r.fy[l];
        force[3 * l + 2] = r.ft[l];
      }
    } else {
      for (std::size_t g = 0; g < kPairLanes; g += 4) {
        const __m256d fx = _mm256_load_pd(r.fx + g), fy = _mm256_load_pd(r.fy + g);
        const __m256d lo = _mm256_unpacklo_pd(fx, fy), hi = _mm256_unpackhi_pd(fx, fy);
        _mm256_storeu_pd(force + 2 * g, _mm256_permute2f128_pd(lo, hi, 0x20));
        _mm256_storeu_pd(force + 2 * g + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
      }
    }
  }
};

/// pair_range with the records transposed in registers by Isa: the same pair_block.
template <bool Friction, bool Damped, bool Stress, bool Bonded, class Isa>
[[gnu::always_inline]] inline void transposed_blocks(const double* b, const PairArrays& a,
                                                     std::size_t k0, std::size_t k1,
                                                     const double* sx, const double* sy,
                                                     const core::Mat2& L, const ContactLaw& law,
                                                     double dt, LaneSums& st) {
  TransposedRecords r;
  for (std::size_t k = k0; k < k1; k += kPairLanes) {
    Isa::template transpose<kReadsPositions<Friction, Damped>>(b, a.pi + k, r.pf);
    Isa::template transpose<kReadsPositions<Friction, Damped>>(b, a.pj + k, r.qf);
    Isa::shifts(a.shift + k, sx, sy, r);
    pair_block<Friction, Damped, Stress, Bonded>(r, a, k, L, law, dt, st);
    Isa::template store<Friction>(r, a.force + kForceStride<Friction> * k);
  }
}

/// transposed_blocks on AVX-512 CPUs.
template <bool Friction, bool Damped, bool Stress, bool Bonded>
GRANMOD_AVX512 void pair_range_avx512(const double* b, const PairArrays& a, std::size_t k0,
                                      std::size_t k1, const double* sx, const double* sy,
                                      const core::Mat2& L, const ContactLaw& law, double dt,
                                      LaneSums& st) {
  transposed_blocks<Friction, Damped, Stress, Bonded, Avx512>(b, a, k0, k1, sx, sy, L, law, dt, st);
}

/// transposed_blocks on AVX2 CPUs.
template <bool Friction, bool Damped, bool Stress, bool Bonded>
GRANMOD_AVX2 void pair_range_avx2(const double* b, const PairArrays& a, std::size_t k0,
                                  std::size_t k1, const double* sx, const double* sy,
                                  const core::Mat2& L, const ContactLaw& law, double dt,
                                  LaneSums& st) {
  transposed_blocks<Friction, Damped, Stress, Bonded, Avx2>(b, a, k0, k1, sx, sy, L, law, dt, st);
}

#pragma GCC diagnostic pop

#else
#define GRANMOD_TRANSPOSED_RECORDS 0
#endif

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
  // the records as doubles (PackedParticle and PackedPosition: 8 and 4, standard layout)
  const auto* b = kReadsPositions<Friction, Damped>
                      ? reinterpret_cast<const double*>(ws.positions.data())
                      : reinterpret_cast<const double*>(ws.packed.data());
  const core::Mat2 grad_v = s.strain_rate;
  const PairArrays a{list.pair_i.data(), list.j.data(),        list.pair_shift.data(),
                     list.rest.data(),   s.list.spring.data(), ws.pair_force.data()};
  // the transposed records where the CPU has AVX-512 or AVX2 (the same blocks; equal to
  // rounding)
  auto range = pair_range<Friction, Damped, Stress, Bonded>;
#if GRANMOD_TRANSPOSED_RECORDS
  const bool avx512 = ws.loops != Loops::portable && ws.loops != Loops::avx2;
  if (avx512 && avx512_loops_supported()) {
    range = pair_range_avx512<Friction, Damped, Stress, Bonded>;
  } else if (ws.loops != Loops::portable && avx2_loops_supported()) {
    range = pair_range_avx2<Friction, Damped, Stress, Bonded>;
  }
#endif
  const std::size_t full = np / kPairLanes * kPairLanes;
  const std::size_t chunks = (full + kChunkPairs - 1) / kChunkPairs;
  double* cs = ws.chunk_sums.data();
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(static) if (np > 3 * kParallelThreshold)
  for (std::ptrdiff_t c = 0; c < nc; ++c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kChunkPairs;
    const std::size_t k1 = std::min(full, k0 + kChunkPairs);
    LaneSums st;
    range(b, a, k0, k1, sx, sy, grad_v, law, dt, st);
    if constexpr (Stress) store_chunk_sums(st, kPairLanes, cs + kChunkSums * std::size_t(c));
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
  LaneSums st;
  range(b, t, 0, kPairLanes, sx, sy, grad_v, law, dt, st);
  for (std::size_t l = 0; l < tail; ++l) {
    a.spring[full + l] = spring[l];
    for (std::size_t q = 0; q < kStride; ++q) {
      a.force[kStride * (full + l) + q] = force[kStride * l + q];
    }
  }
  if constexpr (Stress) store_chunk_sums(st, tail, cs + kChunkSums * chunks);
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

/// What the gather reads: the list's rows and columns and the pair slots.
struct GatherArrays {
  const std::uint32_t *row, *col, *col_pair;
  const double* pf;
};

/// Particle i's sums in a fixed order: its row (the pairs where it is first, +f_k, contiguous),
/// then its column (where it is second, -f_k); at sums f_t over both (the torque is R at).
template <bool Friction>
[[gnu::always_inline]] inline void pair_sums(const GatherArrays& g, std::size_t i, double& ax,
                                             double& ay, double& at) {
  constexpr std::size_t kStride = kForceStride<Friction>;
  ax = ay = at = 0.0;
  for (std::size_t k = g.row[i]; k < g.row[i + 1]; ++k) {
    ax += g.pf[kStride * k];
    ay += g.pf[kStride * k + 1];
    if constexpr (Friction) at += g.pf[kStride * k + 2];
  }
  for (std::uint32_t e = g.col[i]; e < g.col[i + 1]; ++e) {
    const std::size_t k = g.col_pair[e];
    ax -= g.pf[kStride * k];
    ay -= g.pf[kStride * k + 1];
    if constexpr (Friction) at += g.pf[kStride * k + 2];
  }
}

#if GRANMOD_TRANSPOSED_RECORDS
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

/// acc + (or - with Sub) the four (fx, fy) slots of a, one after the other.
template <bool Sub>
[[gnu::always_inline]] GRANMOD_AVX512 inline __m128d add_slots(__m128d acc, __m512d a) {
  const __m128d s[4] = {_mm512_castpd512_pd128(a), _mm512_extractf64x2_pd(a, 1),
                        _mm512_extractf64x2_pd(a, 2), _mm512_extractf64x2_pd(a, 3)};
  for (const __m128d v : s) acc = Sub ? _mm_sub_pd(acc, v) : _mm_add_pd(acc, v);
  return acc;
}

/// pair_sums of a frictionless law (slots of 2 doubles) for a particle with at most 8 pairs in
/// its row and 8 in its column, without the loops' data-dependent branches: masked loads of the
/// row's slots (4 to a register) and gathers of the column's, added slot by slot in pair_sums'
/// order (the unused slots add zeros), so the sums are bitwise the same. Returns false (nothing
/// done) for a longer row or column.
[[gnu::always_inline]] GRANMOD_AVX512 inline bool frictionless_sums_avx512(const GatherArrays& g,
                                                                           std::size_t i,
                                                                           double& ax, double& ay) {
  const std::uint32_t r0 = g.row[i], r = g.row[i + 1] - r0;
  const std::uint32_t c0 = g.col[i], c = g.col[i + 1] - c0;
  if (r > 8 || c > 8) return false;
  const double* pf = g.pf;
  const unsigned rm = (1u << (2 * r)) - 1u, cm = (1u << (2 * c)) - 1u;  // 2 bits per slot
  const double* row = pf + 2 * std::size_t{r0};
  __m128d acc =
      add_slots<false>(_mm_setzero_pd(), _mm512_maskz_loadu_pd(static_cast<__mmask8>(rm), row));
  if (r > 4) {
    acc = add_slots<false>(acc, _mm512_maskz_loadu_pd(static_cast<__mmask8>(rm >> 8), row + 8));
  }
  // the column's pairs k, and the slot's doubles 2k and 2k + 1 for 4 of them per gather
  const __m512i k = _mm512_cvtepu32_epi64(
      _mm256_maskz_loadu_epi32(static_cast<__mmask8>((1u << c) - 1u), g.col_pair + c0));
  const __m512i slot = _mm512_slli_epi64(k, 1);
  const __m512i xy = _mm512_setr_epi64(0, 1, 0, 1, 0, 1, 0, 1);
  const __m512i lo = _mm512_setr_epi64(0, 0, 1, 1, 2, 2, 3, 3);
  acc = add_slots<true>(acc, _mm512_mask_i64gather_pd(
                                 _mm512_setzero_pd(), static_cast<__mmask8>(cm),
                                 _mm512_add_epi64(_mm512_permutexvar_epi64(lo, slot), xy), pf, 8));
  if (c > 4) {
    const __m512i hi = _mm512_setr_epi64(4, 4, 5, 5, 6, 6, 7, 7);
    acc = add_slots<true>(
        acc,
        _mm512_mask_i64gather_pd(_mm512_setzero_pd(), static_cast<__mmask8>(cm >> 8),
                                 _mm512_add_epi64(_mm512_permutexvar_epi64(hi, slot), xy), pf, 8));
  }
  ax = _mm_cvtsd_f64(acc);
  ay = _mm_cvtsd_f64(_mm_unpackhi_pd(acc, acc));
  return true;
}

/// acc + (or - with Sub) the two (fx, fy) slots of a, one after the other.
template <bool Sub>
[[gnu::always_inline]] GRANMOD_AVX2 inline __m128d add_slot_pair(__m128d acc, __m256d a) {
  const __m128d lo = _mm256_castpd256_pd128(a), hi = _mm256_extractf128_pd(a, 1);
  acc = Sub ? _mm_sub_pd(acc, lo) : _mm_add_pd(acc, lo);
  return Sub ? _mm_sub_pd(acc, hi) : _mm_add_pd(acc, hi);
}

/// frictionless_sums_avx512 for AVX2 CPUs: masked loads of the row's slots (2 to a register)
/// and gathers of the column's, added slot by slot in pair_sums' order (the same bits).
[[gnu::always_inline]] GRANMOD_AVX2 inline bool frictionless_sums_avx2(const GatherArrays& g,
                                                                       std::size_t i, double& ax,
                                                                       double& ay) {
  const std::uint32_t r0 = g.row[i], r = g.row[i + 1] - r0;
  const std::uint32_t c0 = g.col[i], c = g.col[i + 1] - c0;
  if (r > 8 || c > 8) return false;
  const double* pf = g.pf;
  const __m256i slot_of_lane = _mm256_setr_epi64x(0, 0, 1, 1);
  const __m256i nr = _mm256_set1_epi64x(r), nc = _mm256_set1_epi64x(c);
  const double* row = pf + 2 * std::size_t{r0};
  __m128d acc = _mm_setzero_pd();
  for (int t = 0; t < 8; t += 2) {
    if (t == 4 && r <= 4) break;
    const __m256i m = _mm256_cmpgt_epi64(nr, _mm256_add_epi64(slot_of_lane, _mm256_set1_epi64x(t)));
    acc = add_slot_pair<false>(acc, _mm256_maskload_pd(row + 2 * t, m));
  }
  const __m128i c4 = _mm_set1_epi32(static_cast<std::int32_t>(c));
  const auto* cp = reinterpret_cast<const int*>(g.col_pair + c0);
  const __m256i xy = _mm256_setr_epi64x(0, 1, 0, 1);
  for (int h = 0; h < 8; h += 4) {
    if (h == 4 && c <= 4) break;
    const __m256i k = _mm256_cvtepu32_epi64(
        _mm_maskload_epi32(cp + h, _mm_cmpgt_epi32(c4, _mm_setr_epi32(h, h + 1, h + 2, h + 3))));
    const __m256i slot = _mm256_slli_epi64(k, 1);
    for (int t = 0; t < 4; t += 2) {
      const __m256i m =
          _mm256_cmpgt_epi64(nc, _mm256_add_epi64(slot_of_lane, _mm256_set1_epi64x(h + t)));
      const __m256i at = t == 0 ? _mm256_permute4x64_epi64(slot, 0x50)   // lanes 0 0 1 1
                                : _mm256_permute4x64_epi64(slot, 0xFA);  // lanes 2 2 3 3
      acc = add_slot_pair<true>(
          acc, _mm256_mask_i64gather_pd(_mm256_setzero_pd(), pf, _mm256_add_epi64(at, xy),
                                        _mm256_castsi256_pd(m), 8));
    }
  }
  ax = _mm_cvtsd_f64(acc);
  ay = _mm_cvtsd_f64(_mm_unpackhi_pd(acc, acc));
  return true;
}

#pragma GCC diagnostic pop
#endif

/// Particle i's force and torque from its sums, then its half kick (if Kick).
template <bool Friction, bool Kick>
[[gnu::always_inline]] inline void store_particle(State& s, std::size_t i, double ax, double ay,
                                                  double at, const HalfKick& kick) {
  s.fx[i] = ax;
  s.fy[i] = ay;
  s.torque[i] = Friction ? s.radius[i] * at : 0.0;  // R * 0 without friction
  if constexpr (Kick) half_kick_one(s, i, kick.h, kick.gb);
}

template <bool Friction, bool Kick>
void gather_portable(State& s, const GatherArrays& g, const HalfKick& kick) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax, ay, at;
    pair_sums<Friction>(g, i, ax, ay, at);
    store_particle<Friction, Kick>(s, i, ax, ay, at, kick);
  }
}

#if GRANMOD_TRANSPOSED_RECORDS
/// gather_portable of a frictionless law with frictionless_sums_avx512 where it applies (the same
/// bits), compiled without contracted multiply-adds so that the kick rounds as the portable
/// code does.
template <bool Kick>
GRANMOD_AVX512 __attribute__((optimize("fp-contract=off"))) void gather_frictionless_avx512(
    State& s, const GatherArrays& g, const HalfKick& kick) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax, ay, at = 0.0;
    if (!frictionless_sums_avx512(g, i, ax, ay)) pair_sums<false>(g, i, ax, ay, at);
    store_particle<false, Kick>(s, i, ax, ay, at, kick);
  }
}

/// gather_frictionless_avx512 with frictionless_sums_avx2 (AVX2 CPUs). A copy, not a shared
/// template: the target must be on the function with the OpenMP loop (which is outlined before
/// inlining), and a helper without it cannot inline the targeted sums.
template <bool Kick>
GRANMOD_AVX2 __attribute__((optimize("fp-contract=off"))) void gather_frictionless_avx2(
    State& s, const GatherArrays& g, const HalfKick& kick) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax, ay, at = 0.0;
    if (!frictionless_sums_avx2(g, i, ax, ay)) pair_sums<false>(g, i, ax, ay, at);
    store_particle<false, Kick>(s, i, ax, ay, at, kick);
  }
}

/// Whether the AVX-512 gather pays: where each thread's particles, ~80 bytes of gather data
/// each, overflow the L2 cache. In cache the portable loops are faster (their branches predict
/// well: 10,000 disks, 3.5 ns per particle against 6.5); out of it, mispredicted branches cancel
/// the loads in flight, and the gathers are 1.9x faster (50,000 disks: 14 ns against 7.5).
bool gather_overflows_cache(std::size_t particles) {
  static const long l2 = [] {
    const long v = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return v > 0 ? v : 1L << 20;
  }();
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  const std::size_t per_thread =
      particles > static_cast<std::size_t>(kParallelThreshold) ? particles / threads : particles;
  return per_thread * 80 > static_cast<std::size_t>(l2);
}
#endif

template <bool Friction, bool Kick>
void gather(State& s, const ForceWorkspace& ws, const HalfKick& kick) {
  const VerletList& list = s.list;
  const GatherArrays g{list.row_start.data(), list.col_start.data(), list.col_pair.data(),
                       ws.pair_force.data()};
#if GRANMOD_TRANSPOSED_RECORDS
  if constexpr (!Friction) {
    if (ws.loops != Loops::avx2 && ws.loops != Loops::portable && avx512_loops_supported()) {
      if (ws.loops == Loops::avx512 || gather_overflows_cache(s.size())) {
        gather_frictionless_avx512<Kick>(s, g, kick);
        return;
      }
    } else if (ws.loops != Loops::portable && avx2_loops_supported()) {
      gather_frictionless_avx2<Kick>(s, g, kick);  // faster in and out of cache
      return;
    }
  }
#endif
  gather_portable<Friction, Kick>(s, g, kick);
}

}  // namespace

bool avx2_loops_supported() {
#if GRANMOD_TRANSPOSED_RECORDS
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported;
#else
  return false;
#endif
}

const char* automatic_loops_name() {
  if (avx512_loops_supported()) return "avx512";
  return avx2_loops_supported() ? "avx2" : "portable";
}

bool avx512_loops_supported() {
#if GRANMOD_TRANSPOSED_RECORDS
  // the level the loop is compiled for (AVX-512 F, BW, CD, DQ, VL), checked once
  static const bool supported = __builtin_cpu_supports("x86-64-v4") != 0;
  return supported;
#else
  return false;
#endif
}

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
  ws.chunk_sums.resize(kChunkSums * (np / kChunkPairs + 2));
  const bool damped = law.gamma_n != 0.0 || (fr && law.gamma_t != 0.0);
  if (reads_positions_only(law)) {  // = !fr && !damped: the pair loop's kReadsPositions
    if (!ws.positions_current || ws.positions.size() != n) {
      pack_records(s, ws.positions, packed_position);
    }
  } else if (!ws.packed_current || ws.packed.size() != n) {
    pack_records(s, ws.packed, packed_particle);
  }
  ws.packed_current = ws.positions_current = false;
  if (fr) {
    damped ? pair_loop_for<true, true>(s, law, dt, ws, want_stress)
           : pair_loop_for<true, false>(s, law, dt, ws, want_stress);
  } else {
    damped ? pair_loop_for<false, true>(s, law, dt, ws, want_stress)
           : pair_loop_for<false, false>(s, law, dt, ws, want_stress);
  }
  sum_pair_forces(s, ws, kick);
  ForceSummary out;
  ws.contact_sums_current = want_stress;
  if (want_stress) {
    double sum[kChunkSums] = {};
    const std::size_t chunks = (np / kPairLanes * kPairLanes + kChunkPairs - 1) / kChunkPairs +
                               (np % kPairLanes != 0 ? 1 : 0);
    for (std::size_t c = 0; c < chunks; ++c) {  // fixed order: independent of the thread count
      for (std::size_t q = 0; q < kChunkSums; ++q) sum[q] += ws.chunk_sums[kChunkSums * c + q];
    }
    out.stress_raw = (1.0 / s.cell.area()) * core::Mat2{sum[kSxx], sum[kSxy], sum[kSyx], sum[kSyy]};
    ws.contact_force_sum = sum[kForceSum];
    ws.contacts = static_cast<std::size_t>(sum[kForceCount]);
  }
  return out;
}

void sum_pair_forces(State& s, const ForceWorkspace& ws, HalfKick kick) {
  const std::size_t n = s.size();
  if (ws.pair_force.size() != ws.pair_stride * s.list.size() || s.list.row_start.size() != n + 1 ||
      s.list.col_start.size() != n + 1) {
    throw ComputeError("force gather: the pair forces do not match the neighbour list");
  }
  s.fx.resize(n);
  s.fy.resize(n);
  s.torque.resize(n);
  if (ws.pair_stride == kForceStride<true>) {
    kick.enabled ? gather<true, true>(s, ws, kick) : gather<true, false>(s, ws, kick);
  } else {
    kick.enabled ? gather<false, true>(s, ws, kick) : gather<false, false>(s, ws, kick);
  }
  s.forces_valid = true;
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
