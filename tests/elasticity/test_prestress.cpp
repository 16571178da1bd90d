// --prestress against finite differences, independent of DEM: a frictionless packing is
// relaxed to equilibrium under repulsive overlap springs (Newton), then deformed by +-eps of
// each unit strain (affine map of the centres and the cell) and relaxed again with the nonlinear
// model (normal force kn (|l| - R^p - R^q) along the current normal, tangential springs
// kt xi from zero, xi = t0.(l - l0) - (R^p w^p + R^q w^q)); the central difference of the
// Love-Weber stress must equal the linear prestressed response.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/SparseCholesky>

#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/contact_network.hpp"
#include "test_packings.hpp"

namespace granmod::elasticity {
namespace {

using packing::ContactNetwork;
using packing::Packing;

struct Model {
  double kn = 1.0, kt = 0.0;
  ContactNetwork ref;     // the bonded contacts and their reference branches l0
  std::vector<double> w;  // rotations
};

// Generalised internal force (force and moment on every particle) of the nonlinear model, in
// the dof ordering of `dofs`; `net` holds the current geometry of the contacts.
Eigen::VectorXd internal_force(const Model& m, const Packing& pk, const ContactNetwork& net,
                               const DofMap& dofs, std::vector<double>* normal_force) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.size));
  auto add = [&](std::size_t particle, int comp, double v) {
    const std::int64_t d = dofs.dof(particle, comp);
    if (d >= 0) f[d] += v;
  };
  if (normal_force) normal_force->resize(net.size());
  for (std::size_t c = 0; c < net.size(); ++c) {
    const std::size_t p = net.p[c], q = net.q[c];
    const double rp = pk.particles.radius[p], rq = pk.particles.radius[q];
    const double fn = m.kn * (net.length[c] - rp - rq);  // tension positive
    if (normal_force) (*normal_force)[c] = fn;
    core::Vec2 force = fn * net.normal(c);
    double ft = 0.0;
    if (m.kt > 0.0) {
      const core::Vec2 t0 = m.ref.tangent(c);
      const double xi =
          core::dot(t0, net.branch(c) - m.ref.branch(c)) - (rp * m.w[p] + rq * m.w[q]);
      ft = m.kt * xi;
      force += ft * t0;
    }
    add(p, 0, force.x);
    add(p, 1, force.y);
    add(q, 0, -force.x);
    add(q, 1, -force.y);
    add(p, 2, rp * ft);
    add(q, 2, rq * ft);
  }
  return f;
}

// Newton iterations with the assembled prestressed tangent (the current normal forces as f0).
// Returns the final residual norm.
double relax(Model& m, Packing& pk, ContactNetwork& net, const DofMap& dofs, int max_iter) {
  double res = 0.0;
  for (int it = 0; it < max_iter; ++it) {
    packing::update_geometry(net, pk);
    std::vector<double> fn;
    const Eigen::VectorXd f = internal_force(m, pk, net, dofs, &fn);
    res = f.norm();
    if (res < 1e-15) break;
    const LinearSystem sys = assemble_system(net, pk.particles, {m.kn, m.kt}, dofs, fn);
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt(sys.lower);
    const Eigen::VectorXd step = ldlt.solve(f);
    for (std::size_t i = 0; i < pk.particles.size(); ++i) {
      if (dofs.dof(i, 0) >= 0) pk.particles.x[i] += step[dofs.dof(i, 0)];
      if (dofs.dof(i, 1) >= 0) pk.particles.y[i] += step[dofs.dof(i, 1)];
      if (dofs.dof(i, 2) >= 0) m.w[i] += step[dofs.dof(i, 2)];
    }
  }
  packing::update_geometry(net, pk);
  return res;
}

double overlap_energy(const Packing& pk) {
  double u = 0.0;
  for (double d : packing::find_contacts(pk).overlap) u += 0.5 * d * d;
  return u;
}

// A frictionless equilibrium of overlap springs (kn = 1), prepared from a dense jittered
// lattice by minimising the overlap energy: Newton steps with the prestressed tangent where it
// is positive definite, Gauss-Newton steps (tangent without the geometric term) otherwise, and
// a backtracking line search on the energy. It ends at a stable minimum.
Packing prepared_packing() {
  Packing pk = testing::jittered_lattice(6, 6, 0.1, 0.1, 5, 0.1);
  Model m;
  m.w.assign(pk.particles.size(), 0.0);
  const DofMap dofs = make_dof_map(std::vector<std::uint8_t>(pk.particles.size(), 1), false);
  for (int it = 0; it < 300; ++it) {
    const ContactNetwork net = packing::find_contacts(pk);
    m.ref = net;
    std::vector<double> fn;
    const Eigen::VectorXd f = internal_force(m, pk, net, dofs, &fn);
    if (f.norm() < 1e-15) break;
    LinearSystem sys = assemble_system(net, pk.particles, {m.kn, 0.0}, dofs, fn);
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt(sys.lower);
    if (ldlt.info() != Eigen::Success || ldlt.vectorD().minCoeff() <= 0.0) {
      sys = assemble_system(net, pk.particles, {m.kn, 0.0}, dofs, {});
      ldlt.compute(sys.lower);
    }
    const Eigen::VectorXd step = ldlt.solve(f);
    const double u0 = overlap_energy(pk);
    for (double alpha = 1.0; alpha > 1e-6; alpha *= 0.5) {
      Packing trial = pk;
      for (std::size_t i = 0; i < pk.particles.size(); ++i) {
        if (dofs.dof(i, 0) >= 0) trial.particles.x[i] += alpha * step[dofs.dof(i, 0)];
        if (dofs.dof(i, 1) >= 0) trial.particles.y[i] += alpha * step[dofs.dof(i, 1)];
      }
      if (overlap_energy(trial) <= u0) {
        pk = trial;
        break;
      }
    }
  }
  return pk;
}

class PrestressFiniteDifference : public ::testing::TestWithParam<double> {};

TEST_P(PrestressFiniteDifference, LinearResponseMatchesNonlinearRelaxation) {
  const double kt = GetParam();
  const Packing pk0 = prepared_packing();
  ModuliOptions o;
  o.kn = 1.0;
  o.kt = kt;
  o.prestress = true;
  const ModuliResult lin = compute_moduli(pk0, o);
  ASSERT_EQ(lin.mask.rattlers, 0u);
  // The prepared state is in equilibrium and strongly compressed.
  const double min_overlap =
      *std::min_element(lin.network.overlap.begin(), lin.network.overlap.end());
  ASSERT_GT(min_overlap, 1e-4);
  Model m0;
  m0.kn = 1.0;
  m0.kt = kt;
  m0.ref = lin.network;
  m0.w.assign(pk0.particles.size(), 0.0);
  const DofMap dofs = make_dof_map(lin.mask.load_bearing, kt > 0.0);
  ASSERT_LT(internal_force(m0, pk0, lin.network, dofs, nullptr).norm(), 1e-13);

  const double eps = 1e-6;
  const std::array<core::Mat2, 3> strains = unit_strains();
  Voigt fd{};
  for (std::size_t s = 0; s < 3; ++s) {
    packing::StressSum sig[2];
    for (int sign = 0; sign < 2; ++sign) {
      Packing pk = pk0;
      Model m = m0;
      ContactNetwork net = lin.network;
      packing::apply_affine_strain(pk, (sign ? -eps : eps) * strains[s]);
      const double res = relax(m, pk, net, dofs, 12);
      ASSERT_LT(res, 1e-14);
      std::vector<double> fx(net.size()), fy(net.size());
      for (std::size_t c = 0; c < net.size(); ++c) {
        const std::size_t p = net.p[c], q = net.q[c];
        const double rp = pk.particles.radius[p], rq = pk.particles.radius[q];
        core::Vec2 f = (m.kn * (net.length[c] - rp - rq)) * net.normal(c);
        const core::Vec2 t0 = m.ref.tangent(c);
        const double xi =
            core::dot(t0, net.branch(c) - m.ref.branch(c)) - (rp * m.w[p] + rq * m.w[q]);
        f += (m.kt * xi) * t0;
        fx[c] = f.x;
        fy[c] = f.y;
      }
      sig[sign] = packing::love_weber_stress(pk.cell.area(), net, fx, fy);
    }
    const core::Mat2 d = (1.0 / (2.0 * eps)) * (sig[0].sigma - sig[1].sigma);
    fd[0][s] = d.xx;
    fd[1][s] = d.yy;
    fd[2][s] = d.xy;
  }
  double scale = 0.0;
  for (const auto& row : lin.voigt) {
    for (double v : row) scale = std::max(scale, std::abs(v));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(lin.voigt[i][j], fd[i][j], 1e-6 * scale) << "C" << i << j << " kt " << kt;
    }
  }
  // The prestress matters: the moduli without it differ by much more than the tolerance.
  o.prestress = false;
  const ModuliResult plain = compute_moduli(pk0, o);
  EXPECT_GT(std::abs(plain.K - lin.K), 1e-3 * lin.K);
  EXPECT_LT(lin.residual_force, 1e-11);
  EXPECT_LT(lin.residual_moment, 1e-11);
}

// The quasi-static DEM route with bonds that keep the prepared forces measures the prestressed
// moduli (to O(eps0)).
TEST_P(PrestressFiniteDifference, DemRouteWithPrestressAgrees) {
  const double kt = GetParam();
  const Packing pk0 = prepared_packing();
  ModuliOptions o;
  o.kt = kt;
  o.prestress = true;
  const ModuliResult lin = compute_moduli(pk0, o);
  DemModuliOptions d;
  d.kt = kt;
  d.prestress = true;
  const DemModuliResult dem = dem_moduli(pk0, d);
  EXPECT_NEAR(dem.K, lin.K, 1e-3 * lin.K);
  EXPECT_NEAR(dem.G, lin.G, 1e-3 * lin.G);
  // The relaxed DEM field: the exact route's per-contact relative displacements, fluctuation
  // parts and force increments (with the geometric term), same contacts, to O(eps0).
  ASSERT_EQ(dem.network.p, lin.network.p);
  ASSERT_EQ(dem.network.q, lin.network.q);
  ASSERT_EQ(dem.prestress_force, lin.prestress_force);
  for (const auto& [a, b] : {std::pair{&dem.isotropic, &lin.isotropic}, {&dem.shear, &lin.shear}}) {
    EXPECT_LT(testing::relative_difference(a->dn, b->dn), 1e-3);
    EXPECT_LT(testing::relative_difference(a->dt, b->dt), 1e-3);
    EXPECT_LT(testing::relative_difference(a->fluct_n, b->fluct_n), 1e-3);
    EXPECT_LT(testing::relative_difference(a->fluct_t_u, b->fluct_t_u), 1e-3);
    EXPECT_LT(testing::relative_difference(a->fy, b->fy), 1e-3);
  }
  o.prestress = false;  // and it differs from the route without prestress
  EXPECT_GT(std::abs(compute_moduli(pk0, o).K - dem.K), 1e-2 * lin.K);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, PrestressFiniteDifference, ::testing::Values(0.0, 0.5));

}  // namespace
}  // namespace granmod::elasticity
