// Conservation laws and Newton's third law in the force sums.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/packing/contact_network.hpp"

namespace granmod::dem {
namespace {

DemParameters params(const State& s, const ContactLaw& law) {
  DemParameters p;
  p.law = law;
  p.dt = default_time_step(s, law.kn);
  p.skin = 0.2;
  return p;
}

TEST(Conservation, EnergyWithoutDampingStaysBounded) {
  State s = test::gas(24, 0.6, 3);
  test::randomise_velocities(s, 0.05, 0.0, 4);
  const ContactLaw law{1.0, 0.0, 0.0, 0.0, 0.0, false};
  DemParameters p = params(s, law);
  p.dt /= 3.0;
  ForceWorkspace ws;
  prepare_forces(s, p, ws);
  const double e0 = kinetic_energy(s) + contact_energy(s, law);
  double worst = 0.0, early = 0.0, late = 0.0;
  for (int k = 1; k <= 100000; ++k) {
    verlet_step(s, p, ws);
    if (k % 100 == 0) {
      const double e = kinetic_energy(s) + contact_energy(s, law);
      worst = std::max(worst, std::fabs(e - e0) / e0);
      if (k <= 10000) early += e / 100.0;
      if (k > 90000) late += e / 100.0;
    }
  }
  // Velocity Verlet: O((omega dt)^2) fluctuations, no secular drift.
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(std::fabs(late - early) / e0, 6e-4);
  EXPECT_GT(s.list.builds, 10u);  // the list was rebuilt along the way
}

TEST(Conservation, MomentumAndAngularMomentum) {
  // An isolated cluster (no periodic images involved): total momentum is conserved to round-off
  // with friction and damping. Angular momentum about the origin is conserved to round-off
  // without friction; with friction the lever arms R^p + R^q exceed |l| by the overlap, so its
  // rate is exactly sum_c f_t delta_c (DESIGN.md section 2), which the test integrates.
  for (bool friction : {false, true}) {
    packing::Packing pk;
    pk.cell = core::Cell::rectangle(200.0, 200.0);
    const core::RandomStream rng(11, core::StreamPurpose::test);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        const double r = 0.45 + 0.1 * rng.uniform(std::uint64_t(6 * i + j), 0);
        pk.particles.push_back(6 * i + j + 1, r, 0.95 * i, 0.95 * j);
      }
    }
    State s = state_from_packing(pk);
    test::randomise_velocities(s, 0.02, 0.02, 5);
    ContactLaw law{1.0, friction ? 0.5 : 0.0, friction ? 0.4 : 0.0, 0.3, 0.3, false};
    const DemParameters p = params(s, law);
    ForceWorkspace ws;
    prepare_forces(s, p, ws);
    const core::Vec2 p0 = momentum(s);
    const double l0 = angular_momentum(s);
    double torque_integral = 0.0;
    for (int k = 0; k < 3000; ++k) {
      // sum_c f_t delta_c at the start of the step (trapezoid with the end value)
      auto overlap_torque = [&] {
        double t = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) {
          for (std::uint32_t c = s.list.row_start[i]; c < s.list.row_start[i + 1]; ++c) {
            const std::uint32_t j = s.list.j[c];
            const double d =
                s.radius[i] + s.radius[j] - std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]);
            if (d > 0.0) t += ws.pair_ft(c) * d;
          }
        }
        return t;
      };
      const double t0 = overlap_torque();
      verlet_step(s, p, ws);
      torque_integral += 0.5 * p.dt * (t0 + overlap_torque());
    }
    const core::Vec2 p1 = momentum(s);
    EXPECT_NEAR(p1.x, p0.x, 1e-15);
    EXPECT_NEAR(p1.y, p0.y, 1e-15);
    const double dl = angular_momentum(s) - l0;
    if (!friction) {
      EXPECT_NEAR(dl, 0.0, 1e-12);
    } else {
      EXPECT_GT(std::fabs(torque_integral), 1e-9);  // the effect is really there
      EXPECT_NEAR(dl, torque_integral, 0.02 * std::fabs(torque_integral) + 1e-12);
    }
  }
}

TEST(Conservation, NewtonsThirdLawInTheForceSums) {
  // Random overlapping disks in a tilted cell: the gathered forces equal an independent
  // pair-by-pair sum over packing::find_contacts, and the net force vanishes.
  State s = test::gas(300, 0.5, 9);
  packing::Packing pk = to_packing(s);
  packing::apply_affine_strain(pk, core::Mat2{-0.25, 0.4, 0.05, -0.3});  // compress + shear
  s = state_from_packing(pk);
  test::randomise_velocities(s, 0.01, 0.05, 2);
  const ContactLaw law{1.0, 0.7, 0.3, 0.2, 0.1, false};
  build_list(s, 0.3);
  // A first evaluation stores springs, the second uses them.
  ForceWorkspace ws;
  compute_forces(s, law, 0.1, ws, false);
  compute_forces(s, law, 0.1, ws, false);
  const packing::ContactNetwork net = packing::find_contacts(to_packing(s));
  ASSERT_GT(net.size(), 100u);
  std::vector<double> fx(s.size()), fy(s.size()), tq(s.size());
  double total = 0.0;
  for (std::size_t c = 0; c < net.size(); ++c) {
    const std::uint32_t i = net.p[c], j = net.q[c];
    // the list's spring for this pair
    double spring = 0.0;
    for (std::uint32_t k = s.list.row_start[i]; k < s.list.row_start[i + 1]; ++k) {
      if (s.list.j[k] == j) spring = s.list.spring[k];
    }
    const core::Vec2 n = net.normal(c), t = net.tangent(c);
    const core::Vec2 vrel{s.vx[j] - s.vx[i], s.vy[j] - s.vy[i]};
    const double vn = core::dot(vrel, n);
    const double vt = core::dot(vrel, t) - (s.radius[j] * s.omega[j] + s.radius[i] * s.omega[i]);
    const double meff = 1.0 / (s.inv_mass[i] + s.inv_mass[j]);
    double fn = -law.kn * net.overlap[c] + meff * law.gamma_n * vn;
    double ft = law.kt * spring + meff * law.gamma_t * vt;  // spring already includes vt dt
    if (std::fabs(ft) > law.mu * std::max(-fn, 0.0))
      ft = std::copysign(law.mu * std::max(-fn, 0.0), ft);
    const core::Vec2 f = fn * n + ft * t;
    fx[i] += f.x;
    fy[i] += f.y;
    fx[j] -= f.x;
    fy[j] -= f.y;
    tq[i] += s.radius[i] * ft;
    tq[j] += s.radius[j] * ft;
    total += core::norm(f);
  }
  double sx = 0.0, sy = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.fx[i], fx[i], 1e-13) << i;
    EXPECT_NEAR(s.fy[i], fy[i], 1e-13) << i;
    EXPECT_NEAR(s.torque[i], tq[i], 1e-13) << i;
    sx += s.fx[i];
    sy += s.fy[i];
  }
  EXPECT_NEAR(sx, 0.0, 1e-14 * total);
  EXPECT_NEAR(sy, 0.0, 1e-14 * total);
}

/// The vector force loops this CPU has (Loops::avx512, Loops::avx2), for the tests that compare
/// each against the portable loops.
std::vector<Loops> vector_loops_of_this_cpu() {
  std::vector<Loops> loops;
  if (avx512_loops_supported()) loops.push_back(Loops::avx512);
  if (avx2_loops_supported()) loops.push_back(Loops::avx2);
  return loops;
}

TEST(Conservation, TransposedAndInPlacePairLoopsAgree) {
  // The AVX-512 and AVX2 pair loops (records loaded as lines or half lines and transposed in
  // registers, forces stored by shuffles) against the loop that reads the records in place, for
  // every law variant, on a list whose length is not a multiple of the block (the padded tail
  // block runs too).
  const std::vector<Loops> vector_loops = vector_loops_of_this_cpu();
  if (vector_loops.empty()) GTEST_SKIP() << "neither AVX-512 nor AVX2 on this CPU";
  State s0 = test::gas(301, 0.5, 4);
  packing::Packing pk = to_packing(s0);
  packing::apply_affine_strain(pk, core::Mat2{-0.25, 0.3, 0.05, -0.3});
  s0 = state_from_packing(pk);
  test::randomise_velocities(s0, 0.01, 0.05, 3);
  s0.strain_rate = core::Mat2{1e-3, 2e-3, 0.0, -1e-3};
  build_list(s0, 0.3);
  ASSERT_NE(s0.list.size() % kPairLanes, 0u);
  const ContactLaw laws[] = {{1.0, 0.7, 0.3, 0.2, 0.1, false},   // frictional, damped
                             {1.0, 0.7, 0.3, 0.0, 0.0, false},   // frictional, undamped
                             {1.0, 0.0, 0.0, 0.2, 0.0, false},   // frictionless, damped
                             {1.0, 0.0, 0.0, 0.0, 0.0, false}};  // frictionless (FIRE)
  for (const Loops loops : vector_loops) {
    for (const ContactLaw& law : laws) {
      SCOPED_TRACE(loops == Loops::avx512 ? "AVX-512" : "AVX2");
      State a = s0, b = s0;
      ForceWorkspace wa, wb;
      wa.loops = loops;
      wb.loops = Loops::portable;
      for (int pass = 0; pass < 2; ++pass) {  // the second pass uses the springs of the first
        const ForceSummary fa = compute_forces(a, law, 0.1, wa, true);
        const ForceSummary fb = compute_forces(b, law, 0.1, wb, true);
        EXPECT_NEAR(fa.stress_raw.xx, fb.stress_raw.xx, 1e-14);
        EXPECT_NEAR(fa.stress_raw.xy, fb.stress_raw.xy, 1e-14);
        EXPECT_NEAR(fa.stress_raw.yy, fb.stress_raw.yy, 1e-14);
      }
      ASSERT_EQ(wa.pair_force.size(), wb.pair_force.size());
      double largest = 0.0;
      for (std::size_t k = 0; k < a.list.size(); ++k) {
        EXPECT_NEAR(wa.pair_fx(k), wb.pair_fx(k), 1e-14) << k;
        EXPECT_NEAR(wa.pair_fy(k), wb.pair_fy(k), 1e-14) << k;
        EXPECT_NEAR(wa.pair_ft(k), wb.pair_ft(k), 1e-14) << k;
        EXPECT_NEAR(a.list.spring[k], b.list.spring[k], 1e-14) << k;
        largest = std::max(largest, std::fabs(wa.pair_fx(k)));
      }
      EXPECT_GT(largest, 1e-3);  // the packing is loaded
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a.fx[i], b.fx[i], 1e-13) << i;
        EXPECT_NEAR(a.fy[i], b.fy[i], 1e-13) << i;
        EXPECT_NEAR(a.torque[i], b.torque[i], 1e-13) << i;
      }
    }
  }
}

TEST(Conservation, VectorGathersSumTheSameBitsAsThePortableLoops) {
  // The frictionless gathers' masked loads and gathers (AVX-512 and AVX2) add each particle's
  // pair slots in the portable loops' order, so the particle forces, torques and kicked
  // velocities are the same bits; the long skin gives rows and columns of more than 4 and of
  // more than 8 pairs (the fallback).
  const std::vector<Loops> vector_loops = vector_loops_of_this_cpu();
  if (vector_loops.empty()) GTEST_SKIP() << "neither AVX-512 nor AVX2 on this CPU";
  State s0 = test::gas(700, 0.6, 5);
  test::randomise_velocities(s0, 0.01, 0.05, 4);
  for (const double skin : {0.2, 2.5}) {
    build_list(s0, skin);
    std::size_t longest = 0;
    for (std::size_t i = 0; i < s0.size(); ++i) {
      longest = std::max<std::size_t>(longest, s0.list.row_start[i + 1] - s0.list.row_start[i]);
      longest = std::max<std::size_t>(longest, s0.list.col_start[i + 1] - s0.list.col_start[i]);
    }
    EXPECT_GT(longest, skin > 1.0 ? 8u : 4u);
    for (const ContactLaw& law :
         {ContactLaw{1.0, 0.0, 0.0, 0.0, 0.0, false}, ContactLaw{1.0, 0.0, 0.0, 0.3, 0.0, false}}) {
      for (const Loops loops : vector_loops) {
        for (const bool kick : {false, true}) {
          State a = s0;
          ForceWorkspace wa;
          compute_forces(a, law, 0.1, wa, false);
          // arbitrary slot values in place of the forces: every slot counts, none is zero
          for (std::size_t q = 0; q < wa.pair_force.size(); ++q) {
            wa.pair_force[q] = std::sin(1.0 + static_cast<double>(q)) * 1e-3;
          }
          State b = a;
          wa.loops = loops;
          ForceWorkspace wb = wa;
          wb.loops = Loops::portable;
          const HalfKick hk{kick, 0.05, 0.3};
          sum_pair_forces(a, wa, hk);
          sum_pair_forces(b, wb, hk);
          std::size_t differ = 0;
          for (std::size_t i = 0; i < a.size(); ++i) {
            differ += a.fx[i] != b.fx[i] || a.fy[i] != b.fy[i] || a.torque[i] != b.torque[i] ||
                      a.vx[i] != b.vx[i] || a.vy[i] != b.vy[i] || a.omega[i] != b.omega[i];
          }
          EXPECT_EQ(differ, 0u) << "skin " << skin << " damping " << law.gamma_n << " loops "
                                << (loops == Loops::avx512 ? "AVX-512" : "AVX2");
          EXPECT_NE(a.fx[0], 0.0);
        }
      }
    }
  }
}

}  // namespace
}  // namespace granmod::dem
