// The contact law's table of reference forces (DESIGN.md section 5), and the tangential spring
// with its Coulomb limit on a single contact loaded tangentially.
#include <cmath>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {
namespace {

struct Row {
  const char* what;
  ContactLaw law;
  PairInput in;
  double fn, ft, spring;
  bool sliding;
};

TEST(ContactLaw, ReferenceTable) {
  // Hand-computed: fn = -kn (delta - delta0) + meff gn vn; s' = s + vt dt; ft = kt s' + meff gt vt,
  // capped at mu max(-fn, 0) with s' = (ft - meff gt vt) / kt.
  const Row rows[] = {
      {"normal spring",
       {2.0, 0.0, 0.0, 0.0, 0.0, false},
       {0.01, 0, 0, 0, 0, 1, 0.1},
       -0.02,
       0,
       0,
       false},
      {"normal dashpot",
       {2.0, 0.0, 0.0, 0.5, 0.0, false},
       {0.01, 0, -0.2, 0, 0, 0.5, 0.1},
       -0.02 - 0.05,
       0,
       0,
       false},
      {"frictionless ignores vt",
       {1.0, 1.0, 0.0, 0.0, 0.0, false},
       {0.1, 0, 0, 3.0, 0.5, 1, 0.1},
       -0.1,
       0,
       0,
       false},
      {"sticking spring",
       {1.0, 0.5, 0.5, 0.0, 0.0, false},
       {0.1, 0, 0, 0.2, 0.01, 1, 0.1},
       -0.1,
       0.5 * 0.03,
       0.03,
       false},
      {"sticking + damping",
       {1.0, 0.5, 5.0, 0.0, 0.4, false},
       {0.1, 0, 0, 0.2, 0.01, 2, 0.1},
       -0.1,
       0.5 * 0.03 + 2 * 0.4 * 0.2,
       0.03,
       false},
      {"sliding positive",
       {1.0, 1.0, 0.2, 0.0, 0.0, false},
       {0.1, 0, 0, 1.0, 0.0, 1, 0.5},
       -0.1,
       0.02,
       0.02,
       true},
      {"sliding negative",
       {1.0, 1.0, 0.2, 0.0, 0.0, false},
       {0.1, 0, 0, -1.0, 0.0, 1, 0.5},
       -0.1,
       -0.02,
       -0.02,
       true},
      {"sliding with damping",
       {1.0, 1.0, 0.2, 0.0, 0.1, false},
       {0.1, 0, 0, 1.0, 0.0, 1, 0.5},
       -0.1,
       0.02,
       (0.02 - 0.1) / 1.0,
       true},
      {"tensile normal: no friction",
       {1.0, 1.0, 0.5, 2.0, 0.0, false},
       {0.01, 0, 0.1, 0.1, 0.0, 1, 0.1},
       -0.01 + 0.2,
       0.0,
       0.0,
       true},
      {"bonded tension",
       {1.0, 0.5, 0.0, 0.0, 0.0, true},
       {-0.02, 0.01, 0, 0.0, 0.3, 1, 0.1},
       0.03,
       0.15,
       0.3,
       false},
      {"bonded never slides",
       {1.0, 0.5, 0.1, 0.0, 0.0, true},
       {0.0, 0.0, 0, 10.0, 0.0, 1, 0.1},
       0.0,
       0.5,
       1.0,
       false},
  };
  for (const Row& r : rows) {
    const PairOutput out = evaluate(r.law, r.in);
    EXPECT_NEAR(out.fn, r.fn, 1e-14) << r.what;
    EXPECT_NEAR(out.ft, r.ft, 1e-14) << r.what;
    EXPECT_NEAR(out.spring, r.spring, 1e-14) << r.what;
    EXPECT_EQ(out.sliding, r.sliding) << r.what;
  }
}

TEST(ContactLaw, RestitutionRoundTrip) {
  for (double e : {0.1, 0.5, 0.9, 0.99}) {
    const double z = ratio_from_restitution(e);
    EXPECT_NEAR(std::exp(-M_PI * z / std::sqrt(1 - z * z)), e, 1e-14);
  }
  EXPECT_NEAR(damping_from_ratio(0.5, 4.0, 1.0), 2.0, 1e-15);
}

// One contact at fixed overlap, q displaced tangentially step by step: the force follows
// kt * displacement until mu fn, then stays at the limit; reversing unloads elastically with
// slope kt from the limit.
TEST(ContactLaw, TangentialSpringAndCoulombLimitOnOneContact) {
  State s = test::two_disks(0.5, 0.5, 0.0, 0.99);
  ContactLaw law{1.0, 0.5, 0.3, 0.0, 0.0, false};
  build_list(s, 0.1);
  ForceWorkspace ws;
  compute_forces(s, law, 0.0, ws, false);
  const double fn = 0.01;  // kn * overlap
  const double dt = 1.0;
  const double step = 1e-4;  // tangential displacement per evaluation (y direction = +t)
  double disp = 0.0, max_elastic = law.mu * fn / law.kt;
  // Displacing q by +dy at velocity dy/dt: put the velocity on q for the evaluation.
  for (int k = 0; k < 100; ++k) {
    s.vy[1] = step / dt;
    compute_forces(s, law, dt, ws, false);
    disp += step;
    const double ft_on_p = s.fy[0];
    const double expect = std::min(law.kt * disp, law.mu * fn);
    EXPECT_NEAR(ft_on_p, expect, 1e-12) << k;
    EXPECT_NEAR(s.fy[1], -ft_on_p, 0.0);             // Newton's third law
    EXPECT_NEAR(s.torque[0], 0.5 * ft_on_p, 1e-15);  // R^p ft
    EXPECT_NEAR(s.torque[1], 0.5 * ft_on_p, 1e-15);  // R^q ft
  }
  EXPECT_GT(disp, max_elastic);  // the limit was reached
  // Unload: the force drops by kt per unit displacement from the limit.
  for (int k = 1; k <= 20; ++k) {
    s.vy[1] = -step / dt;
    compute_forces(s, law, dt, ws, false);
    EXPECT_NEAR(s.fy[0], law.mu * fn - law.kt * step * k, 1e-12) << k;
  }
}

}  // namespace
}  // namespace granmod::dem

namespace granmod::dem {
namespace {

// Bonded mode: the contact list is frozen at bonding; pulling the disks apart gives a tensile
// force kn (delta - delta_0) and shearing never slides.
TEST(ContactLaw, BondedContactsCarryTensionAndNeverSlide) {
  State s = test::two_disks(0.5, 0.5, 0.0, 0.98);  // overlap 0.02
  build_list(s, 0.1);
  freeze_bonds(s, /*keep_prestress=*/false);
  ASSERT_EQ(s.list.size(), 1u);
  EXPECT_NEAR(s.list.rest[0], 0.02, 1e-15);
  const ContactLaw law{1.0, 0.5, 0.1, 0.0, 0.0, true};
  ForceWorkspace ws;
  compute_forces(s, law, 0.0, ws, false);
  EXPECT_NEAR(s.fx[0], 0.0, 1e-15);  // unloaded at bonding
  s.x[1] = 1.05;                     // now separated by 0.05: tension 0.07 kn
  compute_forces(s, law, 0.0, ws, false);
  EXPECT_NEAR(s.fx[0], 0.07, 1e-12);  // p pulled towards q
  EXPECT_NEAR(s.fx[1], -0.07, 1e-12);
  // large tangential displacement: elastic, no Coulomb cap
  s.vy[1] = 1.0;
  compute_forces(s, law, 1.0, ws, false);
  const double nx = 1.0;  // normal along x, t = +y
  EXPECT_NEAR(s.fy[0], law.kt * 1.0 * nx, 1e-12);
  // the frozen list survives any displacement
  EXPECT_FALSE(needs_rebuild(s));
}

}  // namespace
}  // namespace granmod::dem
