#pragma once
// Disordered contact networks for tests of elasticity and theory, without DEM: a triangular
// lattice with jittered centres, random radii (contacts where disks overlap) and optional
// vacancies, which lowers the coordination.
#include <cstdint>

#include "granmod/core/random.hpp"
#include "granmod/packing/lattice.hpp"

namespace granmod::test_support {

/// nx x ny lattice sites 0.95 apart (so that most neighbours overlap), centre jitter `jitter`,
/// radii 0.5 (1 + spread u), u uniform in [-1, 1], a fraction `vacancy` of sites removed.
inline packing::Packing jittered_lattice(std::uint64_t seed, std::size_t nx, std::size_t ny,
                                         double jitter, double spread, double vacancy) {
  const packing::Packing lattice = packing::triangular_lattice(nx, ny, 1.0, 0.05);
  const core::RandomStream rng(seed, core::StreamPurpose::test);
  packing::Packing p;
  p.cell = lattice.cell;
  for (std::size_t i = 0; i < lattice.particles.size(); ++i) {
    if (rng.uniform(i, 0) < vacancy) continue;
    const double dx = jitter * (2.0 * rng.uniform(i, 1) - 1.0);
    const double dy = jitter * (2.0 * rng.uniform(i, 2) - 1.0);
    const double r = 0.5 * (1.0 + spread * (2.0 * rng.uniform(i, 3) - 1.0));
    p.particles.push_back(lattice.particles.id[i], r, lattice.particles.x[i] + dx,
                          lattice.particles.y[i] + dy);
  }
  return p;
}

}  // namespace granmod::test_support
