#pragma once
// Fill-reducing elimination order of the stiffness matrix computed on the particle graph
// (one vertex per particle with unknowns, one edge per contact) and expanded to the unknowns,
// each particle's two or three unknowns eliminated together. The particle graph has 1/3 of the
// vertices and about 1/10 of the edges of the matrix graph, so METIS/NESDIS on it cost a
// fraction of the same ordering on the matrix; the result is passed to the solver as
// Ordering::given (solver.hpp). Measurements that chose the default: docs/theory.md,
// "Performance".
#include <vector>

#include "granmod/elasticity/solver.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/contact_network.hpp"

namespace granmod::elasticity {

/// perm[k] = the unknown eliminated k-th. `method` is Ordering::metis, nesdis or amd (CHOLMOD's
/// cholmod_metis, cholmod_nested_dissection, cholmod_amd on the particle graph); particles
/// without unknowns are left out. Throws ComputeError if CHOLMOD fails.
std::vector<int> particle_graph_ordering(const packing::ContactNetwork& net, const DofMap& dofs,
                                         Ordering method);

}  // namespace granmod::elasticity
