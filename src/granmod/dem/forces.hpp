#pragma once
// The one force loop (DESIGN.md section 5): iterates the Verlet list, evaluates the contact law
// (contact_law.hpp) per pair, and gathers the per-pair forces into per-particle forces and
// torques. Deterministic for any thread count: each pair's force is written by one thread into
// its own slot, and each particle's sum runs over its pairs in a fixed order (its row, then its
// column), with no atomics and no thread-dependent reduction. The pair force acts as f on the
// first particle and -f on the second (Newton's third law holds exactly); the torques are
// R^p f_t and R^q f_t (contact_law.hpp).
#include <cstddef>
#include <vector>

#include "granmod/core/mat2.hpp"
#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/state.hpp"

namespace granmod::dem {

/// Scratch buffers of the force loop (no state: contents are overwritten by every call).
/// The pair forces (force on the first particle, tangential component) are stored in column
/// order: pair k of the list is at slot list.col_slot[k].
struct ForceWorkspace {
  std::vector<double> pair_fx, pair_fy, pair_ft;
  std::vector<double> row_sxx, row_sxy, row_syx, row_syy;
};

struct ForceSummary {
  core::Mat2 stress_raw;  // (1/S) sum_c f (x) l, tension positive (filled when requested)
};

/// Evaluates all contact forces at the current positions, with spring increments v_t dt_spring
/// (dt_spring: the time since the previous evaluation, 0 for a pure re-evaluation... which still
/// applies the Coulomb limit). Updates state.fx, fy, torque and the springs; sets forces_valid.
/// The list must be current (build_list). With want_stress the Love-Weber stress is summed too.
ForceSummary compute_forces(State& state, const ContactLaw& law, double dt_spring,
                            ForceWorkspace& ws, bool want_stress);

/// Elastic energy stored in the contacts: sum 1/2 kn (delta - delta_0)^2 + 1/2 kt s^2.
double contact_energy(const State& state, const ContactLaw& law);

/// Love-Weber stress sigma = sym((1/S) sum f (x) l) of the last force evaluation's pair forces
/// (recomputed from the springs and positions without changing them; damping excluded).
core::Mat2 static_stress(const State& state, const ContactLaw& law);

}  // namespace granmod::dem
