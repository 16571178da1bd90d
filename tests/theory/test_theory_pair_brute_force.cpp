// The PF and 1PF local systems against an independent minimisation of the subassembly energy
// written directly from the kinematics of DESIGN.md section 2 (no contact blocks involved).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>

#include "granmod/packing/adjacency.hpp"
#include "granmod/theory/predictions.hpp"
#include "random_networks.hpp"

using namespace granmod;

namespace {

/// Energy of the contacts touching `members` when they have fluctuations a (3 per member) and
/// every other particle follows the strain E: W = 1/2 sum (kn d_n^2 + kt d_t^2), with
/// d = E l + v^q - v^p - (R^q w^q + R^p w^p) t.
double local_energy(const packing::Packing& p, const packing::ContactNetwork& net,
                    const std::vector<std::uint32_t>& members, const Eigen::VectorXd& a,
                    const core::Mat2& e, double kn, double kt) {
  auto dof = [&](std::uint32_t i, int k) {
    for (std::size_t m = 0; m < members.size(); ++m) {
      if (members[m] == i) return a[static_cast<Eigen::Index>(3 * m) + k];
    }
    return 0.0;
  };
  auto is_member = [&](std::uint32_t i) {
    return std::find(members.begin(), members.end(), i) != members.end();
  };
  double w = 0.0;
  for (std::size_t c = 0; c < net.size(); ++c) {
    const std::uint32_t i = net.p[c], j = net.q[c];
    if (!is_member(i) && !is_member(j)) continue;
    const core::Vec2 n = net.normal(c), t = core::perp(n);
    const core::Vec2 d =
        e * net.branch(c) + core::Vec2{dof(j, 0) - dof(i, 0), dof(j, 1) - dof(i, 1)} -
        (p.particles.radius[j] * dof(j, 2) + p.particles.radius[i] * dof(i, 2)) * t;
    w += 0.5 * (kn * core::dot(d, n) * core::dot(d, n) + kt * core::dot(d, t) * core::dot(d, t));
  }
  return w;
}

/// Minimiser of a quadratic function by finite differences (exact up to rounding).
Eigen::VectorXd minimise_quadratic(const std::function<double(const Eigen::VectorXd&)>& f,
                                   Eigen::Index n) {
  const double h = 1e-3;
  Eigen::MatrixXd hess(n, n);
  Eigen::VectorXd grad(n), x = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::VectorXd ei = Eigen::VectorXd::Zero(n);
    ei[i] = h;
    grad[i] = (f(x + ei) - f(x - ei)) / (2 * h);
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::VectorXd ej = Eigen::VectorXd::Zero(n);
      ej[j] = h;
      hess(i, j) =
          (f(x + ei + ej) - f(x + ei - ej) - f(x - ei + ej) + f(x - ei - ej)) / (4 * h * h);
    }
  }
  return hess.ldlt().solve(-grad);
}

}  // namespace

TEST(TheoryBruteForce, PairAndParticleSolutionsMinimiseTheLocalEnergy) {
  const packing::Packing p = test_support::jittered_lattice(5, 10, 10, 0.06, 0.1, 0.1);
  const double kn = 1.0, kt = 0.4;
  const auto net = theory::load_bearing_network(packing::find_contacts(p), kt);
  const core::Mat2 shear = core::Mat2::diag(1.0, -1.0), iso = core::Mat2::diag(1.0, 1.0);
  const auto pf = theory::pair_fluctuation({p, net, kn, kt}, 0);
  const auto one = theory::particle_fluctuation({p, net, kn, kt}, 0);
  const packing::Adjacency adj(net);
  int checked = 0;
  for (std::size_t c = 0; c < net.size(); c += 17) {
    const std::vector<std::uint32_t> pair{net.p[c], net.q[c]};
    for (const auto& [e, expected] : {std::pair{shear, &pf.shear}, std::pair{iso, &pf.isotropic}}) {
      const Eigen::VectorXd a = minimise_quadratic(
          [&](const Eigen::VectorXd& x) { return local_energy(p, net, pair, x, e, kn, kt); }, 6);
      const core::Vec2 n = net.normal(c), t = core::perp(n);
      const core::Vec2 dv{a[3] - a[0], a[4] - a[1]};
      const double fn = core::dot(dv, n);
      const double ftw =
          -(p.particles.radius[net.q[c]] * a[5] + p.particles.radius[net.p[c]] * a[2]);
      EXPECT_NEAR(expected->fluct_n[c], fn, 1e-7);
      EXPECT_NEAR(expected->fluct_t_u[c], core::dot(dv, t), 1e-7);
      EXPECT_NEAR(expected->fluct_t_w[c], ftw, 1e-7);
    }
    // 1PF: the two single-particle views, each with weight 1/2.
    double view_n = 0.0;
    for (std::uint32_t centre : pair) {
      const std::vector<std::uint32_t> one_member{centre};
      const Eigen::VectorXd a = minimise_quadratic(
          [&](const Eigen::VectorXd& x) {
            return local_energy(p, net, one_member, x, shear, kn, kt);
          },
          3);
      const double sign = centre == net.q[c] ? 1.0 : -1.0;  // v^q - v^p
      view_n += 0.5 * sign * core::dot(core::Vec2{a[0], a[1]}, net.normal(c));
    }
    EXPECT_NEAR(one.shear.fluct_n[c], view_n, 1e-7);
    ++checked;
  }
  EXPECT_GT(checked, 5);
}
