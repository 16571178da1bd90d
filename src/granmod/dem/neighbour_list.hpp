#pragma once
// Verlet neighbour lists with a skin (Verlet 1967; Allen & Tildesley, sec. 5.3): every pair
// closer than R^i + R^j + skin at the last build, rebuilt when the largest non-affine
// displacement since then could have brought a new pair into contact:
//   2 max_i |x_i - A x_i^0| + ||A - I|| (2 R_max + skin) > skin,   A = h h_0^-1,
// the second term bounding how much the cell's own deformation shortened any listed distance.
// The build uses packing::CellList (exact for tilted cells). Tangential springs are carried
// over to the new list by pair; in 2D the spring is invariant under swapping p and q.
#include <cstdint>
#include <vector>

#include "granmod/dem/state.hpp"

namespace granmod::dem {

/// Rebuilds the list of `state` with the given skin: wraps centres into the centred cell
/// h [-1/2, 1/2)^2, finds the pairs, carries the springs over. Throws InputError if the cell is
/// too narrow for the contact range. A frozen (bonded) list is left untouched.
void build_list(State& state, double skin);

/// Recomputes the derived indices of the list (pair_i, pair_shift, col_start, col_pair).
void index_columns(VerletList& list, std::size_t particles);

/// True when the displacement criterion above asks for a rebuild (always when the list is
/// empty and not frozen).
bool needs_rebuild(const State& state);

/// The displacement criterion split for a fused pass over the particles: `decided` when the
/// answer does not depend on the particles (then it is `rebuild`), else particle i asks for a
/// rebuild when moved(x_i, y_i, i) is true.
struct RebuildCheck {
  bool decided = false, rebuild = false;
  core::Mat2 a;  // h h_0^-1
  double allowed2 = 0.0;
  const double *ref_x = nullptr, *ref_y = nullptr;
  bool moved(double x, double y, std::size_t i) const {
    const double dx = x - (a.xx * ref_x[i] + a.xy * ref_y[i]);
    const double dy = y - (a.yx * ref_x[i] + a.yy * ref_y[i]);
    return dx * dx + dy * dy > allowed2;
  }
};
/// The criterion for the current cell (needs_rebuild is rebuild_check plus the particle loop).
RebuildCheck rebuild_check(const State& state);

/// Hilbert-curve order of the centres (a 2^16 x 2^16 grid over the fractional coordinates):
/// order[k] is the particle that goes to position k.
std::vector<std::uint32_t> hilbert_order(const State& state);

/// Reorders the particles along the Hilbert curve (ids kept) and rebuilds the list, keeping the
/// springs. Does nothing for a frozen list.
void reorder_particles(State& state);

/// Bonded mode: freezes the list to the pairs currently in contact (overlap > 0) and records
/// their rest overlaps; with keep_prestress the rest overlap is 0 and the springs are kept (the
/// bonds carry the prepared forces), otherwise it is the current overlap and the springs are
/// zeroed (prestress ignored, DESIGN.md section 2).
void freeze_bonds(State& state, bool keep_prestress);

}  // namespace granmod::dem
