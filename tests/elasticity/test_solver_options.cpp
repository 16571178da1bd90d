// The performance options of the exact route change the work, never the answer: every
// fill-reducing ordering (on the matrix or on the particle graph), supernodal and simplicial
// CHOLMOD, and a reused symbolic analysis give the same moduli and fluctuation field; the
// particle-graph ordering is a permutation that keeps each particle's unknowns together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/elasticity/ordering.hpp"
#include "granmod/packing/contact_network.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

using testing::jittered_lattice;
using testing::relative_difference;

double voigt_difference(const Voigt& a, const Voigt& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      num += (a[i][j] - b[i][j]) * (a[i][j] - b[i][j]);
      den += b[i][j] * b[i][j];
    }
  }
  return std::sqrt(num / den);
}

struct Case {
  Ordering ordering;
  Ordering graph;
  bool supernodal;
};

TEST(SolverOptions, EveryOrderingGivesTheSameResponse) {
  const packing::Packing pk = jittered_lattice(12, 12, 0.12, 0.08, 5);
  for (double kt : {0.0, 0.3}) {
    ModuliOptions base;
    base.kt = kt;
    base.solver = SolverKind::dense;  // the reference: no ordering at all
    const ModuliResult ref = compute_moduli(pk, base);
    const Case cases[] = {{Ordering::given, Ordering::metis, true},
                          {Ordering::given, Ordering::nesdis, true},
                          {Ordering::given, Ordering::amd, true},
                          {Ordering::given, Ordering::metis, false},
                          {Ordering::amd, Ordering::metis, true},
                          {Ordering::metis, Ordering::metis, true},
                          {Ordering::nesdis, Ordering::metis, true},
                          {Ordering::cholmod_default, Ordering::metis, true},
                          {Ordering::natural, Ordering::metis, false}};
    for (const Case& c : cases) {
      ModuliOptions o = base;
      o.solver = SolverKind::cholmod;
      o.solver_settings.ordering = c.ordering;
      o.solver_settings.supernodal = c.supernodal;
      o.particle_graph_ordering = c.graph;
      const ModuliResult r = compute_moduli(pk, o);
      SCOPED_TRACE(std::string(ordering_name(c.ordering)) + "/" + ordering_name(c.graph) +
                   (c.supernodal ? " supernodal" : " simplicial") + " kt " + std::to_string(kt));
      EXPECT_LT(voigt_difference(r.voigt, ref.voigt), 1e-12);
      EXPECT_LT(relative_difference(r.shear.vx, ref.shear.vx), 1e-10);
      EXPECT_LT(relative_difference(r.isotropic.dn, ref.isotropic.dn), 1e-10);
      EXPECT_LT(r.residual_force, 1e-10);
      EXPECT_EQ(r.factor.supernodal, c.supernodal);
      // L holds at least the lower triangle of the matrix.
      EXPECT_GE(r.factor.factor_nonzeros, static_cast<double>(r.nonzeros));
      EXPECT_GT(r.factor.flops, 0.0);
    }
  }
}

TEST(SolverOptions, ParticleGraphOrderingKeepsParticlesTogether) {
  const packing::Packing pk = jittered_lattice(10, 10, 0.12, 0.08, 2);
  const packing::ContactNetwork net = packing::find_contacts(pk);
  std::vector<std::uint8_t> all(pk.particles.size(), 1);
  for (bool rotations : {false, true}) {
    const DofMap dofs = make_dof_map(all, rotations);
    for (Ordering m : {Ordering::metis, Ordering::nesdis, Ordering::amd}) {
      const std::vector<int> perm = particle_graph_ordering(net, dofs, m);
      ASSERT_EQ(perm.size(), dofs.size);
      std::vector<int> sorted = perm;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(sorted[k], static_cast<int>(k));
      // The unknowns of one particle are numbered consecutively by make_dof_map, so a block
      // ordering shows them as runs of consecutive integers starting at the particle's first.
      std::size_t k = 0;
      while (k < perm.size()) {
        const int first = perm[k];
        std::size_t len = 1;
        while (k + len < perm.size() && perm[k + len] == first + static_cast<int>(len) &&
               len < (rotations ? 3u : 2u)) {
          ++len;
        }
        k += len;
      }
      EXPECT_EQ(k, perm.size());
    }
    EXPECT_THROW(particle_graph_ordering(net, dofs, Ordering::natural), ComputeError);
  }
}

TEST(SolverOptions, ReusedAnalysisGivesTheSameResult) {
  const packing::Packing pk = jittered_lattice(12, 12, 0.12, 0.08, 9);
  const packing::ContactNetwork net = packing::find_contacts(pk);
  ModuliWorkspace ws;
  ModuliOptions o;
  o.kt = 0.5;
  compute_moduli(pk, net, o, &ws);
  EXPECT_EQ(ws.reuses, 0u);
  // Another kn and kt (any kt > 0): same pattern, the analysis is reused.
  o.kn = 2.0;
  o.kt = 0.1;
  const ModuliResult reused = compute_moduli(pk, net, o, &ws);
  EXPECT_EQ(ws.reuses, 1u);
  EXPECT_EQ(reused.timings.ordering_s, 0.0);
  const ModuliResult fresh = compute_moduli(pk, net, o);
  EXPECT_LT(voigt_difference(reused.voigt, fresh.voigt), 1e-14);
  EXPECT_LT(relative_difference(reused.shear.w, fresh.shear.w), 1e-12);
  // kt = 0 drops the rotations: a new pattern, a new analysis, still the right answer.
  o.kt = 0.0;
  const ModuliResult frictionless = compute_moduli(pk, net, o, &ws);
  EXPECT_EQ(ws.reuses, 1u);
  EXPECT_LT(voigt_difference(frictionless.voigt, compute_moduli(pk, net, o).voigt), 1e-14);
  // Another ordering option: not reused either.
  o.solver_settings.ordering = Ordering::amd;
  compute_moduli(pk, net, o, &ws);
  EXPECT_EQ(ws.reuses, 1u);
}

TEST(SolverOptions, OrderingNames) {
  for (Ordering o : {Ordering::given, Ordering::amd, Ordering::metis, Ordering::nesdis,
                     Ordering::cholmod_default, Ordering::natural}) {
    EXPECT_EQ(parse_ordering(ordering_name(o)), o);
  }
  EXPECT_THROW(parse_ordering("colamd"), InputError);
}

}  // namespace
}  // namespace granmod::elasticity
