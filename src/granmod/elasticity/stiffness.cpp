#include "granmod/elasticity/stiffness.hpp"

#include <algorithm>

#include "granmod/core/error.hpp"

namespace granmod::elasticity {

DofMap make_dof_map(const std::vector<std::uint8_t>& load_bearing, bool rotations) {
  DofMap map;
  map.rotations = rotations;
  map.index.assign(3 * load_bearing.size(), -1);
  std::int64_t next = 0;
  for (std::size_t i = 0; i < load_bearing.size(); ++i) {
    if (!load_bearing[i]) continue;
    const bool pin = map.pinned < 0;
    if (pin) map.pinned = static_cast<std::int64_t>(i);
    for (int k = 0; k < 3; ++k) {
      if ((k < 2 && pin) || (k == 2 && !rotations)) continue;
      map.index[3 * i + static_cast<std::size_t>(k)] = next++;
    }
  }
  if (map.pinned < 0) throw ComputeError("no load-bearing particles: the network carries no load");
  map.size = static_cast<std::size_t>(next);
  return map;
}

std::array<core::Mat2, 3> unit_strains() {
  return {core::Mat2::diag(1.0, 0.0), core::Mat2::diag(0.0, 1.0), core::Mat2{0.0, 0.5, 0.5, 0.0}};
}

ContactGeometry contact_geometry(const packing::ContactNetwork& net,
                                 const packing::Particles& particles, std::size_t c) {
  return {net.normal(c), net.branch(c), particles.radius[net.p[c]], particles.radius[net.q[c]],
          net.length[c]};
}

namespace {

// Block-CSC pattern of the lower triangle: particle P's columns hold P's own dofs (from the
// column's dof down) followed by every dof of each neighbour Q > P, in increasing Q.
struct Pattern {
  std::vector<std::size_t> nbr_start;  // upper neighbours of P: nbr[nbr_start[P]..]
  std::vector<std::uint32_t> nbr;
  std::vector<std::size_t> nbr_offset;  // rows before neighbour k within P's columns
  std::vector<int> ndof;                // unknowns per particle
  std::vector<int> rank;                // 3 per particle: rank of comp among P's unknowns
};

Pattern make_pattern(const packing::ContactNetwork& net, const DofMap& dofs) {
  const std::size_t n = net.num_particles;
  Pattern pat;
  pat.ndof.assign(n, 0);
  pat.rank.assign(3 * n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (dofs.dof(i, k) >= 0) pat.rank[3 * i + static_cast<std::size_t>(k)] = pat.ndof[i]++;
    }
  }
  pat.nbr_start.assign(n + 1, 0);
  for (std::size_t c = 0; c < net.size(); ++c) ++pat.nbr_start[std::min(net.p[c], net.q[c]) + 1];
  for (std::size_t i = 0; i < n; ++i) pat.nbr_start[i + 1] += pat.nbr_start[i];
  pat.nbr.resize(net.size());
  std::vector<std::size_t> fill(pat.nbr_start.begin(), pat.nbr_start.end() - 1);
  for (std::size_t c = 0; c < net.size(); ++c) {
    pat.nbr[fill[std::min(net.p[c], net.q[c])]++] = std::max(net.p[c], net.q[c]);
  }
  // Sort and deduplicate each list (a pair can touch through two images in a small cell).
  std::size_t out = 0;
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    auto b = pat.nbr.begin() + static_cast<std::ptrdiff_t>(pat.nbr_start[i]);
    auto e = pat.nbr.begin() + static_cast<std::ptrdiff_t>(pat.nbr_start[i + 1]);
    std::sort(b, e);
    e = std::unique(b, e);
    start[i] = out;
    for (auto it = b; it != e; ++it) pat.nbr[out++] = *it;
  }
  start[n] = out;
  pat.nbr.resize(out);
  pat.nbr_start = std::move(start);
  pat.nbr_offset.resize(out);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rows = 0;
    for (std::size_t k = pat.nbr_start[i]; k < pat.nbr_start[i + 1]; ++k) {
      pat.nbr_offset[k] = rows;
      rows += static_cast<std::size_t>(pat.ndof[pat.nbr[k]]);
    }
  }
  return pat;
}

}  // namespace

LinearSystem assemble_system(const packing::ContactNetwork& net,
                             const packing::Particles& particles, const BondedLinearLaw& law,
                             const DofMap& dofs, std::span<const double> prestress) {
  const std::size_t n = net.num_particles;
  const Pattern pat = make_pattern(net, dofs);
  const auto ndof = static_cast<Eigen::Index>(dofs.size);

  // The arrays are filled in place in the matrix's own CSC storage, which the CHOLMOD solver
  // views without a copy (solver.cpp).
  LinearSystem sys;
  sys.lower.resize(ndof, ndof);
  int* const colptr = sys.lower.outerIndexPtr();
  // Column pointers: column of P's unknown of rank r holds (ndof_P - r) own rows plus all rows of
  // P's upper neighbours.
  std::fill(colptr, colptr + dofs.size + 1, 0);
  std::vector<std::size_t> nbr_rows(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t last = pat.nbr_start[i + 1];
    for (std::size_t k = pat.nbr_start[i]; k < last; ++k) {
      nbr_rows[i] += static_cast<std::size_t>(pat.ndof[pat.nbr[k]]);
    }
    for (int k = 0; k < 3; ++k) {
      const std::int64_t d = dofs.dof(i, k);
      if (d < 0) continue;
      const int r = pat.rank[3 * i + static_cast<std::size_t>(k)];
      colptr[static_cast<std::size_t>(d) + 1] =
          static_cast<int>(static_cast<std::size_t>(pat.ndof[i] - r) + nbr_rows[i]);
    }
  }
  for (std::size_t d = 0; d < dofs.size; ++d) colptr[d + 1] += colptr[d];
  const auto nnz = static_cast<std::size_t>(colptr[dofs.size]);
  sys.lower.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* const rows = sys.lower.innerIndexPtr();
  double* const values = sys.lower.valuePtr();
  std::fill(values, values + nnz, 0.0);
  // Row indices.
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t d = dofs.dof(i, k);
      if (d < 0) continue;
      std::size_t pos = static_cast<std::size_t>(colptr[static_cast<std::size_t>(d)]);
      for (int kk = k; kk < 3; ++kk) {
        if (dofs.dof(i, kk) >= 0) rows[pos++] = static_cast<int>(dofs.dof(i, kk));
      }
      for (std::size_t m = pat.nbr_start[i]; m < pat.nbr_start[i + 1]; ++m) {
        for (int kk = 0; kk < 3; ++kk) {
          const std::int64_t dq = dofs.dof(pat.nbr[m], kk);
          if (dq >= 0) rows[pos++] = static_cast<int>(dq);
        }
      }
    }
  }

  sys.loads = Eigen::MatrixXd::Zero(ndof, 3);
  const std::array<core::Mat2, 3> strains = unit_strains();
  for (std::size_t c = 0; c < net.size(); ++c) {
    const ContactGeometry g = contact_geometry(net, particles, c);
    const double f0 = prestress.empty() ? 0.0 : prestress[c];
    const Block6 kc = law.block(g, f0);
    const std::array<std::size_t, 2> part{net.p[c], net.q[c]};
    // Offset of the larger particle's rows within the smaller one's columns.
    const std::size_t lo = std::min(part[0], part[1]), hi = std::max(part[0], part[1]);
    const auto b = pat.nbr.begin() + static_cast<std::ptrdiff_t>(pat.nbr_start[lo]);
    const auto e = pat.nbr.begin() + static_cast<std::ptrdiff_t>(pat.nbr_start[lo + 1]);
    const std::size_t slot = static_cast<std::size_t>(std::lower_bound(b, e, hi) - pat.nbr.begin());
    const std::size_t hi_offset = pat.nbr_offset[slot];
    for (int a = 0; a < 6; ++a) {
      const std::size_t pa = part[static_cast<std::size_t>(a / 3)];
      const int ca = a % 3;
      const std::int64_t row = dofs.dof(pa, ca);
      if (row < 0) continue;
      for (int bb = 0; bb < 6; ++bb) {
        const std::size_t pb = part[static_cast<std::size_t>(bb / 3)];
        const int cb = bb % 3;
        const std::int64_t col = dofs.dof(pb, cb);
        if (col < 0 || row < col) continue;
        const int rank_b = pat.rank[3 * pb + static_cast<std::size_t>(cb)];
        std::size_t pos = static_cast<std::size_t>(colptr[static_cast<std::size_t>(col)]);
        if (pa == pb) {
          pos += static_cast<std::size_t>(pat.rank[3 * pa + static_cast<std::size_t>(ca)] - rank_b);
        } else {  // pa == hi, pb == lo
          pos += static_cast<std::size_t>(pat.ndof[pb] - rank_b) + hi_offset +
                 static_cast<std::size_t>(pat.rank[3 * pa + static_cast<std::size_t>(ca)]);
        }
        values[pos] += kc[static_cast<std::size_t>(a)][static_cast<std::size_t>(bb)];
      }
    }
    for (std::size_t s = 0; s < 3; ++s) {
      const Row6 load = law.strain_load(g, strains[s], f0);
      for (int a = 0; a < 6; ++a) {
        const std::int64_t row = dofs.dof(part[static_cast<std::size_t>(a / 3)], a % 3);
        if (row >= 0) {
          sys.loads(row, static_cast<Eigen::Index>(s)) += load[static_cast<std::size_t>(a)];
        }
      }
    }
  }

  return sys;
}

}  // namespace granmod::elasticity
