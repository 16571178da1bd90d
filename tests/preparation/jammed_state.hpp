#pragma once
// Test fixtures of the preparation layer: a small jammed frictionless state relaxed by plain
// FIRE, and the positions of a packing by particle id.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "granmod/dem/fire.hpp"
#include "granmod/packing/random_gas.hpp"

namespace granmod::preparation::fixtures {

/// A gas of `particles` disks compressed affinely to `area_fraction` and relaxed by FIRE to
/// `tolerance` (frictionless, kn = 1).
inline dem::State jammed_state(double tolerance, std::uint64_t seed, std::size_t particles = 400,
                               double area_fraction = 0.87) {
  packing::GasParameters g;
  g.particles = particles;
  g.area_fraction = 0.5;
  g.seed = seed;
  packing::Packing pk = packing::random_gas(g);
  const double f = std::sqrt(0.5 / area_fraction);
  pk.cell = pk.cell.deformed(core::Mat2::diag(f - 1.0, f - 1.0));
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    pk.particles.x[i] *= f;
    pk.particles.y[i] *= f;
  }
  dem::State s = dem::state_from_packing(pk);
  dem::DemParameters params;
  params.law.kn = 1.0;
  dem::FireParameters fire;
  fire.force_tolerance = tolerance;
  fire.max_steps = 2'000'000;
  dem::ForceWorkspace ws;
  const dem::FireResult r = dem::fire_minimise(s, params, fire, ws);
  EXPECT_TRUE(r.converged) << r.reason;
  return s;
}

inline std::map<std::int64_t, core::Vec2> positions_by_id(const packing::Packing& pk) {
  std::map<std::int64_t, core::Vec2> m;
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    m[pk.particles.id[i]] = {pk.particles.x[i], pk.particles.y[i]};
  }
  return m;
}

}  // namespace granmod::preparation::fixtures
