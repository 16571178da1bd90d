// Newton's method for the static equilibrium of frictionless overlap springs (newton_relax.hpp)
// against an independent method (FIRE dynamics) and analytic cases.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/dem/equilibrium.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/lattice.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/preparation/newton_relax.hpp"
#include "jammed_state.hpp"

namespace granmod::preparation {
namespace {

using fixtures::jammed_state;
using fixtures::positions_by_id;

TEST(NewtonRelax, ReachesTheMinimumFireReaches) {
  // From the same 1e-3 state, Newton (a few factorisations) and FIRE (long dynamics) must end
  // in the same static state: same positions, same contacts.
  const dem::State start = jammed_state(1e-3, 11);
  packing::Packing by_newton = dem::to_packing(start);
  NewtonOptions o;
  o.force_tolerance = 1e-11;
  const NewtonResult nr = newton_relax(by_newton, o);
  ASSERT_TRUE(nr.converged) << nr.reason << " residual " << nr.residual;
  EXPECT_LT(nr.iterations, 40);

  dem::State s = start;
  dem::DemParameters params;
  dem::FireParameters fire;
  fire.force_tolerance = 1e-11;
  fire.max_steps = 4'000'000;
  dem::ForceWorkspace ws;
  ASSERT_TRUE(dem::fire_minimise(s, params, fire, ws).converged);
  const packing::Packing by_fire = dem::to_packing(s);

  // Rattlers are free (FIRE lets them coast, Newton leaves them): compare the load-bearing
  // disks (the frictionless rule, at least 3 contacts) and their network.
  const packing::ContactNetwork net_n = packing::find_contacts(by_newton);
  const packing::ContactNetwork net_f = packing::find_contacts(by_fire);
  const packing::RattlerMask mask_n = packing::remove_rattlers(net_n, 3);
  const packing::RattlerMask mask_f = packing::remove_rattlers(net_f, 3);
  // The global translation is a zero mode (FIRE drifts along it): compare after removing the
  // mean displacement.
  const auto by_id = positions_by_id(by_fire);
  std::vector<core::Vec2> d;
  core::Vec2 mean{0.0, 0.0};
  for (std::size_t i = 0; i < by_newton.particles.size(); ++i) {
    if (!mask_n.load_bearing[i]) continue;
    const core::Vec2 x{by_newton.particles.x[i], by_newton.particles.y[i]};
    d.push_back(by_newton.cell.minimum_image(by_id.at(by_newton.particles.id[i]) - x).d);
    mean = mean + d.back();
  }
  ASSERT_GT(d.size(), 300u);
  mean = (1.0 / static_cast<double>(d.size())) * mean;
  double worst = 0.0;
  for (const core::Vec2& di : d) worst = std::max(worst, core::norm(di - mean));
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(packing::load_bearing_network(net_n, mask_n).size(),
            packing::load_bearing_network(net_f, mask_f).size());

  // The DEM layer's own residual of the Newton state (load-bearing disks, its force loop).
  dem::State check = dem::state_from_packing(by_newton);
  dem::ForceWorkspace ws2;
  dem::prepare_forces(check, params, ws2);
  const dem::EquilibriumReport rep = dem::equilibrium_report(check, params.law, ws2);
  EXPECT_LT(rep.max_force_ratio, 1e-10);
  EXPECT_GT(rep.pressure, 0.0);
}

TEST(NewtonRelax, StaticLatticeNeedsNoStep) {
  // A uniformly compressed triangular lattice is in equilibrium by symmetry.
  packing::Packing pk = packing::triangular_lattice(8, 8, 1.0, 0.01);
  const NewtonResult r = newton_relax(pk, NewtonOptions{});
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT(r.residual, 1e-12);
}

TEST(NewtonRelax, SeparatesAnOverlappingPairInOneStep) {
  // Two disks overlapping by 0.1: the spring is linear in the separation, so one full Newton
  // step removes the overlap exactly and no contact is left.
  packing::Packing pk;
  pk.cell = core::Cell::rectangle(10.0, 10.0);
  pk.particles.push_back(1, 0.5, 3.0, 5.0);
  pk.particles.push_back(2, 0.5, 3.9, 5.0);
  const NewtonResult r = newton_relax(pk, NewtonOptions{});
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.iterations, 3);
  EXPECT_NEAR(pk.particles.x[1] - pk.particles.x[0], 1.0, 1e-14);
  EXPECT_EQ(pk.particles.x[0], 3.0);  // the pinned disk (global translation)
  EXPECT_EQ(pk.particles.y[1], 5.0);
  EXPECT_NE(r.reason.find("unjammed"), std::string::npos) << r.reason;
}

/// max |F_i| over load-bearing disks / mean contact force of the centres as they are (with
/// their low parts if any): refine_equilibrium's own measurement, no step taken.
double residual_of(const packing::Packing& pk) {
  packing::Packing copy = pk;
  RefineOptions o;
  o.max_iterations = 0;
  return refine_equilibrium(copy, o).start_residual;
}

TEST(RefineEquilibrium, GoesBelowTheRoundOffOfDoubleCentres) {
  // A jammed packing moved to |x| ~ 1e6, where a double centre has ulp 1.2e-10: rounded there,
  // no double state is static below ~1e-7 of the mean contact force. The compensated Newton
  // steps (centres held to long double, ulp 1.1e-13 there) get below 1e-10 all the same, and
  // the centres rounded to doubles read far more.
  const dem::State start = jammed_state(1e-10, 12);
  packing::Packing pk = dem::to_packing(start);
  const double near_residual = residual_of(pk);
  ASSERT_LT(near_residual, 1e-9);
  for (std::size_t i = 0; i < pk.particles.size(); ++i)
    pk.particles.displace(i, {1e6 + 0.3, 1e6 - 0.7});
  const double far_residual = residual_of(pk);
  EXPECT_GT(far_residual, 1e-8) << "the translation must make the round-off visible";

  RefineOptions o;
  o.force_tolerance = 1e-11;
  const RefineResult r = refine_equilibrium(pk, o);
  EXPECT_EQ(r.start_residual, far_residual);
  EXPECT_LT(r.residual, 1e-10) << r.reason;
  EXPECT_GE(r.iterations, 1);
  EXPECT_LT(r.iterations, 20);
  ASSERT_TRUE(pk.particles.has_low_parts());
  EXPECT_NEAR(residual_of(pk), r.residual, 1e-3 * r.residual);  // what is kept is what it says
  packing::Packing rounded = pk;
  rounded.particles.clear_low_parts();
  EXPECT_GT(residual_of(rounded), 100.0 * r.residual);

  // The same static state as the one near the origin: the contacts and their overlaps agree.
  const packing::ContactNetwork a = packing::find_contacts(dem::to_packing(start));
  const packing::ContactNetwork b = packing::find_contacts(pk);
  ASSERT_EQ(a.size(), b.size());
  double mean = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) mean += a.overlap[c] / double(a.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    ASSERT_EQ(a.p[c], b.p[c]);
    ASSERT_EQ(a.q[c], b.q[c]);
    EXPECT_NEAR(a.overlap[c], b.overlap[c], 1e-8 * mean);
  }
}

TEST(RefineEquilibrium, KeepsAStateThatIsAlreadyStatic) {
  packing::Packing pk = packing::triangular_lattice(8, 8, 1.0, 0.01);
  const std::vector<double> x = pk.particles.x;
  const RefineResult r = refine_equilibrium(pk, RefineOptions{});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(pk.particles.x, x);
}

}  // namespace
}  // namespace granmod::preparation
