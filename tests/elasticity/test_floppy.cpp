// Floppy networks are reported with their number of zero modes and the particles they move,
// never turned into a wrong modulus.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/elasticity/floppy.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

FloppyReport expect_floppy(const packing::Packing& pk, double kt, SolverKind solver) {
  ModuliOptions o;
  o.kt = kt;
  o.solver = solver;
  try {
    compute_moduli(pk, o);
  } catch (const FloppyNetworkError& e) {
    EXPECT_NE(std::string(e.what()).find("floppy network"), std::string::npos) << e.what();
    return e.report();
  }
  ADD_FAILURE() << "no floppy network reported";
  return {};
}

// A periodic chain of n disks with kt > 0: n normal constraints fix the x translations, but
// the n tangential constraints leave n - 1 of the 2n - 1 (v_y, w) unknowns free.
TEST(Floppy, PeriodicChainHasNMinusOneModes) {
  for (SolverKind s : {SolverKind::cholmod, SolverKind::simplicial_ldlt, SolverKind::dense}) {
    const FloppyReport rep = expect_floppy(testing::periodic_chain(5), 0.5, s);
    EXPECT_EQ(rep.modes, 4u);
    EXPECT_EQ(rep.negative_modes, 0u);
    EXPECT_EQ(rep.particles.size(), 5u);
  }
}

// A frictionless square lattice: every row slides along x and every column along y, 2L modes
// less the two fixed translations. Every particle but the pinned reference (which has no
// unknowns when kt = 0) moves in some mode.
TEST(Floppy, FrictionlessSquareLatticeHasRowAndColumnModes) {
  const FloppyReport rep = expect_floppy(testing::square_lattice(4), 0.0, SolverKind::cholmod);
  EXPECT_EQ(rep.modes, 6u);
  EXPECT_EQ(rep.particles.size(), 15u);
}

// A rigid frictional strip (4 lattice rows, periodic along x) and, in the gap above it, a
// periodic chain of n disks that touches nothing else. The translations are pinned in the
// strip, so the chain alone carries n + 1 zero modes (n - 1 of its own plus its two
// translations), and only its particles are named.
TEST(Floppy, LocalModesNameOnlyTheirParticles) {
  const int nx = 6, n = 6;
  const double h = std::sqrt(3.0) / 2.0;
  packing::Packing pk;
  pk.cell = core::Cell::rectangle(nx, 3 * h + 3.0);
  std::int64_t id = 1;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < nx; ++i) pk.particles.push_back(id++, 0.5 + 1e-6, i + 0.5 * (j % 2), j * h);
  }
  for (int i = 0; i < n; ++i) pk.particles.push_back(100 + i, 0.5 + 1e-6, i, 3 * h + 1.5);
  const FloppyReport rep = expect_floppy(pk, 0.4, SolverKind::cholmod);
  EXPECT_EQ(rep.modes, static_cast<std::size_t>(n + 1));
  ASSERT_EQ(rep.particles.size(), static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < rep.particles.size(); ++k) {
    EXPECT_EQ(pk.particles.id[rep.particles[k]], 100 + static_cast<std::int64_t>(k));
  }
}

// Prestress of a packing that is not an equilibrium of its overlap springs (a jittered lattice
// with large overlaps): the geometric stiffness makes the tangent indefinite, which is reported
// as an unstable state, never as moduli.
TEST(Floppy, UnstablePrestressIsReported) {
  ModuliOptions o;
  o.kt = 0.5;
  o.prestress = true;
  try {
    compute_moduli(testing::jittered_lattice(14, 14, 0.12, 0.08, 7), o);
    ADD_FAILURE() << "no unstable state reported";
  } catch (const FloppyNetworkError& e) {
    EXPECT_GT(e.report().negative_modes, 0u);
    EXPECT_NE(std::string(e.what()).find("unstable prestressed state"), std::string::npos);
  }
  o.prestress = false;  // the same network without prestress is rigid
  EXPECT_GT(compute_moduli(testing::jittered_lattice(14, 14, 0.12, 0.08, 7), o).K, 0.0);
}

}  // namespace
}  // namespace granmod::elasticity
