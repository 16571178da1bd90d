#include "granmod/elasticity/ordering.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <cholmod.h>

#include "granmod/core/error.hpp"

namespace granmod::elasticity {

std::vector<int> particle_graph_ordering(const packing::ContactNetwork& net, const DofMap& dofs,
                                         Ordering method) {
  // Vertices: the particles with at least one unknown, in particle order.
  const std::size_t np = dofs.index.size() / 3;
  std::vector<int> vertex(np, -1);
  std::vector<std::size_t> particle;
  for (std::size_t i = 0; i < np; ++i) {
    if (dofs.dof(i, 0) >= 0 || dofs.dof(i, 1) >= 0 || dofs.dof(i, 2) >= 0) {
      vertex[i] = static_cast<int>(particle.size());
      particle.push_back(i);
    }
  }
  const std::size_t nv = particle.size();
  // Lower-triangle pattern of the graph: column u holds the vertices v > u it touches.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(net.size());
  for (std::size_t c = 0; c < net.size(); ++c) {
    // A particle without unknowns (the pinned one when kt = 0) is not in the matrix.
    const int a = vertex[net.p[c]], b = vertex[net.q[c]];
    if (a >= 0 && b >= 0 && a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<int> colptr(nv + 1, 0), rows(edges.size());
  for (const auto& e : edges) ++colptr[static_cast<std::size_t>(e.first) + 1];
  for (std::size_t u = 0; u < nv; ++u) colptr[u + 1] += colptr[u];
  for (std::size_t k = 0; k < edges.size(); ++k) rows[k] = edges[k].second;

  cholmod_common cm;
  cholmod_start(&cm);
  cm.print = 0;
  cholmod_sparse g{};
  g.nrow = g.ncol = nv;
  g.nzmax = rows.size();
  g.p = colptr.data();
  g.i = rows.data();
  g.stype = -1;
  g.itype = CHOLMOD_INT;
  g.xtype = CHOLMOD_PATTERN;
  g.dtype = CHOLMOD_DOUBLE;
  g.sorted = 1;
  g.packed = 1;
  std::vector<int> vperm(nv);
  int ok = 0;
  switch (method) {
    case Ordering::metis:
      ok = cholmod_metis(&g, nullptr, 0, 1, vperm.data(), &cm);
      break;
    case Ordering::nesdis: {
      std::vector<int> cparent(nv), cmember(nv);
      ok = cholmod_nested_dissection(&g, nullptr, 0, vperm.data(), cparent.data(), cmember.data(),
                                     &cm) >= 0;
      break;
    }
    case Ordering::amd:
      ok = cholmod_amd(&g, nullptr, 0, vperm.data(), &cm);
      break;
    default:
      cholmod_finish(&cm);
      throw ComputeError("particle_graph_ordering: method must be metis, nesdis or amd");
  }
  const int status = cm.status;
  cholmod_finish(&cm);
  if (!ok || status < CHOLMOD_OK) {
    throw ComputeError("particle_graph_ordering: CHOLMOD ordering failed (status " +
                       std::to_string(status) + ")");
  }
  std::vector<int> perm;
  perm.reserve(dofs.size);
  for (int v : vperm) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t d = dofs.dof(particle[static_cast<std::size_t>(v)], k);
      if (d >= 0) perm.push_back(static_cast<int>(d));
    }
  }
  return perm;
}

}  // namespace granmod::elasticity
