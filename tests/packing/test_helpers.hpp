#pragma once
// Small helpers shared by the packing tests: random packings in random (tilted) cells.
#include <cstdint>

#include "granmod/core/random.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::test_support {

/// n disks at random positions (overlaps allowed) in a random cell with the given tilt range,
/// radii uniform in [rmin, rmax].
inline packing::Packing random_overlapping_packing(std::uint64_t seed, std::size_t n, double rmin,
                                                   double rmax, double max_tilt) {
  const core::RandomStream rng(seed, core::StreamPurpose::test);
  const double lx = 8.0 * rmax + 30.0 * rng.uniform(0, 0) * rmax;
  const double ly = 8.0 * rmax + 30.0 * rng.uniform(0, 1) * rmax;
  const double tilt = (2.0 * rng.uniform(0, 2) - 1.0) * max_tilt * lx;
  packing::Packing p;
  p.cell = core::Cell(core::Mat2{lx, tilt, 0.0, ly});
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 s{rng.uniform(i + 1, 0), rng.uniform(i + 1, 1)};
    // Some centres deliberately outside the box: the search must not need wrapped input.
    const core::Vec2 x = p.cell.to_cartesian(s) + p.cell.shift_vector({int(i % 3) - 1, 0});
    const double r = rmin + (rmax - rmin) * rng.uniform(i + 1, 2);
    p.particles.push_back(static_cast<std::int64_t>(i) + 1, r, x.x, x.y);
  }
  return p;
}

}  // namespace granmod::test_support
