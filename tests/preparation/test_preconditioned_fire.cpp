// FIRE with the contact springs as mass matrix (preconditioned_fire.hpp) against plain FIRE
// (an independent relaxation of the same energy): the same static state, in far fewer steps.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/core/error.hpp"
#include "granmod/dem/equilibrium.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/preparation/preconditioned_fire.hpp"
#include "jammed_state.hpp"

namespace granmod::preparation {
namespace {

using fixtures::jammed_state;
using fixtures::positions_by_id;

struct Relaxed {
  dem::State state;
  dem::FireResult result;
};

Relaxed by_plain_fire(dem::State s, double tolerance) {
  dem::DemParameters params;
  dem::FireParameters fire;
  fire.force_tolerance = tolerance;
  fire.max_steps = 4'000'000;
  dem::ForceWorkspace ws;
  dem::FireResult r = dem::fire_minimise(s, params, fire, ws);
  return {std::move(s), r};
}

Relaxed by_preconditioned_fire(dem::State s, double tolerance) {
  dem::DemParameters params;
  PreconditionedFireParameters fire;
  fire.force_tolerance = tolerance;
  dem::ForceWorkspace ws;
  int factorisations = 0;
  dem::FireResult r = preconditioned_fire(s, params, fire, ws, {}, &factorisations);
  EXPECT_GT(factorisations, 0);
  return {std::move(s), r};
}

/// Largest distance between the load-bearing disks of a and b (by id), after removing the mean
/// displacement (the global translation is a zero mode).
double largest_distance(const packing::Packing& a, const packing::Packing& b) {
  const packing::ContactNetwork net = packing::find_contacts(a);
  const packing::RattlerMask mask = packing::remove_rattlers(net, 3);
  const auto by_id = positions_by_id(b);
  std::vector<core::Vec2> d;
  core::Vec2 mean{0.0, 0.0};
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    if (!mask.load_bearing[i]) continue;
    const core::Vec2 x{a.particles.x[i], a.particles.y[i]};
    d.push_back(a.cell.minimum_image(by_id.at(a.particles.id[i]) - x).d);
    mean = mean + d.back();
  }
  EXPECT_GT(d.size(), a.particles.size() / 2);
  mean = (1.0 / static_cast<double>(d.size())) * mean;
  double worst = 0.0;
  for (const core::Vec2& di : d) worst = std::max(worst, core::norm(di - mean));
  return worst;
}

double residual_of(const packing::Packing& pk) {
  dem::State check = dem::state_from_packing(pk);
  dem::DemParameters params;
  dem::ForceWorkspace ws;
  dem::prepare_forces(check, params, ws);
  return dem::equilibrium_report(check, params.law, ws).max_force_ratio;
}

TEST(PreconditionedFire, ReachesTheMinimumPlainFireReaches) {
  // From the same 1e-3 state both relaxations must end in the same static state.
  const dem::State start = jammed_state(1e-3, 11);
  const Relaxed pre = by_preconditioned_fire(start, 1e-11);
  ASSERT_TRUE(pre.result.converged) << pre.result.reason;
  const Relaxed plain = by_plain_fire(start, 1e-11);
  ASSERT_TRUE(plain.result.converged) << plain.result.reason;
  const packing::Packing a = dem::to_packing(pre.state), b = dem::to_packing(plain.state);
  EXPECT_LT(largest_distance(a, b), 1e-7);
  // the DEM layer's own residual of the preconditioned state (a fresh force evaluation)
  EXPECT_LT(residual_of(a), 1e-10);
  for (double v : pre.state.vx) EXPECT_EQ(v, 0.0);
}

TEST(PreconditionedFire, NearJammingNeedsFarFewerSteps) {
  // 1000 disks just above jamming (p ~ 1e-4 kn), perturbed out of equilibrium by a small
  // isotropic compression: the soft modes make plain FIRE slow (kappa ~ kn / p), while the
  // spectrum of P^-1 H stays within (0, 1]. Step counts are deterministic.
  dem::State start = jammed_state(1e-9, 3, 1000, 0.845);
  dem::deform_cell(start, core::Mat2::diag(-2e-5, -2e-5), 1.0);
  const Relaxed pre = by_preconditioned_fire(start, 1e-10);
  ASSERT_TRUE(pre.result.converged) << pre.result.reason;
  const Relaxed plain = by_plain_fire(start, 1e-10);
  ASSERT_TRUE(plain.result.converged) << plain.result.reason;
  EXPECT_LT(pre.result.steps * 4, plain.result.steps)
      << pre.result.steps << " preconditioned against " << plain.result.steps << " plain";
  const packing::Packing a = dem::to_packing(pre.state), b = dem::to_packing(plain.state);
  EXPECT_LT(largest_distance(a, b), 1e-6);
}

TEST(PreconditionedFire, UnjammedGasEndsAtOnce) {
  // No contacts: nothing to relax (converged as unjammed, like plain FIRE).
  packing::GasParameters g;
  g.particles = 200;
  g.area_fraction = 0.3;
  const dem::State s = dem::state_from_packing(packing::random_gas(g));
  const Relaxed r = by_preconditioned_fire(s, 1e-10);
  EXPECT_TRUE(r.result.converged);
  EXPECT_TRUE(r.result.unjammed);
  EXPECT_EQ(r.result.steps, 0);
}

TEST(PreconditionedFire, ReportsADivergence) {
  // With a divergence factor of 1 any rise of the residual above its best counts: the run ends
  // there, flagged, so that the caller can go back to the state it started from.
  dem::State s = jammed_state(1e-3, 4);
  dem::deform_cell(s, core::Mat2::diag(-1e-3, -1e-3), 1.0);
  dem::DemParameters params;
  PreconditionedFireParameters fire;
  fire.force_tolerance = 1e-12;
  fire.divergence_factor = 1.0;
  dem::ForceWorkspace ws;
  const dem::FireResult r = preconditioned_fire(s, params, fire, ws);
  EXPECT_TRUE(r.diverged) << r.reason;
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.reason.rfind("diverged", 0), 0u) << r.reason;
  // the default factor (1e4) does not stop the same relaxation
  dem::State t = jammed_state(1e-3, 4);
  dem::deform_cell(t, core::Mat2::diag(-1e-3, -1e-3), 1.0);
  const dem::FireResult q = preconditioned_fire(t, params, PreconditionedFireParameters{}, ws);
  EXPECT_FALSE(q.diverged) << q.reason;
}

TEST(PreconditionedFire, RejectsAFrictionalLaw) {
  dem::State s = jammed_state(1e-3, 2);
  dem::DemParameters params;
  params.law.kt = 0.5;
  params.law.mu = 0.3;
  dem::ForceWorkspace ws;
  EXPECT_THROW(preconditioned_fire(s, params, PreconditionedFireParameters{}, ws), ComputeError);
}

}  // namespace
}  // namespace granmod::preparation
