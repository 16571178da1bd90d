// The quasi-static DEM route (bonded contacts, affine strain, FIRE relaxation) against the exact
// linear response: two independent methods for the same moduli.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace granmod::elasticity
