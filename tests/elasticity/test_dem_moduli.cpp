// The quasi-static DEM route (bonded contacts, affine strain, FIRE relaxation) against the exact
// linear response: two independent methods for the same moduli.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

class DemRoute : public ::testing::TestWithParam<double> {};

TEST_P(DemRoute, AgreesWithExactResponse) {
  const double kt = GetParam();
  const packing::Packing pk = testing::jittered_lattice(10, 10, 0.12, 0.08, 13);
  ModuliOptions o;
  o.kt = kt;
  const ModuliResult exact = compute_moduli(pk, o);
  DemModuliOptions d;
  d.kt = kt;
  d.voigt = true;
  const DemModuliResult dem = dem_moduli(pk, d);
  EXPECT_TRUE(dem.converged);
  // eps0 = 1e-4: the geometric nonlinearity is O(eps0); the FIRE residual is 1e-9.
  EXPECT_NEAR(dem.K, exact.K, 1e-3 * exact.K);
  EXPECT_NEAR(dem.G, exact.G, 1e-3 * exact.G);
  EXPECT_NEAR(dem.voigt[2][2], exact.voigt[2][2], 1e-3 * exact.voigt[2][2]);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, DemRoute, ::testing::Values(0.05, 1.0));

// The paper's relaxation, damped velocity-Verlet dynamics, reaches the moduli of the exact route;
// an overdamped drag reaches the same state by creeping, in more steps.
TEST(DemRoute, DampedDynamicsAgreesWithExactResponse) {
  const packing::Packing pk = testing::jittered_lattice(10, 10, 0.12, 0.08, 13);
  ModuliOptions o;
  o.kt = 0.3;
  const ModuliResult exact = compute_moduli(pk, o);
  DemModuliOptions d;
  d.kt = 0.3;
  d.relaxation = Relaxation::damped;
  d.force_tolerance = 1e-8;
  d.damping = 0.1;
  const DemModuliResult damped = dem_moduli(pk, d);
  EXPECT_TRUE(damped.converged);
  EXPECT_LE(damped.residual, 1e-8);
  EXPECT_NEAR(damped.K, exact.K, 1e-3 * exact.K);
  EXPECT_NEAR(damped.G, exact.G, 1e-3 * exact.G);
  d.damping = 10.0;  // overdamped: the same state, reached by creeping
  const DemModuliResult creeping = dem_moduli(pk, d);
  EXPECT_NEAR(creeping.K, damped.K, 1e-6 * exact.K);
  EXPECT_GT(creeping.steps, damped.steps);
  d.damping = -1.0;
  EXPECT_THROW(dem_moduli(pk, d), granmod::InputError);
}

// Bad requests are refused up front, and a network that carries no load has no moduli, as in
// the exact route (which also refuses it).
TEST(DemRoute, RefusesBadOptionsAndAnUnloadedNetwork) {
  const packing::Packing pk = testing::jittered_lattice(6, 6, 0.12, 0.08, 13);
  DemModuliOptions d;
  d.kt = 0.5;
  d.force_tolerance = -1.0;
  EXPECT_THROW(dem_moduli(pk, d), granmod::InputError);
  d.force_tolerance = std::nan("");
  EXPECT_THROW(dem_moduli(pk, d), granmod::InputError);
  d.force_tolerance = 1e-6;
  d.max_steps = 0;
  EXPECT_THROW(dem_moduli(pk, d), granmod::InputError);
  d.max_steps = 1000;
  packing::Packing gas = pk;
  for (double& r : gas.particles.radius) r *= 0.5;  // no disk touches another
  try {
    dem_moduli(gas, d);
    ADD_FAILURE() << "no error";
  } catch (const granmod::ComputeError& e) {
    EXPECT_STREQ(e.what(), "no load-bearing particles: the network carries no load");
  }
  ModuliOptions o;
  o.kt = 0.5;
  EXPECT_THROW(compute_moduli(gas, o), granmod::ComputeError);
}

// The progress callback sees every relaxation in order (the xy path last with `voigt`), each
// ending at its tolerance, with the steps of the result; and it leaves the results as they are.
TEST(DemRoute, ProgressFollowsEveryRelaxationAndChangesNothing) {
  const packing::Packing pk = testing::jittered_lattice(10, 10, 0.12, 0.08, 13);
  for (const Relaxation relaxation : {Relaxation::fire, Relaxation::damped}) {
    DemModuliOptions d;
    d.kt = 0.3;
    d.voigt = true;
    d.relaxation = relaxation;
    d.force_tolerance = 1e-6;
    const DemModuliResult quiet = dem_moduli(pk, d);
    struct Seen {
      std::string path;
      int index = 0, paths = 0;
      std::int64_t steps = 0;
      double residual = 0.0;
    };
    std::vector<Seen> last;  // the last report of each relaxation
    d.progress = [&](const DemModuliProgress& p) {
      EXPECT_EQ(p.tolerance, 1e-6);
      if (last.empty() || last.back().index != p.path_index) {
        last.push_back({p.path, p.path_index, p.paths, p.steps, p.residual});
      }
      EXPECT_GE(p.steps, last.back().steps);  // steps only grow within a relaxation
      last.back().steps = p.steps;
      last.back().residual = p.residual;
    };
    const DemModuliResult seen = dem_moduli(pk, d);
    EXPECT_EQ(seen.K, quiet.K);
    EXPECT_EQ(seen.G, quiet.G);
    EXPECT_EQ(seen.steps, quiet.steps);
    ASSERT_EQ(last.size(), 3U);
    const char* names[] = {"isotropic", "shear", "xy"};
    std::int64_t steps = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(last[k].path, names[k]);
      EXPECT_EQ(last[k].index, static_cast<int>(k) + 1);
      EXPECT_EQ(last[k].paths, 3);
      EXPECT_LE(last[k].residual, 1e-6);
      EXPECT_GT(last[k].steps, 0);
      steps += last[k].steps;
    }
    // FIRE stops at a check (every 10 steps): its last report is its step count.
    EXPECT_EQ(steps, seen.steps);
  }
}

// A stop request ends either relaxation at its next check with ComputeError "stopped".
TEST(DemRoute, AStopRequestEndsTheMeasurement) {
  const packing::Packing pk = testing::jittered_lattice(10, 10, 0.12, 0.08, 13);
  for (const Relaxation relaxation : {Relaxation::fire, Relaxation::damped}) {
    DemModuliOptions d;
    d.kt = 0.3;
    d.relaxation = relaxation;
    int polls = 0;
    d.stop = [&] { return ++polls == 3; };
    try {
      dem_moduli(pk, d);
      ADD_FAILURE() << "not stopped";
    } catch (const granmod::ComputeError& e) {
      EXPECT_STREQ(e.what(), "dem moduli: stopped");
    }
    EXPECT_EQ(polls, 3);
  }
}

class DemField : public ::testing::TestWithParam<double> {};

// The relaxed DEM field gives the exact route's per-contact relative displacements and their
// fluctuation parts, contact by contact (same load-bearing network, same order), to O(eps0).
// With prestress: test_prestress.cpp (needs a stable equilibrium of the overlap springs).
TEST_P(DemField, PerContactFieldMatchesExactResponse) {
  using testing::relative_difference;
  const double kt = GetParam();
  const packing::Packing pk = testing::jittered_lattice(10, 10, 0.12, 0.08, 13);
  ModuliOptions o;
  o.kt = kt;
  const ModuliResult exact = compute_moduli(pk, o);
  DemModuliOptions d;
  d.kt = kt;
  // The DEM field's error is O(eps0) (geometric nonlinearity): 1.1e-3 in d_n at kt = 0 and
  // eps0 = 1e-4, 1.1e-4 at 1e-5, the FIRE residual (1e-9) far below.
  d.eps0 = 1e-5;
  const DemModuliResult dem = dem_moduli(pk, d);
  ASSERT_EQ(dem.network.size(), exact.network.size());
  ASSERT_EQ(dem.mask.load_bearing, exact.mask.load_bearing);
  ASSERT_EQ(dem.prestress_force, exact.prestress_force);
  for (std::size_t c = 0; c < exact.network.size(); ++c) {
    ASSERT_EQ(dem.network.p[c], exact.network.p[c]);
    ASSERT_EQ(dem.network.q[c], exact.network.q[c]);
  }
  const std::pair<const LoadResponse*, const LoadResponse*> loads[] = {
      {&dem.isotropic, &exact.isotropic}, {&dem.shear, &exact.shear}};
  for (const auto& [a, b] : loads) {
    EXPECT_LT(relative_difference(a->dn, b->dn), 1e-3);
    EXPECT_LT(relative_difference(a->dt, b->dt), 1e-3);
    EXPECT_LT(relative_difference(a->fluct_n, b->fluct_n), 1e-3);
    EXPECT_LT(relative_difference(a->fluct_t_u, b->fluct_t_u), 1e-3);
    if (kt > 0.0) {
      EXPECT_LT(relative_difference(a->fluct_t_w, b->fluct_t_w), 1e-3);
    }
    EXPECT_LT(relative_difference(a->fx, b->fx), 1e-3);
    EXPECT_LT(relative_difference(a->vx, b->vx), 1e-3);
    // The fluctuation is not negligible, so the comparison can fail.
    double fl = 0.0, tot = 0.0;
    for (std::size_t c = 0; c < b->fluct_n.size(); ++c) {
      fl += b->fluct_n[c] * b->fluct_n[c];
      tot += b->dn[c] * b->dn[c];
    }
    EXPECT_GT(fl, 1e-4 * tot);
  }
  // The stress increment recorded with the field is the DEM route's own.
  EXPECT_DOUBLE_EQ(dem.isotropic.stress.sigma.xx, dem.stress_isotropic.xx);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, DemField, ::testing::Values(0.0, 0.05, 1.0));

}  // namespace
}  // namespace granmod::elasticity
