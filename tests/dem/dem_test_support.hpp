#pragma once
// Helpers shared by the DEM tests: tiny hand-made states and small random packings.
#include <cstdint>

#include "granmod/core/random.hpp"
#include "granmod/dem/state.hpp"
#include "granmod/packing/random_gas.hpp"

namespace granmod::dem::test {

/// Two disks in a big square cell, centres (x1, 0) and (x2, 0).
inline State two_disks(double r1, double r2, double x1, double x2, double box = 50.0) {
  packing::Packing p;
  p.cell = core::Cell::rectangle(box, box);
  p.particles.push_back(1, r1, x1, 0.0);
  p.particles.push_back(2, r2, x2, 0.0);
  return state_from_packing(p);
}

/// A random gas of n log-normal disks at the given area fraction.
inline State gas(std::size_t n, double phi, std::uint64_t seed) {
  packing::GasParameters g;
  g.particles = n;
  g.area_fraction = phi;
  g.seed = seed;
  return state_from_packing(packing::random_gas(g));
}

/// Random velocities of amplitude v and angular velocities of amplitude w.
inline void randomise_velocities(State& s, double v, double w, std::uint64_t seed) {
  const core::RandomStream rng(seed, core::StreamPurpose::velocities);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = v * (2.0 * rng.uniform(i, 0) - 1.0);
    s.vy[i] = v * (2.0 * rng.uniform(i, 1) - 1.0);
    s.omega[i] = w * (2.0 * rng.uniform(i, 2) - 1.0);
  }
}

}  // namespace granmod::dem::test
