// Fluctuation coefficients: recovery from synthetic fields with known coefficients, and the
// identities K = (1 + beta_n) K^eps and the alpha form of G on exact solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/core/random.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "test_packings.hpp"

namespace granmod::analysis {
namespace {

struct Synthetic {
  std::vector<double> theta, length, iso_n, sh_n, sh_tu, sh_tw, zero;
  ContactFluctuations iso() const { return {theta, length, iso_n, zero, zero}; }
  ContactFluctuations shear() const { return {theta, length, sh_n, sh_tu, sh_tw}; }
};

// d~ = coefficient x affine part, with eps0 and the given contact geometry.
Synthetic synthetic(const std::vector<double>& theta, const std::vector<double>& length,
                    double eps0, const Coefficients& k) {
  Synthetic s;
  s.theta = theta;
  s.length = length;
  const std::size_t n = theta.size();
  s.zero.assign(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    const double an = eps0 * length[c] * std::cos(2.0 * theta[c]);
    const double at = -eps0 * length[c] * std::sin(2.0 * theta[c]);
    s.iso_n.push_back(k.beta_n * eps0 * length[c]);
    s.sh_n.push_back(k.alpha_n * an);
    s.sh_tu.push_back(k.alpha_t_u * at);
    s.sh_tw.push_back(k.alpha_t_omega * at);
  }
  return s;
}

const Coefficients kKnown{-0.21, -0.37, -0.52, 0.08, -0.60};

TEST(FluctuationCoefficients, PerContactSlopesRecoverASyntheticField) {
  const core::RandomStream rng(9, core::StreamPurpose::test);
  std::vector<double> theta, length;
  for (std::size_t c = 0; c < 500; ++c) {
    theta.push_back(std::numbers::pi * rng.uniform(c, 0));
    length.push_back(0.8 + 0.4 * rng.uniform(c, 1));
  }
  const Synthetic s = synthetic(theta, length, 1e-4, kKnown);
  const FluctuationCoefficients f = fluctuation_coefficients(s.iso(), s.shear(), 1e-4);
  EXPECT_NEAR(f.slope.beta_n, kKnown.beta_n, 1e-13);
  EXPECT_NEAR(f.slope.alpha_n, kKnown.alpha_n, 1e-13);
  EXPECT_NEAR(f.slope.alpha_t_u, kKnown.alpha_t_u, 1e-13);
  EXPECT_NEAR(f.slope.alpha_t_omega, kKnown.alpha_t_omega, 1e-13);
  EXPECT_NEAR(f.slope.alpha_t, kKnown.alpha_t_u + kKnown.alpha_t_omega, 1e-13);
  // Opposite sign convention (load -eps0, fluctuations flipped): the same ratios.
  Synthetic m = s;
  for (auto* v : {&m.iso_n, &m.sh_n, &m.sh_tu, &m.sh_tw}) {
    for (double& x : *v) x = -x;
  }
  const FluctuationCoefficients g = fluctuation_coefficients(m.iso(), m.shear(), -1e-4);
  EXPECT_NEAR(g.slope.alpha_n, f.slope.alpha_n, 1e-14);
  EXPECT_NEAR(g.group.beta_n, f.group.beta_n, 1e-14);
}

TEST(FluctuationCoefficients, GroupFitRecoversAFieldAtTheBinCentres) {
  // Contacts exactly at the bin centres with one length: the bin averages are the affine
  // profiles times the coefficients, so the paper's fit is exact.
  const std::size_t bins = 18;
  std::vector<double> theta, length;
  for (std::size_t b = 0; b < bins; ++b) {
    for (int k = 0; k < 3; ++k) {
      theta.push_back((static_cast<double>(b) + 0.5) * std::numbers::pi /
                      static_cast<double>(bins));
      length.push_back(1.05);
    }
  }
  const Synthetic s = synthetic(theta, length, 2e-3, kKnown);
  const FluctuationCoefficients f = fluctuation_coefficients(s.iso(), s.shear(), 2e-3, bins);
  EXPECT_NEAR(f.group.beta_n, kKnown.beta_n, 1e-13);
  EXPECT_NEAR(f.group.alpha_n, kKnown.alpha_n, 1e-13);
  EXPECT_NEAR(f.group.alpha_t, kKnown.alpha_t_u + kKnown.alpha_t_omega, 1e-13);
  EXPECT_NEAR(f.group.alpha_t_u, kKnown.alpha_t_u, 1e-13);
  EXPECT_NEAR(f.group.alpha_t_omega, kKnown.alpha_t_omega, 1e-13);
}

TEST(FluctuationCoefficients, WeightsCountEachViewHalf) {
  // Two views of each contact with weight 1/2 and the same data give the unweighted result.
  const std::vector<double> theta{0.1, 0.7, 1.3, 2.2}, length{1.0, 1.1, 0.9, 1.2};
  const Synthetic s = synthetic(theta, length, 1.0, kKnown);
  Synthetic d;
  for (std::size_t c = 0; c < theta.size(); ++c) {
    for (int v = 0; v < 2; ++v) {
      d.theta.push_back(theta[c]);
      d.length.push_back(length[c]);
      d.iso_n.push_back(s.iso_n[c] * (v ? 1.3 : 0.7));  // views differ, mean as before
      d.sh_n.push_back(s.sh_n[c]);
      d.sh_tu.push_back(s.sh_tu[c]);
      d.sh_tw.push_back(s.sh_tw[c]);
      d.zero.push_back(0.0);
    }
  }
  const std::vector<double> half(d.theta.size(), 0.5);
  ContactFluctuations iso = d.iso(), sh = d.shear();
  iso.weight = half;
  sh.weight = half;
  const FluctuationCoefficients f = fluctuation_coefficients(iso, sh, 1.0);
  EXPECT_NEAR(f.slope.beta_n, kKnown.beta_n, 1e-14);
  EXPECT_NEAR(f.slope.alpha_n, kKnown.alpha_n, 1e-14);
  const IdentityCheck a = check_identities(f.slope, iso, 10.0, 1.0, 0.5, 1.0, 1.0);
  const IdentityCheck b = check_identities(f.slope, s.iso(), 10.0, 1.0, 0.5, 1.0, 1.0);
  EXPECT_NEAR(a.K_uniform, b.K_uniform, 1e-15);
  EXPECT_NEAR(a.G_from_alpha, b.G_from_alpha, 1e-15);
}

// On exact solutions: the per-contact identities hold to round-off and the paper's signs.
class ExactSolution : public ::testing::TestWithParam<double> {};

TEST_P(ExactSolution, IdentitiesAndSigns) {
  const double kt = GetParam();
  const packing::Packing pk = testing::jittered_lattice(14, 14, 0.12, 0.08, 21);
  elasticity::ModuliOptions o;
  o.kt = kt;
  const elasticity::ModuliResult r = elasticity::compute_moduli(pk, o);
  const ContactFluctuations iso{r.network.theta, r.network.length, r.isotropic.fluct_n,
                                r.isotropic.fluct_t_u, r.isotropic.fluct_t_w};
  const ContactFluctuations sh{r.network.theta, r.network.length, r.shear.fluct_n,
                               r.shear.fluct_t_u, r.shear.fluct_t_w};
  const FluctuationCoefficients f = fluctuation_coefficients(iso, sh, 1.0);
  const IdentityCheck id = check_identities(f.slope, iso, pk.cell.area(), r.kn, r.kt, r.K, r.G);
  EXPECT_LT(id.residual_K, 1e-12);
  EXPECT_LT(id.residual_G_anisotropic, 1e-12);
  EXPECT_LT(id.residual_G, 0.05);  // the isotropic form: exact only for an isotropic fabric
  EXPECT_LT(f.slope.beta_n, 0.0);
  EXPECT_LT(f.slope.alpha_n, 0.0);
  EXPECT_LT(f.slope.alpha_t, 0.0);
  EXPECT_LT(f.slope.alpha_t_omega, 0.0);
  EXPECT_NEAR(f.slope.alpha_t, f.slope.alpha_t_u + f.slope.alpha_t_omega, 1e-13);
  EXPECT_NEAR(f.group.alpha_t, f.group.alpha_t_u + f.group.alpha_t_omega, 1e-13);
  EXPECT_LT(f.group.beta_n, 0.0);
  EXPECT_LT(f.group.alpha_n, 0.0);
  EXPECT_LT(id.K_from_beta, id.K_uniform);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, ExactSolution, ::testing::Values(0.05, 0.5, 1.0));

TEST(FluctuationCoefficients, LatticeCoefficientsVanish) {
  const packing::Packing pk = testing::triangular_lattice(6, 6);
  elasticity::ModuliOptions o;
  o.kt = 0.4;
  const elasticity::ModuliResult r = elasticity::compute_moduli(pk, o);
  const ContactFluctuations iso{r.network.theta, r.network.length, r.isotropic.fluct_n,
                                r.isotropic.fluct_t_u, r.isotropic.fluct_t_w};
  const ContactFluctuations sh{r.network.theta, r.network.length, r.shear.fluct_n,
                               r.shear.fluct_t_u, r.shear.fluct_t_w};
  const FluctuationCoefficients f = fluctuation_coefficients(iso, sh, 1.0);
  for (double v : {f.slope.beta_n, f.slope.alpha_n, f.slope.alpha_t, f.slope.alpha_t_u,
                   f.slope.alpha_t_omega, f.group.beta_n, f.group.alpha_n, f.group.alpha_t}) {
    EXPECT_NEAR(v, 0.0, 1e-12);
  }
  const IdentityCheck id = check_identities(f.slope, iso, pk.cell.area(), r.kn, r.kt, r.K, r.G);
  EXPECT_LT(id.residual_G, 1e-12);  // the lattice is isotropic
  EXPECT_NEAR(id.G_uniform_isotropic, r.G, 1e-12);
}

}  // namespace
}  // namespace granmod::analysis
