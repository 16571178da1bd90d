#pragma once
// A perfect triangular lattice of equal disks: the analytic reference where uniform strain is
// exact (every particle is a centre of symmetry of its contacts).
#include <cstddef>

#include "granmod/packing/particles.hpp"

namespace granmod::packing {

/// nx by ny sites (ny even, so that the lattice is periodic), disks of diameter d whose centres
/// are d - overlap apart; a rectangular periodic cell.
Packing triangular_lattice(std::size_t nx, std::size_t ny, double diameter, double overlap);

}  // namespace granmod::packing
