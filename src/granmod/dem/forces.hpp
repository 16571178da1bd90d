#pragma once
// The one force loop (DESIGN.md section 5): evaluates the contact law (contact_law.hpp) for every
// pair of the Verlet list and gathers the pair forces into per-particle forces and torques.
// Two passes: a flat loop over the pairs, in blocks of kPairLanes (one SIMD vector of doubles
// with AVX-512) that read the two particles from packed 64-byte records, or 32-byte position
// records for a frictionless undamped law (on AVX-512 and AVX2 CPUs as whole or half lines,
// transposed in registers) and write the pair's force to its own slot k; then a loop
// over the particles that sums each particle's pairs in a fixed order (its row, then its column).
// No atomics, no thread-dependent reduction: every result is bitwise the same for any thread count
// (the blocks and the stress chunks are fixed by the list, not by the threads). The pair force acts
// as f on the first particle and -f on the second (Newton's third law holds exactly); the torques
// are R^p f_t and R^q f_t.
#include <cstddef>
#include <vector>

#include "granmod/core/mat2.hpp"
#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/state.hpp"

namespace granmod::dem {

/// Pairs per block of the flat pair loop (8 doubles: one AVX-512 register).
inline constexpr std::size_t kPairLanes = 8;

/// One particle as the pair loop reads it: one cache line per neighbour.
struct alignas(64) PackedParticle {
  double x, y, vx, vy, omega, radius, inv_mass, pad;
};

/// The force loop's two passes come in a portable version and vectorised ones. On CPUs with
/// AVX-512 (avx512_loops_supported) the pair loop loads each block's 16 records as lines and
/// transposes them in registers (equal to the portable loop to rounding), and a frictionless
/// law's gather sums each particle's slots by masked loads and gathers (the same bits as the
/// portable loops). On CPUs with AVX2 and FMA but not AVX-512 (avx2_loops_supported) the pair
/// loop transposes the records 4 at a time and the frictionless gather does the same with
/// 256-bit masked loads and gathers (the same bits again). automatic: the best the CPU has, the
/// AVX-512 gather only where each thread's particles overflow the L2 cache (in cache the
/// portable gather is faster there; the AVX2 one is faster in and out of cache); avx512: both
/// AVX-512 loops wherever the CPU has them (else as automatic); avx2: the AVX2 loops wherever
/// the CPU has them; portable: neither.
enum class Loops { automatic, avx512, avx2, portable };

/// A particle as the pair loop reads it for a law that needs positions only (frictionless and
/// undamped, as in FIRE's relaxations): half a cache line.
struct alignas(32) PackedPosition {
  double x, y, radius, pad;
};

/// Whether the pair loop reads PackedPosition records for this law (else PackedParticle ones).
inline bool reads_positions_only(const ContactLaw& law) {
  return !law.frictional() && law.gamma_n == 0.0;
}

/// Scratch buffers of the force loop (no state: contents are overwritten by every call).
/// pair_force: per pair k of the list, the force on its first particle and (frictional laws)
/// its tangential component, interleaved (fx, fy[, ft]) so that the gather reads one slot per
/// pair; pair_stride is 3 for a frictional law, 2 for a frictionless one.
struct ForceWorkspace {
  std::vector<double> pair_force;
  std::size_t pair_stride = 3;
  double pair_fx(std::size_t k) const { return pair_force[pair_stride * k]; }
  double pair_fy(std::size_t k) const { return pair_force[pair_stride * k + 1]; }
  double pair_ft(std::size_t k) const {
    return pair_stride == 3 ? pair_force[pair_stride * k + 2] : 0.0;
  }
  std::vector<PackedParticle> packed;
  std::vector<PackedPosition> positions;  // for a law that reads positions only
  // Set by a pass that has just written `packed` (or `positions`) from the current particles
  // (the integrator's and FIRE's fused drifts); compute_forces then skips its own packing, and
  // clears both flags.
  bool packed_current = false;
  bool positions_current = false;
  std::vector<double> chunk_sums;  // per chunk of pairs: stress, sum of |f|, count
  // With want_stress, compute_forces also sums |f| over the pairs and counts those with a force
  // (contact_sums_current then holds until the next evaluation; force_residuals reads them).
  bool contact_sums_current = false;
  double contact_force_sum = 0.0;
  std::size_t contacts = 0;
  // Which loops run (see Loops).
  Loops loops = Loops::automatic;
};

/// Whether this CPU has the AVX-512 loops (see Loops).
bool avx512_loops_supported();

/// Whether this CPU has the AVX2 loops (AVX2 and FMA; see Loops).
bool avx2_loops_supported();

/// The vector loops Loops::automatic runs on this CPU: "avx512", "avx2" or "portable" (recorded
/// in every output's provenance: results agree to rounding across them, bit for bit within one).
const char* automatic_loops_name();

/// The position record of particle i.
inline PackedPosition packed_position(const State& s, std::size_t i) {
  return PackedPosition{s.x[i], s.y[i], s.radius[i], 0.0};
}

/// The packed record of particle i (the pair loop's view of it).
inline PackedParticle packed_particle(const State& s, std::size_t i) {
  return PackedParticle{s.x[i],     s.y[i],      s.vx[i],       s.vy[i],
                        s.omega[i], s.radius[i], s.inv_mass[i], 0.0};
}

struct ForceSummary {
  core::Mat2 stress_raw;  // (1/S) sum_c f (x) l, tension positive (filled when requested)
};

/// A half kick (half_kick_one) applied to each particle as soon as its force is summed: velocity
/// Verlet's closing half kick fused into the force loop's last pass.
struct HalfKick {
  bool enabled = false;
  double h = 0.0;   // dt / 2
  double gb = 0.0;  // background damping
};

/// Evaluates all contact forces at the current positions, with spring increments v_t dt_spring
/// (dt_spring: the time since the previous evaluation, 0 for a pure re-evaluation... which still
/// applies the Coulomb limit). Updates state.fx, fy, torque and the springs; sets forces_valid.
/// The list must be current (build_list). With want_stress the Love-Weber stress is summed too;
/// with kick.enabled the velocities get that half kick with the new forces.
ForceSummary compute_forces(State& state, const ContactLaw& law, double dt_spring,
                            ForceWorkspace& ws, bool want_stress, HalfKick kick = {});

/// The second pass of compute_forces: sums the pair forces of ws (its last evaluation) into the
/// particles' forces and torques, row then column of each particle in list order, and applies
/// the half kick if enabled. Sets forces_valid.
void sum_pair_forces(State& state, const ForceWorkspace& ws, HalfKick kick = {});

/// Elastic energy stored in the contacts: sum 1/2 kn (delta - delta_0)^2 + 1/2 kt s^2.
double contact_energy(const State& state, const ContactLaw& law);

/// Love-Weber stress sigma = sym((1/S) sum f (x) l) of the last force evaluation's pair forces
/// (recomputed from the springs and positions without changing them; damping excluded).
core::Mat2 static_stress(const State& state, const ContactLaw& law);

}  // namespace granmod::dem
