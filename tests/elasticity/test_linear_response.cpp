// Exact linear response: analytic lattices, energy route, bounds, symmetry, invariance,
// solver agreement, the kt = 0 system and residuals (DESIGN.md section 2).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/packing/contact_network.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

using testing::jittered_lattice;
using testing::triangular_lattice;

ModuliOptions opts(double kt, SolverKind solver = SolverKind::cholmod) {
  ModuliOptions o;
  o.kn = 1.0;
  o.kt = kt;
  o.solver = solver;
  return o;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Uniform-strain moduli from the exact per-contact sums (valid for any fabric):
// K^eps = kn sum l^2 / (4S), G^eps = sum l^2 (kn cos^2 2theta + kt sin^2 2theta) / (4S).
std::pair<double, double> uniform_moduli(const ModuliResult& r, double area) {
  double k = 0.0, g = 0.0;
  for (std::size_t c = 0; c < r.network.size(); ++c) {
    const double l2 = r.network.length[c] * r.network.length[c];
    const double c2 = std::cos(2.0 * r.network.theta[c]), s2 = std::sin(2.0 * r.network.theta[c]);
    k += r.kn * l2;
    g += l2 * (r.kn * c2 * c2 + r.kt * s2 * s2);
  }
  return {k / (4.0 * area), g / (4.0 * area)};
}

TEST(LinearResponse, TriangularLatticeIsAffine) {
  const packing::Packing pk = triangular_lattice(8, 8);
  for (double kt : {0.0, 0.3, 1.0}) {
    const ModuliResult r = compute_moduli(pk, opts(kt));
    EXPECT_EQ(r.mask.rattlers, 0u);
    EXPECT_EQ(r.network.size(), 3 * pk.particles.size());
    // DESIGN.md isotropic formulas with n_S Gamma = 2 Nc / S = 4 sqrt(3) and l = 1.
    const double k_exact = std::sqrt(3.0) / 2.0, g_exact = std::sqrt(3.0) / 4.0 * (1.0 + kt);
    EXPECT_NEAR(r.K, k_exact, 1e-12) << kt;
    EXPECT_NEAR(r.G, g_exact, 1e-12) << kt;
    EXPECT_NEAR(r.G_avg, g_exact, 1e-12) << kt;
    EXPECT_NEAR(r.voigt[0][0], k_exact + g_exact, 1e-12);
    EXPECT_NEAR(r.voigt[0][1], k_exact - g_exact, 1e-12);
    EXPECT_NEAR(r.voigt[2][2], g_exact, 1e-12);
    EXPECT_NEAR(r.voigt[0][2], 0.0, 1e-12);
    EXPECT_LT(r.anisotropy, 1e-12);
    for (const LoadResponse* lr : {&r.isotropic, &r.shear}) {
      EXPECT_LT(max_abs(lr->vx), 1e-12);
      EXPECT_LT(max_abs(lr->vy), 1e-12);
      EXPECT_LT(max_abs(lr->w), 1e-12);
      EXPECT_LT(max_abs(lr->fluct_n), 1e-12);
      EXPECT_LT(max_abs(lr->fluct_t_u), 1e-12);
      EXPECT_LT(max_abs(lr->fluct_t_w), 1e-12);
    }
  }
}

class RandomNetwork : public ::testing::TestWithParam<double> {
 protected:
  static packing::Packing sample() { return jittered_lattice(14, 14, 0.12, 0.08, 7); }
};

TEST_P(RandomNetwork, EnergyRouteEqualsStressRoute) {
  const double kt = GetParam();
  const packing::Packing pk = sample();
  const ModuliResult r = compute_moduli(pk, opts(kt));
  const double area = pk.cell.area();
  auto energy = [&](const LoadResponse& lr) {
    double w = 0.0;
    for (std::size_t c = 0; c < lr.dn.size(); ++c) {
      w += 0.5 * (r.kn * lr.dn[c] * lr.dn[c] + r.kt * lr.dt[c] * lr.dt[c]);
    }
    return w;
  };
  // W = 2 S K e^2 for E = e I and W = 2 S G e^2 for E = e diag(1, -1), with e = 1.
  EXPECT_NEAR(energy(r.isotropic) / (2.0 * area), r.K, 1e-12 * r.K);
  EXPECT_NEAR(energy(r.shear) / (2.0 * area), r.G, 1e-12 * r.G);
}

TEST_P(RandomNetwork, VoigtIsSymmetricAndBelowUniformStrain) {
  const double kt = GetParam();
  const packing::Packing pk = sample();
  const ModuliResult r = compute_moduli(pk, opts(kt));
  EXPECT_LT(r.voigt_asymmetry, 1e-12);
  const auto [k_eps, g_eps] = uniform_moduli(r, pk.cell.area());
  EXPECT_LT(r.K, k_eps * (1.0 - 1e-3));  // strictly relaxed in a disordered network
  EXPECT_LT(r.G, g_eps * (1.0 - 1e-3));
  EXPECT_GT(r.K, 0.0);
  EXPECT_GT(r.G, 0.0);
}

TEST_P(RandomNetwork, ResidualsAtRoundOff) {
  const ModuliResult r = compute_moduli(sample(), opts(GetParam()));
  EXPECT_LT(r.solve_residual, 1e-12);
  EXPECT_LT(r.residual_force, 1e-11);
  EXPECT_LT(r.residual_moment, 1e-11);
  EXPECT_LT(r.isotropic.residual_force, 1e-11);
  EXPECT_LT(r.shear.residual_moment, 1e-11);
}

TEST_P(RandomNetwork, InvariantUnderTranslationAndRotation) {
  const double kt = GetParam();
  const packing::Packing pk = sample();
  const ModuliResult r0 = compute_moduli(pk, opts(kt));
  const ModuliResult rt = compute_moduli(testing::moved(pk, 0.0, 3.7, -1.2), opts(kt));
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(rt.voigt[i][j], r0.voigt[i][j], 1e-12);
  }
  // A quarter turn swaps x and y: C11 <-> C22, C13 -> -C23; K, G, G_avg unchanged.
  const ModuliResult rq =
      compute_moduli(testing::moved(pk, std::numbers::pi / 2, 0.3, 0.1), opts(kt));
  EXPECT_NEAR(rq.voigt[0][0], r0.voigt[1][1], 1e-12);
  EXPECT_NEAR(rq.voigt[1][1], r0.voigt[0][0], 1e-12);
  EXPECT_NEAR(rq.voigt[2][2], r0.voigt[2][2], 1e-12);
  EXPECT_NEAR(rq.voigt[0][2], -r0.voigt[1][2], 1e-12);
  EXPECT_NEAR(rq.G, r0.G, 1e-12);
  // An arbitrary rotation keeps the invariants K and G_avg (and tilts the cell).
  const ModuliResult rr = compute_moduli(testing::moved(pk, 0.37, -2.0, 5.0), opts(kt));
  EXPECT_NEAR(rr.K, r0.K, 1e-12);
  EXPECT_NEAR(rr.G_avg, r0.G_avg, 1e-12);
  EXPECT_NEAR(rr.anisotropy, r0.anisotropy, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, RandomNetwork, ::testing::Values(0.05, 0.5, 1.0));

TEST(LinearResponse, SolversAgree) {
  const packing::Packing pk = jittered_lattice(8, 8, 0.12, 0.08, 3);
  for (double kt : {0.0, 0.2}) {
    const ModuliResult a = compute_moduli(pk, opts(kt, SolverKind::cholmod));
    const ModuliResult b = compute_moduli(pk, opts(kt, SolverKind::simplicial_ldlt));
    const ModuliResult c = compute_moduli(pk, opts(kt, SolverKind::dense));
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        EXPECT_NEAR(a.voigt[i][j], b.voigt[i][j], 1e-12);
        EXPECT_NEAR(a.voigt[i][j], c.voigt[i][j], 1e-12);
      }
    }
    for (std::size_t i = 0; i < pk.particles.size(); ++i) {
      EXPECT_NEAR(a.shear.vx[i], c.shear.vx[i], 1e-11);
      EXPECT_NEAR(a.shear.w[i], c.shear.w[i], 1e-11);
    }
  }
}

TEST(LinearResponse, FrictionlessDropsRotations) {
  const packing::Packing pk = jittered_lattice(12, 12, 0.1, 0.05, 11, 0.12);
  const ModuliResult r0 = compute_moduli(pk, opts(0.0));
  EXPECT_EQ(r0.dofs, 2 * r0.mask.load_bearing_particles - 2);
  EXPECT_EQ(max_abs(r0.shear.w), 0.0);
  EXPECT_EQ(max_abs(r0.shear.fluct_t_w), 0.0);
  EXPECT_LT(r0.residual_force, 1e-11);
  // The kt -> 0 limit of the frictional system is the frictionless one (same network: every
  // load-bearing particle has at least 3 contacts here).
  const ModuliResult r1 = compute_moduli(pk, opts(1e-9));
  ASSERT_EQ(r1.mask.load_bearing_particles, r0.mask.load_bearing_particles);
  EXPECT_NEAR(r1.K, r0.K, 1e-6 * r0.K);
  EXPECT_NEAR(r1.G, r0.G, 1e-6 * r0.G);
}

TEST(LinearResponse, RejectsInvalidOptions) {
  const packing::Packing pk = triangular_lattice(4, 4);
  ModuliOptions o = opts(0.5);
  o.kn = 0.0;
  EXPECT_THROW(compute_moduli(pk, o), InputError);
  o = opts(-1.0);
  EXPECT_THROW(compute_moduli(pk, o), InputError);
}

}  // namespace
}  // namespace granmod::elasticity
