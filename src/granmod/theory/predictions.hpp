#pragma once
// The homogenisation predictions of the paper (Section 3) and their extension to larger
// subassemblies (DESIGN.md section 2):
// - uniform strain: v = 0, w = 0 at every particle;
// - particle fluctuation (1PF, Kruyt & Rothenburg 2004) and its shell(m) extension: for each
//   particle A the particles within m contact shells of A fluctuate, the rest follow the average
//   strain; every contact is seen from both of its particles, each view with weight 1/2, which
//   makes 1PF an upper bound of the exact moduli (reference/paper-claims.md);
// - pair fluctuation (PF, Agnolin, Jenkins & La Ragione) and its pair_shell(m) extension: for
//   each contact AB the particles within m shells of A or B fluctuate, and the force of AB in
//   that solution is AB's contribution to the stress.
// Every function takes the load-bearing network (rattlers removed by the rule of DESIGN.md) and
// bonded linear springs kn, kt. With kt = 0 the rotations are left out (two unknowns per
// particle), as in the exact response.
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/theory/theory_result.hpp"

namespace granmod::theory {

struct TheoryInput {
  const packing::Packing& packing;
  const packing::ContactNetwork& network;  // load-bearing contacts only
  double kn = 1.0;
  double kt = 0.0;
};

TheoryResult uniform_strain(const TheoryInput& input);

/// 1PF for shells = 0, shell_M otherwise.
TheoryResult particle_fluctuation(const TheoryInput& input, int shells = 0);

/// PF for shells = 0, pair_shell_M otherwise.
TheoryResult pair_fluctuation(const TheoryInput& input, int shells = 0);

/// The load-bearing network on which the theories work: rattlers removed repeatedly with the
/// rule of DESIGN.md (fewer than 2 contacts when kt > 0, fewer than 3 when kt = 0), as the exact
/// response does.
packing::ContactNetwork load_bearing_network(const packing::ContactNetwork& contacts, double kt);

/// The paper's isotropic formulas from the geometry statistics of the load-bearing network.
IsotropicUniformStrain isotropic_uniform_strain(const packing::GeometryStats& stats, double kn,
                                                double kt);

}  // namespace granmod::theory
