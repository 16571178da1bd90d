// Theories on analytic cases: the triangular lattice (uniform strain exact, every theory equal
// to it, no fluctuation) and hand-made small networks.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/lattice.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/theory/predictions.hpp"

using namespace granmod;

namespace {

struct Lattice {
  packing::Packing packing;
  packing::ContactNetwork net;
};

Lattice lattice() {
  Lattice l{packing::triangular_lattice(10, 8, 1.0, 1e-6), {}};
  l.net = packing::find_contacts(l.packing);
  return l;
}

void expect_zero(const std::vector<double>& v, double tol) {
  for (double x : v) ASSERT_NEAR(x, 0.0, tol);
}

}  // namespace

TEST(TheoryLattice, EveryTheoryEqualsUniformStrain) {
  const Lattice l = lattice();
  for (double kt : {0.0, 0.3, 1.0}) {
    const theory::TheoryInput in{l.packing, l.net, 1.0, kt};
    // Independent of the spacing: n_S Gamma scales as 1 / l^2.
    const double k_exact = std::sqrt(3.0) / 2.0;
    const double g_exact = std::sqrt(3.0) / 4.0 * (1.0 + kt);
    for (const theory::TheoryResult& r :
         {theory::uniform_strain(in), theory::particle_fluctuation(in, 0),
          theory::pair_fluctuation(in, 0), theory::particle_fluctuation(in, 2),
          theory::pair_fluctuation(in, 1)}) {
      SCOPED_TRACE(r.method + " kt=" + std::to_string(kt));
      EXPECT_NEAR(r.K, k_exact, 1e-12);
      EXPECT_NEAR(r.G, g_exact, 1e-12);
      EXPECT_NEAR(r.G_avg, g_exact, 1e-12);  // the lattice is isotropic
      expect_zero(r.isotropic.fluct_n, 1e-12);
      expect_zero(r.shear.fluct_n, 1e-12);
      expect_zero(r.shear.fluct_t_u, 1e-12);
      expect_zero(r.shear.fluct_t_w, 1e-12);
      EXPECT_EQ(r.singular_systems, 0u);
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(r.voigt[i][j], r.voigt[j][i], 1e-12);
      }
    }
  }
}

TEST(TheoryLattice, PaperIsotropicFormulasAgreeWithTheContactSum) {
  const Lattice l = lattice();
  const auto mask = packing::remove_rattlers(l.net);
  const auto stats = packing::geometry_stats(l.packing, l.net, mask);
  for (double kt : {0.05, 0.5}) {
    const auto iso = theory::isotropic_uniform_strain(stats, 1.0, kt);
    const auto sum = theory::uniform_strain({l.packing, l.net, 1.0, kt});
    EXPECT_NEAR(iso.K, sum.K, 1e-12);
    EXPECT_NEAR(iso.G, sum.G, 1e-12);
  }
}

TEST(TheoryHandMade, PairInASpringChainSharesTheStretchEqually) {
  // r - A - B - s along x with branch lengths 1, 2, 1 (disks overlap slightly). Under
  // E = diag(1, 0) the affine ends r and s stretch the chain by L = 4; PF lets A and B move, so
  // the three equal springs carry equal force: d_n = 4/3 in each, i.e. d~_n(AB) = 4/3 - 2.
  packing::Packing p;
  p.cell = core::Cell::rectangle(40.0, 40.0);
  p.particles.push_back(1, 0.5, 0.0, 20.0);
  p.particles.push_back(2, 0.5, 1.0, 20.0);
  p.particles.push_back(3, 1.5, 3.0, 20.0);
  p.particles.push_back(4, 0.5, 4.0, 20.0);
  packing::ContactNetwork net;
  net.num_particles = 4;
  net.push_back(0, 1, {}, {1.0, 0.0}, 0.0);
  net.push_back(1, 2, {}, {2.0, 0.0}, 0.0);
  net.push_back(2, 3, {}, {1.0, 0.0}, 0.0);
  const auto pf = theory::pair_fluctuation({p, net, 1.0, 0.5}, 0);
  // Response to xx = (iso + shear) / 2.
  const double dn_ab = 0.5 * (pf.isotropic.dn[1] + pf.shear.dn[1]);
  EXPECT_NEAR(dn_ab, 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(0.5 * (pf.isotropic.fluct_n[1] + pf.shear.fluct_n[1]), 4.0 / 3.0 - 2.0, 1e-12);
  // Tangential: 3 springs, 4 unknowns (transverse and rotation of A and B): one free mode, left
  // at zero by the pseudo-inverse rule, and counted.
  EXPECT_GT(pf.singular_systems, 0u);
  EXPECT_NEAR(pf.shear.fluct_t_u[1], 0.0, 1e-12);
  // 1PF for A alone: springs 1 (affine end r) and 2 (B affine) in series: the stretch 1 + 2 = 3
  // splits into 1.5 each, so contact r-A seen from A has d_n = 1.5 under xx.
  const auto one = theory::particle_fluctuation({p, net, 1.0, 0.5}, 0);
  // Contact r-A: view from r (an end with one contact: fluctuates alone: d_n(rA) = 0 balance
  // -> r moves with A's affine end... r's only spring is slack: d = 0) and from A (1.5).
  const double dn_ra = 0.5 * (one.isotropic.dn[0] + one.shear.dn[0]);
  EXPECT_NEAR(dn_ra, 0.5 * (0.0 + 1.5), 1e-12);
}
