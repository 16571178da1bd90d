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

/// Honeycomb lattice of equal disks with bond length 1 (radius 0.5 (1 + overlap)): nx by ny
/// rectangular cells of sqrt(3) by 3, four disks each. Bipartite: every disk can counter-rotate
/// against its three neighbours (the gear mode).
inline packing::Packing honeycomb_lattice(int nx, int ny, double overlap = 1e-6) {
  packing::Packing pk;
  const double a = std::sqrt(3.0);
  pk.cell = core::Cell::rectangle(nx * a, ny * 3.0);
  const double site[4][2] = {{0.0, 0.0}, {a / 2, 0.5}, {a / 2, 1.5}, {0.0, 2.0}};
  std::int64_t id = 1;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      for (const auto& s : site) {
        pk.particles.push_back(id++, 0.5 * (1.0 + overlap), i * a + s[0], j * 3.0 + s[1]);
      }
    }
  }
  return pk;
}

/// A strip of `rows` triangular-lattice rows (spacing 1, periodic along x, nx per row) with a
/// gap above it of height `gap`: rigid on its own, and carrying no load across the gap.
inline packing::Packing lattice_strip(int nx, int rows, double gap, double overlap = 1e-6) {
  packing::Packing pk;
  const double h = std::sqrt(3.0) / 2.0;
  pk.cell = core::Cell::rectangle(nx, (rows - 1) * h + gap);
  std::int64_t id = 1;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < nx; ++i) {
      pk.particles.push_back(id++, 0.5 * (1.0 + overlap), i + 0.5 * (j % 2), j * h);
    }
  }
  return pk;
}

/// lattice_strip(nx, 4, ...) with a chain of three two-contact disks (ids 1001-1003) that
/// bridges the gap from a disk of the top row to a disk of the bottom row's image above it. The
/// chain is a linkage of rolling contacts: with kt > 0 it has 9 unknowns and 8 constraints, one
/// mechanism, and it follows any motion of its two ends, so it carries no load. Each chain disk
/// overlaps its two neighbours by `overlap` and touches nothing else.
inline packing::Packing strip_with_bridging_chain(int nx, double overlap = 1e-6) {
  const double h = std::sqrt(3.0) / 2.0, r = 0.5 * (1.0 + overlap);
  const core::Vec2 a{0.5, 3 * h};  // top row, i = 0
  const core::Vec2 c1 = a + core::Vec2{0.0, 1.0};
  const core::Vec2 c2 = c1 + core::Vec2{0.8, 0.6};
  const double r1 = core::norm(c1 - a) + overlap - r;
  const double r2 = core::norm(c2 - c1) + overlap - r1;
  // c3 lies straight below the bottom-row disk b = (2, H); the gap H - 3h closes the chain.
  const double dx = 2.0 - c2.x, dy = std::sqrt(1.0 - dx * dx);
  const core::Vec2 c3{2.0, c2.y + dy};
  const double r3 = core::norm(c3 - c2) + overlap - r2;
  const double top = c3.y + r3 + r - overlap;  // y of b
  packing::Packing pk = lattice_strip(nx, 4, top - 3 * h, overlap);
  pk.particles.push_back(1001, r1, c1.x, c1.y);
  pk.particles.push_back(1002, r2, c2.x, c2.y);
  pk.particles.push_back(1003, r3, c3.x, c3.y);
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
