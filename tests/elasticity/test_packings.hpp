#pragma once
// Hand-made packings for the elasticity tests: lattices, jittered lattices with overlaps,
// chains, and rigid motions of a packing; the aggregate difference of two per-contact fields.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "granmod/core/random.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::testing {

/// Triangular lattice of equal disks with spacing 1 (branch length = diameter = 1): nx per row,
/// ny rows (even). The radius exceeds 1/2 by `overlap`/2 so that neighbours overlap slightly.
inline packing::Packing triangular_lattice(int nx, int ny, double overlap = 1e-9) {
  packing::Packing pk;
  const double h = std::sqrt(3.0) / 2.0;
  pk.cell = core::Cell::rectangle(nx, ny * h);
  std::int64_t id = 1;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      pk.particles.push_back(id++, 0.5 + 0.5 * overlap, i + 0.5 * (j % 2), j * h);
    }
  }
  return pk;
}

/// Square lattice of equal disks with spacing 1.
inline packing::Packing square_lattice(int n, double overlap = 1e-6) {
  packing::Packing pk;
  pk.cell = core::Cell::rectangle(n, n);
  std::int64_t id = 1;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) pk.particles.push_back(id++, 0.5 + 0.5 * overlap, i, j);
  }
  return pk;
}

/// A periodic chain of n disks along x (each touches its two neighbours), in a tall cell.
inline packing::Packing periodic_chain(int n) {
  packing::Packing pk;
  pk.cell = core::Cell::rectangle(n, 4.0);
  for (int i = 0; i < n; ++i) pk.particles.push_back(i + 1, 0.5 + 1e-4, i, 2.0);
  return pk;
}

/// Triangular lattice with every centre jittered by up to `jitter` (uniform in a square) and
/// radii 0.5 (1 + swell + spread u), u uniform in (-1, 1): a disordered contact network with
/// overlaps.
inline packing::Packing jittered_lattice(int nx, int ny, double jitter, double spread,
                                         std::uint64_t seed, double swell = 0.08) {
  packing::Packing pk = triangular_lattice(nx, ny, 0.0);
  const core::RandomStream rng(seed, core::StreamPurpose::test);
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    pk.particles.x[i] += jitter * (2.0 * rng.uniform(i, 0) - 1.0);
    pk.particles.y[i] += jitter * (2.0 * rng.uniform(i, 1) - 1.0);
    pk.particles.radius[i] = 0.5 * (1.0 + swell + spread * (2.0 * rng.uniform(i, 2) - 1.0));
  }
  return pk;
}

/// The packing rotated by `angle` about the origin and translated by (dx, dy) (cell included).
inline packing::Packing moved(const packing::Packing& in, double angle, double dx, double dy) {
  const double c = std::cos(angle), s = std::sin(angle);
  const core::Mat2 rot{c, -s, s, c};
  packing::Packing out = in;
  out.cell = core::Cell(rot * in.cell.h());
  for (std::size_t i = 0; i < in.particles.size(); ++i) {
    out.particles.set_position(i, rot * in.particles.position(i) + core::Vec2{dx, dy});
  }
  return out;
}

/// |a - b| / |b| in the Euclidean norm over all entries (e.g. over the contacts of a field).
inline double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < b.size() && i < a.size(); ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  return a.size() == b.size() ? std::sqrt(num / den) : std::numeric_limits<double>::infinity();
}

}  // namespace granmod::testing
