// Theories against the exact linear response on disordered networks: 1PF is an upper bound,
// shell(m) converges to the exact moduli as m grows, the kt -> 0 limit is continuous.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "granmod/elasticity/linear_response.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/theory/predictions.hpp"
#include "random_networks.hpp"

using namespace granmod;

namespace {

struct Case {
  packing::Packing packing;
  packing::ContactNetwork load_bearing;
  elasticity::ModuliResult exact;
};

Case make_case(std::uint64_t seed, double kt, double vacancy) {
  Case c{test_support::jittered_lattice(seed, 16, 16, 0.06, 0.08, vacancy), {}, {}};
  const auto contacts = packing::find_contacts(c.packing);
  c.load_bearing = theory::load_bearing_network(contacts, kt);
  elasticity::ModuliOptions opt;
  opt.kn = 1.0;
  opt.kt = kt;
  c.exact = elasticity::compute_moduli(c.packing, contacts, opt);
  return c;
}

/// Smallest eigenvalue of the symmetric part of A - B, relative to |B|.
double min_eig_of_difference(const elasticity::Voigt& a, const elasticity::Voigt& b) {
  Eigen::Matrix3d d, bb;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      d(i, j) = a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] -
                b[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      bb(i, j) = b[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  const Eigen::Matrix3d sym = 0.5 * (d + d.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sym).eigenvalues().minCoeff() / bb.norm();
}

}  // namespace

TEST(TheoryVsExact, ParticleFluctuationAndUniformStrainAreUpperBounds) {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (double kt : {0.05, 0.5, 1.0}) {
      const Case c = make_case(seed, kt, 0.12);
      const theory::TheoryInput in{c.packing, c.load_bearing, 1.0, kt};
      const auto uni = theory::uniform_strain(in);
      const auto one = theory::particle_fluctuation(in, 0);
      SCOPED_TRACE("seed " + std::to_string(seed) + " kt " + std::to_string(kt));
      // C_theory - C_exact is positive semi-definite: every strain's energy is bounded.
      EXPECT_GE(min_eig_of_difference(one.voigt, c.exact.voigt), -1e-12);
      EXPECT_GE(min_eig_of_difference(uni.voigt, one.voigt), -1e-12);  // 1PF below uniform
      EXPECT_GT(one.K, c.exact.K * (1 - 1e-12));
      EXPECT_GT(one.G, c.exact.G * (1 - 1e-12));
      // The disorder matters: fluctuations lower G noticeably below uniform strain.
      EXPECT_LT(c.exact.G, 0.98 * uni.G);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 9);
}

TEST(TheoryVsExact, ShellMethodsConvergeToTheExactModuli) {
  const double kt = 0.3;
  const Case c = make_case(2, kt, 0.12);
  const theory::TheoryInput in{c.packing, c.load_bearing, 1.0, kt};
  std::vector<double> err_particle, err_pair;
  for (int m = 0; m <= 4; ++m) {
    const auto ps = theory::particle_fluctuation(in, m);
    const auto pp = theory::pair_fluctuation(in, m);
    err_particle.push_back(std::abs(ps.G - c.exact.G) / c.exact.G);
    err_pair.push_back(std::abs(pp.G - c.exact.G) / c.exact.G);
    std::printf("m=%d  shell G err %.3e (K err %.3e)  pair_shell G err %.3e  members %.1f\n", m,
                err_particle.back(), std::abs(ps.K - c.exact.K) / c.exact.K, err_pair.back(),
                ps.mean_members);
  }
  // The trend: each extra shell reduces the error of the particle-centred method, and four
  // shells take it well below 1PF's.
  for (int m = 1; m <= 4; ++m) {
    EXPECT_LT(err_particle[static_cast<std::size_t>(m)],
              err_particle[static_cast<std::size_t>(m - 1)]);
  }
  EXPECT_LT(err_particle[4], 0.35 * err_particle[0]);
  EXPECT_LT(err_pair[4], 0.5 * std::max(err_pair[0], 1e-3));
}

TEST(TheoryVsExact, TangentialStiffnessToZeroIsContinuous) {
  const Case c0 = make_case(3, 0.0, 0.0);
  const auto net_small = c0.load_bearing;  // kt -> 0 limit with the kt = 0 rattler rule
  for (auto method : {0, 1, 2}) {
    auto run = [&](double kt) {
      const theory::TheoryInput in{c0.packing, net_small, 1.0, kt};
      return method == 0   ? theory::uniform_strain(in)
             : method == 1 ? theory::particle_fluctuation(in, 0)
                           : theory::pair_fluctuation(in, 0);
    };
    const auto zero = run(0.0), tiny = run(1e-9);
    SCOPED_TRACE(zero.method);
    EXPECT_TRUE(std::isfinite(zero.K) && std::isfinite(zero.G));
    EXPECT_NEAR(tiny.K, zero.K, 1e-6 * zero.K);
    EXPECT_NEAR(tiny.G, zero.G, 1e-6 * zero.G);
    EXPECT_EQ(zero.singular_systems, 0u);  // rotations dropped: nothing left undetermined
  }
}

TEST(TheoryVsExact, ShellsThatHoldTheWholeNetworkGiveTheExactResponseOnce) {
  // 16 x 16 lattice: 20 shells reach every particle from every seed. Each subassembly was a
  // dense solve of the whole network (hours on 500 disks); now one solve, the exact response.
  const double kt = 0.3;
  const Case c = make_case(2, kt, 0.12);
  const theory::TheoryInput in{c.packing, c.load_bearing, 1.0, kt};
  for (const bool pair : {false, true}) {
    const auto r = pair ? theory::pair_fluctuation(in, 20) : theory::particle_fluctuation(in, 20);
    SCOPED_TRACE(r.method);
    EXPECT_EQ(r.whole_network_systems, r.local_systems);
    EXPECT_GT(r.local_systems, 100u);
    EXPECT_NEAR(r.K, c.exact.K, 1e-8 * c.exact.K);
    EXPECT_NEAR(r.G, c.exact.G, 1e-8 * c.exact.G);
  }
  // a few shells: local subassemblies, none of the whole network
  EXPECT_EQ(theory::particle_fluctuation(in, 2).whole_network_systems, 0u);
}
