// Networks with mechanisms (DESIGN.md section 2): zero modes of the stiffness change no contact
// force, so the moduli exist and are computed; the modes are reported as information. With
// prestress, a negative mode (unstable state) or a load on a zero mode (no static response) is
// an error.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/floppy.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

constexpr SolverKind kSolvers[] = {SolverKind::cholmod, SolverKind::simplicial_ldlt,
                                   SolverKind::dense};

ModuliResult moduli(const packing::Packing& pk, double kt, SolverKind solver = SolverKind::cholmod,
                    bool prestress = false) {
  ModuliOptions o;
  o.kt = kt;
  o.solver = solver;
  o.prestress = prestress;
  return compute_moduli(pk, o);
}

double largest(const Voigt& c) {
  double m = 0.0;
  for (const auto& row : c) {
    for (double v : row) m = std::max(m, std::abs(v));
  }
  return m;
}

// A periodic chain of n disks with kt > 0: n normal constraints fix the x translations, but the
// n tangential constraints leave n - 1 of the 2n - 1 (v_y, w) unknowns free. The chain carries
// E_xx only: C11 = kn l^2 / H (n contacts of length l in an n l by H cell), every other entry 0,
// and the minimum-norm field has no v_y and no w.
TEST(Mechanisms, PeriodicChainHasNMinusOneModesAndAxialStiffness) {
  const packing::Packing pk = testing::periodic_chain(5);
  for (SolverKind s : kSolvers) {
    const ModuliResult r = moduli(pk, 0.5, s);
    EXPECT_EQ(r.mechanisms.modes, 4u);
    EXPECT_EQ(r.mechanisms.negative_modes, 0u);
    EXPECT_EQ(r.mechanisms.particles.size(), 5u);
    EXPECT_NEAR(r.voigt[0][0], 1.0 / 4.0, 1e-12);
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        if (i || j) {
          EXPECT_NEAR(r.voigt[i][j], 0.0, 1e-12) << i << j;
        }
      }
    }
    for (std::size_t p = 0; p < pk.particles.size(); ++p) {
      EXPECT_NEAR(r.isotropic.vy[p], 0.0, 1e-10);
      EXPECT_NEAR(r.isotropic.w[p], 0.0, 1e-10);
    }
    EXPECT_LT(r.solve_residual, 1e-12);
  }
}

// A frictionless square lattice (kn = 1, spacing 1): every row slides along x and every column
// along y, 2L modes less the two fixed translations. C11 = C22 = kn, C12 = 0 and C33 = 0: no
// shear stiffness is a result, not an error. K = G = 1/2, G_avg = 1/4.
TEST(Mechanisms, FrictionlessSquareLatticeHasNoShearStiffness) {
  const ModuliResult r = moduli(testing::square_lattice(4), 0.0);
  EXPECT_EQ(r.mechanisms.modes, 6u);
  EXPECT_EQ(r.mechanisms.particles.size(), 15u);  // all but the pinned one (no unknowns)
  EXPECT_NEAR(r.voigt[0][0], 1.0, 1e-9);
  EXPECT_NEAR(r.voigt[1][1], 1.0, 1e-9);
  EXPECT_NEAR(r.voigt[0][1], 0.0, 1e-12);
  EXPECT_NEAR(r.voigt[2][2], 0.0, 1e-12);
  EXPECT_NEAR(r.K, 0.5, 1e-9);
  EXPECT_NEAR(r.G, 0.5, 1e-9);
  EXPECT_NEAR(r.G_avg, 0.25, 1e-9);
}

// The honeycomb lattice of equal disks, bond length l, against its closed form. With the
// sublattice translation v and the rotations w^A, w^B uniform (the periodic solution of a
// two-site basis), bonds n_k at 120 degrees, d_n = l n.E n + n.v, d_t = l t.E n + t.v -
// R (w^A + w^B), the energy per basis cell is (1/2) sum_k (kn d_n^2 + kt d_t^2). Sum_k t_k.E n_k
// = 0 gives w^A + w^B = 0; minimising over v gives v = -l (kn - kt) / (kn + kt) g with
// g = (D1 cos 3a + D2 sin 3a, D1 sin 3a - D2 cos 3a), D1 = (Exx - Eyy)/2, D2 = Exy, and the energy
// (1/2) l^2 [3 kn P^2 + 6 kn kt / (kn + kt) |g|^2], P = (Exx + Eyy)/2. Over the cell area
// (3 sqrt 3 / 2) l^2 and w = 2 K P^2 + 2 G |g|^2 (2D isotropic):
//   K = kn / (2 sqrt 3),   G = kn kt / (sqrt 3 (kn + kt)),
// independent of l; kt = kn makes the field affine and G = K, kt = 0 leaves G = 0. The gear mode
// (w^A = -w^B) moves every disk.
TEST(Mechanisms, HoneycombLatticeMatchesItsClosedForm) {
  const packing::Packing pk = testing::honeycomb_lattice(4, 3);
  const double s3 = std::sqrt(3.0);
  for (double kt : {0.0, 0.05, 0.5, 1.0, 2.0}) {
    const ModuliResult r = moduli(pk, kt);
    const double K = 1.0 / (2.0 * s3), G = kt / (s3 * (1.0 + kt));
    EXPECT_NEAR(r.K, K, 1e-9 * K) << "kt " << kt;
    EXPECT_NEAR(r.G, G, 1e-9 * K) << "kt " << kt;
    EXPECT_NEAR(r.G_avg, G, 1e-9 * K) << "kt " << kt;  // isotropic
    EXPECT_GE(r.mechanisms.modes, 1u) << "kt " << kt;
    if (kt > 0.0) {
      EXPECT_EQ(r.mechanisms.particles.size(), pk.particles.size()) << "kt " << kt;
    }
    EXPECT_LT(r.residual_force, 1e-10) << "kt " << kt;  // kt = kn: affine, the load is 0
  }
}

// A bridging chain of two-contact disks (one mechanism) across the gap of a rigid strip: it
// carries no load, so the moduli equal those of the strip alone within round-off; the mode
// names the chain's disks only, and the minimum-norm field is the same whatever the solver.
TEST(Mechanisms, BridgingChainChangesNoModulusAndIsNamed) {
  const packing::Packing pk = testing::strip_with_bridging_chain(6);
  const packing::ContactNetwork net = packing::find_contacts(pk);
  for (std::size_t c = 0; c < net.size(); ++c) {  // the chain touches only its neighbours
    const bool chain_p = pk.particles.id[net.p[c]] > 1000,
               chain_q = pk.particles.id[net.q[c]] > 1000;
    if (chain_p && chain_q) {
      EXPECT_EQ(std::abs(pk.particles.id[net.p[c]] - pk.particles.id[net.q[c]]), 1);
    }
  }
  packing::Packing strip = pk;
  strip.particles = {};
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    if (pk.particles.id[i] < 1000) {
      strip.particles.push_back(pk.particles.id[i], pk.particles.radius[i], pk.particles.x[i],
                                pk.particles.y[i]);
    }
  }
  const double kt = 0.5;
  const ModuliResult alone = moduli(strip, kt);
  EXPECT_EQ(alone.mechanisms.modes, 0u);
  ModuliResult first;
  for (SolverKind s : kSolvers) {
    const ModuliResult r = moduli(pk, kt, s);
    EXPECT_EQ(r.network.size(), alone.network.size() + 4);
    EXPECT_EQ(r.mechanisms.modes, 1u);
    ASSERT_EQ(r.mechanisms.particles.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(pk.particles.id[r.mechanisms.particles[k]], 1001 + static_cast<std::int64_t>(k));
    }
    const double scale = largest(alone.voigt);
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        EXPECT_NEAR(r.voigt[i][j], alone.voigt[i][j], 1e-10 * scale) << i << j;
      }
    }
    if (s == SolverKind::cholmod) {
      first = r;
    } else {  // the minimum-norm field is unique
      EXPECT_LT(testing::relative_difference(r.shear.w, first.shear.w), 1e-8);
      EXPECT_LT(testing::relative_difference(r.shear.vx, first.shear.vx), 1e-8);
      EXPECT_LT(testing::relative_difference(r.shear.fluct_t_w, first.shear.fluct_t_w), 1e-8);
    }
  }
}

// The quasi-static DEM route relaxes a network with a mechanism to the same moduli.
TEST(Mechanisms, DemRouteAgreesWithTheExactRoute) {
  const packing::Packing pk = testing::strip_with_bridging_chain(6);
  const ModuliResult exact = moduli(pk, 0.5);
  ASSERT_EQ(exact.mechanisms.modes, 1u);
  DemModuliOptions d;
  d.kt = 0.5;
  d.voigt = true;
  // The linkage's second-order coupling (the bonded law at finite strain) leaves ~1e-9 kn of
  // force that FIRE cannot remove along the mechanism: a looser tolerance (docs/theory.md).
  d.force_tolerance = 1e-6;
  const DemModuliResult dem = dem_moduli(pk, d);
  EXPECT_TRUE(dem.converged);
  EXPECT_NEAR(dem.K, exact.K, 1e-3 * exact.K);
  EXPECT_NEAR(dem.G, exact.G, 1e-3 * exact.G);
  EXPECT_NEAR(dem.voigt[0][0], exact.voigt[0][0], 1e-3 * exact.voigt[0][0]);
  EXPECT_NEAR(dem.voigt[2][2], exact.voigt[2][2], 1e-6 * exact.voigt[0][0]);  // C33 = 0
  // The gear mode of the honeycomb lattice is a rigid rotation of each disk: no nonlinearity.
  const packing::Packing honeycomb = testing::honeycomb_lattice(4, 3);
  const ModuliResult hex = moduli(honeycomb, 0.5);
  d.force_tolerance = 1e-9;
  const DemModuliResult hex_dem = dem_moduli(honeycomb, d);
  EXPECT_TRUE(hex_dem.converged);
  EXPECT_NEAR(hex_dem.K, hex.K, 1e-3 * hex.K);
  EXPECT_NEAR(hex_dem.G, hex.G, 1e-3 * hex.G);
  EXPECT_NEAR(hex_dem.voigt[2][2], hex.voigt[2][2], 1e-3 * hex.voigt[2][2]);
}

// A rigid strip and, in the gap above it, a periodic chain that touches nothing else. The
// translations are pinned in the strip, so the chain alone carries n + 1 zero modes (n - 1 of its
// own plus its two translations), and only its particles are named.
TEST(Mechanisms, LocalModesNameOnlyTheirParticles) {
  const int nx = 6, n = 6;
  const double h = std::sqrt(3.0) / 2.0;
  packing::Packing pk = testing::lattice_strip(nx, 4, 3.0, 2e-6);
  for (int i = 0; i < n; ++i) pk.particles.push_back(100 + i, 0.5 + 1e-6, i, 3 * h + 1.5);
  const ModuliResult r = moduli(pk, 0.4);
  EXPECT_EQ(r.mechanisms.modes, static_cast<std::size_t>(n + 1));
  ASSERT_EQ(r.mechanisms.particles.size(), static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < r.mechanisms.particles.size(); ++k) {
    EXPECT_EQ(pk.particles.id[r.mechanisms.particles[k]], 100 + static_cast<std::int64_t>(k));
  }
  const std::string summary = zero_mode_summary(r.mechanisms, pk.particles.id);
  EXPECT_EQ(summary.rfind("7 zero modes (mechanisms) involving particles 100, 101", 0), 0u)
      << summary;
}

// Prestress of a packing that is not an equilibrium of its overlap springs (a jittered lattice
// with large overlaps): the geometric stiffness makes the tangent indefinite, which is reported
// as an unstable state, never as moduli.
TEST(Mechanisms, UnstablePrestressIsAnError) {
  try {
    moduli(testing::jittered_lattice(14, 14, 0.12, 0.08, 7), 0.5, SolverKind::cholmod, true);
    ADD_FAILURE() << "no unstable state reported";
  } catch (const FloppyNetworkError& e) {
    EXPECT_GT(e.report().negative_modes, 0u);
    EXPECT_NE(std::string(e.what()).find("unstable prestressed state"), std::string::npos);
  }
  // the same network without prestress is rigid
  EXPECT_GT(moduli(testing::jittered_lattice(14, 14, 0.12, 0.08, 7), 0.5).K, 0.0);
}

// A disk held between two rows of a rigid strip by two collinear (vertical) contacts of unequal
// overlap. Under prestress its sideways motion has the stiffness 2 kt + f0_1/l_1 + f0_2/l_2
// (compressive f0 < 0) plus its coupling to the strip: soft at small kt, unstable below a
// critical kt*, a zero mode at kt*. The xy strain pushes it sideways (the tangential loads of the
// two contacts differ), so at kt* that load excites the zero mode: no static response, an error
// naming the disk. Bisection on kt finds kt* to round-off.
TEST(Mechanisms, PrestressedLoadOnAZeroModeIsAnError) {
  const double h = std::sqrt(3.0) / 2.0, r = 0.5 * (1.0 + 1e-6);
  const double rp = 0.5, d1 = rp + r - 2e-3, d2 = rp + r - 1e-3;
  packing::Packing pk = testing::lattice_strip(6, 5, d1 + d2, 1e-6);
  pk.particles.push_back(77, rp, 0.0, 4 * h + d1);
  enum Outcome { unstable, excited, solved };
  const auto outcome = [&](double kt) {
    try {
      moduli(pk, kt, SolverKind::cholmod, true);
      return solved;
    } catch (const FloppyNetworkError& e) {
      const std::string what = e.what();
      if (what.find("unstable prestressed state") != std::string::npos) return unstable;
      EXPECT_NE(what.find("no static response"), std::string::npos) << what;
      EXPECT_NE(what.find("77"), std::string::npos) << what;
      return excited;
    }
  };
  double lo = 1e-6, hi = 1.0;
  ASSERT_EQ(outcome(lo), unstable);
  ASSERT_EQ(outcome(hi), solved);
  bool found = false;
  for (int it = 0; it < 200 && !found; ++it) {
    const double mid = 0.5 * (lo + hi);
    switch (outcome(mid)) {
      case unstable:
        lo = mid;
        break;
      case solved:
        hi = mid;
        break;
      case excited:
        found = true;
        break;
    }
    if (hi - lo < 1e-16) break;
  }
  EXPECT_TRUE(found) << "kt* in [" << lo << ", " << hi << "]";
  EXPECT_GT(lo, 1e-4);  // kt* is about kn (delta_1/l_1 + delta_2/l_2) / 2 = 1.5e-3 or above
}

}  // namespace
}  // namespace granmod::elasticity
