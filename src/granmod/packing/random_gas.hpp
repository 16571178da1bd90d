#pragma once
// A non-overlapping random gas of disks in a periodic cell, the starting point of preparation.
#include <cstddef>
#include <cstdint>

#include "granmod/packing/particles.hpp"
#include "granmod/packing/size_distribution.hpp"

namespace granmod::packing {

struct GasParameters {
  std::size_t particles = 1000;
  RadiusDistribution radii;
  double area_fraction = 0.5;  // of the disks in the cell
  double aspect_ratio = 1.0;   // ly / lx of the rectangular cell
  double density = 1.0;        // area density rho of every disk
  std::uint64_t seed = 1;
  std::size_t max_attempts = 20000;  // placement trials per disk before giving up
};

/// Random sequential placement, largest disks first, with trial positions from the Philox stream
/// (seed, placement). Ids are 1..N in sampling order. Throws InputError when the area fraction is
/// too high for random placement or a parameter is invalid.
Packing random_gas(const GasParameters& params);

}  // namespace granmod::packing
