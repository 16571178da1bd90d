// The bonded contact law: force, moments, stiffness block, strain load and the geometric
// stiffness of a loaded overlap spring, each against an independent computation.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/elasticity/contact_law.hpp"

namespace granmod::elasticity {
namespace {

ContactGeometry sample_geometry() {
  const core::Vec2 l{0.83, -0.41};
  return {l / core::norm(l), l, 0.47, 0.52, core::norm(l)};
}

// Generalised force (force and moment on p, force and moment on q) of the law, written from
// the force on p and the contact point at R^p n from p, -R^q n from q.
Row6 generalised_force(const BondedLinearLaw& law, const ContactGeometry& g, const Row6& a) {
  const core::Vec2 du{a[3] - a[0], a[4] - a[1]};
  const core::Vec2 d = BondedLinearLaw::relative(g, du, g.rq * a[5] + g.rp * a[2]);
  const core::Vec2 f = law.force(g, d.x, d.y);
  const double mp = core::cross(g.rp * g.n, f);    // moment on p of f
  const double mq = core::cross(-g.rq * g.n, -f);  // moment on q of -f
  return {f.x, f.y, mp, -f.x, -f.y, mq};
}

TEST(ContactLaw, BlockIsMinusTheGeneralisedForceJacobian) {
  const BondedLinearLaw law{1.3, 0.4};
  const ContactGeometry g = sample_geometry();
  const Block6 k = law.block(g);
  const Row6 a{0.1, -0.2, 0.3, 0.05, 0.07, -0.11};
  const Row6 f = generalised_force(law, g, a);
  for (std::size_t i = 0; i < 6; ++i) {
    double ka = 0.0;
    for (std::size_t j = 0; j < 6; ++j) ka += k[i][j] * a[j];
    EXPECT_NEAR(f[i], -ka, 1e-14);
    for (std::size_t j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(k[i][j], k[j][i]);
  }
}

TEST(ContactLaw, EnergyIsHalfTheQuadraticForm) {
  const BondedLinearLaw law{1.0, 0.25};
  const ContactGeometry g = sample_geometry();
  const Row6 a{0.3, 0.1, -0.2, -0.4, 0.2, 0.5};
  const core::Vec2 d =
      BondedLinearLaw::relative(g, {a[3] - a[0], a[4] - a[1]}, g.rq * a[5] + g.rp * a[2]);
  const double w = 0.5 * (law.kn * d.x * d.x + law.kt * d.y * d.y);
  const Block6 k = law.block(g);
  double q = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    for (std::size_t j = 0; j < 6; ++j) q += a[i] * k[i][j] * a[j];
  }
  EXPECT_NEAR(0.5 * q, w, 1e-15);
}

TEST(ContactLaw, StrainLoadIsTheForceOfTheAffineDisplacement) {
  const core::Mat2 e{0.3, -0.2, -0.2, 0.7};
  for (double f0 : {0.0, -0.37}) {
    const BondedLinearLaw law{1.0, 0.6};
    const ContactGeometry g = sample_geometry();
    const core::Vec2 el = e * g.l;
    const Row6 affine{0.0, 0.0, 0.0, el.x, el.y, 0.0};
    const Block6 k = law.block(g, f0);
    const Row6 load = law.strain_load(g, e, f0);
    for (std::size_t i = 0; i < 6; ++i) {
      double ka = 0.0;
      for (std::size_t j = 0; j < 6; ++j) ka += k[i][j] * affine[j];
      EXPECT_NEAR(load[i], -ka, 1e-14);
    }
  }
}

// The geometric stiffness: the change of the central overlap-spring force f = kn (r - Rsum) n
// under a small change of the branch vector, by central differences.
TEST(ContactLaw, GeometricStiffnessMatchesTheOverlapSpring) {
  const double kn = 2.0, rsum = 1.05;
  const core::Vec2 l{0.61, 0.77};
  const ContactGeometry g{l / core::norm(l), l, 0.5, 0.55, core::norm(l)};
  const double f0 = kn * (g.length - rsum);
  ASSERT_LT(f0, 0.0);
  auto spring = [&](core::Vec2 b) { return (kn * (core::norm(b) - rsum) / core::norm(b)) * b; };
  const BondedLinearLaw law{kn, 0.0};
  for (core::Vec2 dir : {core::Vec2{1.0, 0.0}, core::Vec2{0.0, 1.0}, core::Vec2{0.3, -0.8}}) {
    const double h = 1e-6;
    const core::Vec2 fd = (spring(l + h * dir) - spring(l - h * dir)) / (2.0 * h);
    const core::Vec2 lin = law.force(g, core::dot(dir, g.n), 0.0, f0, core::dot(dir, g.t()));
    EXPECT_NEAR(fd.x, lin.x, 1e-8);
    EXPECT_NEAR(fd.y, lin.y, 1e-8);
  }
}

}  // namespace
}  // namespace granmod::elasticity
