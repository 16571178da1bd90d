// Cell control (imposed strain rate, stress servo) and FIRE.
#include <cmath>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granmod/dem/equilibrium.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/integrator.hpp"

namespace granmod::dem {
namespace {

State compressed(std::size_t n, double phi, std::uint64_t seed) {
  State s = test::gas(n, 0.5, seed);
  const double f = std::sqrt(0.5 / phi) - 1.0;
  deform_cell(s, core::Mat2::diag(f, f), 1.0);
  return s;
}

TEST(CellControl, ImposedRateProducesTheExpectedCell) {
  // h(t) = prod (I + L dt) h0 for any L: isotropic compression, pure shear, simple shear.
  const core::Mat2 rates[] = {core::Mat2::diag(-1e-3, -1e-3), core::Mat2::diag(1e-3, -1e-3),
                              core::Mat2{0.0, 2e-3, 0.0, 0.0}};
  for (const core::Mat2& L : rates) {
    State s = test::gas(200, 0.6, 1);
    test::randomise_velocities(s, 1e-3, 0.0, 1);
    DemParameters p;
    p.law = ContactLaw{1.0, 0.5, 0.5, 0.1, 0.1, false};
    p.dt = 0.05;
    p.cell.rate = L;
    ForceWorkspace ws;
    const int steps = 2000;
    const core::Mat2 h0 = s.cell.h();
    core::Mat2 expect = h0;
    const core::Mat2 a = core::Mat2::identity() + p.dt * L;
    for (int k = 0; k < steps; ++k) expect = a * expect;
    for (int k = 0; k < steps; ++k) verlet_step(s, p, ws);
    const core::Mat2& h = s.cell.h();
    EXPECT_NEAR(h.xx, expect.xx, 1e-9 * std::fabs(expect.xx));
    EXPECT_NEAR(h.xy, expect.xy, 1e-9);
    EXPECT_NEAR(h.yx, expect.yx, 1e-9);
    EXPECT_NEAR(h.yy, expect.yy, 1e-9 * std::fabs(expect.yy));
    // and the continuous-time limit: h = exp(L t) h0 to O(dt)
    const double t = steps * p.dt;
    if (L.xy == 0.0) {
      EXPECT_NEAR(std::log(h.xx / expect.xx) + L.xx * t, L.xx * t, 1e-3 * std::fabs(L.xx * t));
    } else {
      // simple shear: L is nilpotent, so h = (I + t L) h0 exactly: the tilt grows as t r l_y
      EXPECT_NEAR(h.xy, h0.xy + t * L.xy * h0.yy, 1e-9 * std::fabs(h.xy));
      EXPECT_DOUBLE_EQ(h.yy, h0.yy);
    }
  }
}

TEST(CellControl, PressureServoReachesItsTarget) {
  State s = compressed(300, 0.88, 2);
  DemParameters p;
  p.law = ContactLaw{1.0, 0.5, 0.3, 0.0, 0.0, false};
  p.law.gamma_n = damping_from_ratio(0.5, 1.0, effective_mass(0.5, 0.5));
  p.law.gamma_t = p.law.gamma_n;
  p.background_damping = 0.05;
  p.dt = default_time_step(s, 1.0);
  p.cell.pressure_servo = true;
  p.cell.target_pressure = 2e-3;
  p.cell.gain = 0.05;
  p.cell.max_rate = 1e-3;
  ForceWorkspace ws;
  for (int k = 0; k < 40000; ++k) verlet_step(s, p, ws);
  const double measured = -0.5 * s.stress.trace();
  EXPECT_NEAR(measured, p.cell.target_pressure, 0.05 * p.cell.target_pressure);
}

TEST(Fire, ReachesZeroNetForceOnASmallJammedPacking) {
  State s = compressed(300, 0.87, 3);
  DemParameters p;
  FireParameters f;
  f.force_tolerance = 1e-11;
  ForceWorkspace ws;
  const FireResult r = fire_minimise(s, p, f, ws);
  ASSERT_TRUE(r.converged) << r.reason;
  const EquilibriumReport e = equilibrium_report(s, p.law, ws);
  EXPECT_GT(e.pressure, 1e-4);  // jammed
  EXPECT_LT(e.max_force_ratio, 1e-11);
  EXPECT_GT(e.geometry.coordination_load_bearing, 4.0);  // frictionless jammed: above isostatic
  EXPECT_EQ(e.kinetic_energy, 0.0);
}

TEST(Fire, RelaxesTheCellToATargetPressure) {
  State s = compressed(200, 0.86, 4);
  DemParameters p;
  FireParameters f;
  f.relax_cell = true;
  f.target_pressure = 1e-3;
  f.force_tolerance = 1e-9;
  ForceWorkspace ws;
  const FireResult r = fire_minimise(s, p, f, ws);
  ASSERT_TRUE(r.converged) << r.reason;
  const EquilibriumReport e = equilibrium_report(s, p.law, ws);
  EXPECT_NEAR(e.stress.xx, -1e-3, 1e-10);
  EXPECT_NEAR(e.stress.yy, -1e-3, 1e-10);
  EXPECT_NEAR(e.stress.xy, 0.0, 1e-10);
}

}  // namespace
}  // namespace granmod::dem
