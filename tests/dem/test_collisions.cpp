// Two-disk collisions against the analytic solutions of the linear spring-dashpot:
// head-on (contact time pi / omega_d and restitution exp(-pi zeta / sqrt(1 - zeta^2))), and
// oblique with friction in the sliding and sticking regimes (impulse solution).
#include <cmath>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granmod/dem/integrator.hpp"

namespace granmod::dem {
namespace {

struct Collision {
  double contact_time = 0.0;
  double vn_after = 0.0, vt_after = 0.0;  // relative normal / tangential contact velocity
};

/// Disks of radius 0.5 touching along x; q approaches p with normal speed vn0 and tangential
/// relative speed vt0. Integrates until the contact opens.
Collision collide(const ContactLaw& law, double vn0, double vt0, double dt) {
  State s = test::two_disks(0.5, 0.5, 0.0, 1.0 + 1e-9);
  s.vx[0] = 0.5 * vn0;
  s.vx[1] = -0.5 * vn0;
  s.vy[0] = -0.5 * vt0;
  s.vy[1] = 0.5 * vt0;
  DemParameters p;
  p.law = law;
  p.dt = dt;
  p.skin = 0.5;
  p.reorder_every = 0;
  ForceWorkspace ws;
  Collision c;
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    verlet_step(s, p, ws);
    const double gap = std::fabs(s.x[1] - s.x[0]) - 1.0;
    if (gap < 0.0) touched = true;
    if (touched && gap >= 0.0) break;
    if (touched) c.contact_time += dt;
  }
  c.vn_after = s.vx[1] - s.vx[0];  // positive: separating
  c.vt_after = s.vy[1] - s.vy[0] - 0.5 * (s.omega[0] + s.omega[1]);
  return c;
}

TEST(Collision, HeadOnMatchesDampedLinearSpring) {
  const double meff = effective_mass(0.5, 0.5);
  for (double e : {1.0, 0.8, 0.3}) {
    ContactLaw law;
    law.kn = 1.0;
    law.gamma_n = e < 1.0 ? damping_from_restitution(e, law.kn, meff) : 0.0;
    const double zeta = e < 1.0 ? ratio_from_restitution(e) : 0.0;
    const double omega_d = std::sqrt(law.kn / meff) * std::sqrt(1.0 - zeta * zeta);
    const double tc = M_PI / omega_d;
    const double dt = tc / 4000.0;
    const Collision c = collide(law, 0.01, 0.0, dt);
    EXPECT_NEAR(c.contact_time, tc, 2.0 * dt) << "e = " << e;
    EXPECT_NEAR(c.vn_after / 0.01, e, 2e-3) << "e = " << e;
  }
}

TEST(Collision, ObliqueSlidingMatchesImpulseSolution) {
  // Gross sliding throughout: tangential impulse mu J_n with J_n = meff (1 + e) vn0, and for two
  // equal disks (I = m R^2 / 2) the tangential contact velocity drops by 3 J_t / meff.
  ContactLaw law{1.0, 1.0 / 3.0, 0.1, 0.0, 0.0, false};
  const double vn0 = 1e-4, vt0 = 2e-4;  // vt0 > 6 mu vn0: slides to the end
  const double meff = effective_mass(0.5, 0.5);
  const double tc = M_PI * std::sqrt(meff / law.kn);
  const Collision c = collide(law, vn0, vt0, tc / 4000.0);
  EXPECT_NEAR(c.vn_after, vn0, 1e-3 * vn0);
  EXPECT_NEAR(c.vt_after, vt0 - 3.0 * law.mu * 2.0 * vn0, 2e-3 * vt0);
}

TEST(Collision, ObliqueStickingReversesTangentialVelocity) {
  // kt = kn / 3 makes the tangential oscillation (effective mass meff / 3) as fast as the
  // normal one; sticking throughout when vt0 <= 3 mu vn0, so the tangential contact velocity
  // is exactly reversed when the contact opens.
  ContactLaw law{1.0, 1.0 / 3.0, 0.5, 0.0, 0.0, false};
  const double vn0 = 1e-4, vt0 = 1.5 * law.mu * vn0;
  const double meff = effective_mass(0.5, 0.5);
  const double tc = M_PI * std::sqrt(meff / law.kn);
  const Collision c = collide(law, vn0, vt0, tc / 4000.0);
  EXPECT_NEAR(c.vn_after, vn0, 1e-3 * vn0);
  EXPECT_NEAR(c.vt_after, -vt0, 2e-3 * vt0);
}

}  // namespace
}  // namespace granmod::dem
