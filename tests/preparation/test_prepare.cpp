// The preparation protocols hit their Gamma_lb targets on 1000 disks, in static equilibrium.
#include <gtest/gtest.h>

#include <algorithm>

#include "granmod/core/error.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/packing/stress.hpp"
#include "granmod/preparation/prepare.hpp"

namespace granmod::preparation {
namespace {

using dem::EquilibriumReport;

/// A random gas of 1000 disks at area fraction 0.5.
packing::Packing gas(std::uint64_t seed) {
  packing::GasParameters g;
  g.particles = 1000;
  g.area_fraction = 0.5;
  g.seed = seed;
  return packing::random_gas(g);
}

PrepareResult prepare(double target, std::uint64_t seed) {
  PrepareParameters p;
  p.target = target;
  return prepare_packing(gas(seed), p);
}

void expect_target(const PrepareResult& r, double target, Route route) {
  ASSERT_TRUE(r.reached) << r.message;
  EXPECT_EQ(r.route, route);
  const EquilibriumReport& e = r.report;
  EXPECT_NEAR(e.geometry.coordination_load_bearing, target, 0.02);
  EXPECT_LT(e.max_force_ratio, 1e-9);
  EXPECT_LT(e.max_moment_ratio, 1e-9);
  EXPECT_EQ(e.kinetic_energy, 0.0);
  EXPECT_GT(e.pressure, 0.0);
  EXPECT_LT(e.geometry.coordination_all, e.geometry.coordination_load_bearing + 1e-12);
  // every relaxation is recorded with why it stopped; the last one is the accepted final state
  ASSERT_FALSE(r.trials.empty());
  for (const PrepareTrial& t : r.trials) {
    EXPECT_FALSE(t.stage.empty());
    EXPECT_FALSE(t.stopped_by.empty());
    EXPECT_GE(t.residual, 0.0);
  }
  const PrepareTrial& last = r.trials.back();
  EXPECT_TRUE(last.stage.find("final relaxation") != std::string::npos ||
              last.stage.find("refinement") != std::string::npos)
      << last.stage;
  EXPECT_NEAR(last.gamma_lb, e.geometry.coordination_load_bearing, 1e-12);
  // the packing to write is the final state (its doubles; low parts only after a refinement)
  EXPECT_EQ(r.packing.particles.x, r.state.x);
  EXPECT_TRUE(!r.packing.particles.has_low_parts() || r.refine_iterations > 0);
}

TEST(Prepare, FrictionlessJammingGivesFour) {
  // the progress: one event per trial as it ends, and (about once a second) live ones of the
  // relaxation under way, in order
  std::vector<PrepareProgress> seen;
  PrepareParameters p;
  p.target = 4.0;
  p.progress = [&](const PrepareProgress& e) { seen.push_back(e); };
  const PrepareResult r = prepare_packing(gas(5), p);
  expect_target(r, 4.0, Route::frictionless);
  EXPECT_EQ(r.friction, 0.0);
  EXPECT_LT(r.report.pressure, 1e-4);  // isostatic limit: low pressure
  int ended = 0;
  std::int64_t steps = 0;
  for (const PrepareProgress& e : seen) {
    EXPECT_EQ(e.trial, ended + 1);  // a live event is about the trial under way
    EXPECT_GE(e.steps, steps);
    steps = e.steps;
    if (!e.relaxing) ++ended;
  }
  // (the last refinement of the written packing is logged as a trial without an event)
  const auto refinements = std::count_if(r.trials.begin(), r.trials.end(), [](const auto& t) {
    return t.stage.rfind("refinement", 0) == 0;
  });
  EXPECT_EQ(ended + refinements, static_cast<std::ptrdiff_t>(r.trials.size()));
}

TEST(Prepare, NoDiskInContactIsLeftUnbalanced) {
  // The compensated refinement balances the rattlers in contact too: its ~1e-9 steps can press
  // a load-bearing disk into a rattler just clear of it. With this gas a rattler was left with
  // an overlap of 7e-10, 8e-5 of the mean contact force, when only the load-bearing disks
  // were balanced.
  const PrepareResult r = prepare(4.0, 3);
  expect_target(r, 4.0, Route::frictionless);
  ASSERT_GT(r.refine_iterations, 0);
  EXPECT_LT(packing::overlap_force_imbalance(packing::find_contacts(r.packing)), 1e-9);
}

TEST(Prepare, PreconditionedAndPlainFinalRelaxationsReachTheSameState) {
  // The trials are plain FIRE either way (the same states); the final relaxation from the
  // accepted trial is preconditioned by default and plain with preconditioned = false. Both
  // must reach the same static packing, the preconditioned one in fewer steps.
  PrepareParameters p;
  p.target = 4.0;
  const PrepareResult pre = prepare_packing(gas(5), p);
  p.preconditioned = false;
  const PrepareResult plain = prepare_packing(gas(5), p);
  expect_target(pre, 4.0, Route::frictionless);
  expect_target(plain, 4.0, Route::frictionless);
  ASSERT_EQ(pre.trials.size(), plain.trials.size());
  for (std::size_t k = 0; k + 1 < pre.trials.size(); ++k) {
    EXPECT_EQ(pre.trials[k].steps, plain.trials[k].steps);
    EXPECT_EQ(pre.trials[k].preconditioned_steps, 0);
  }
  const PrepareTrial& a = pre.trials.back();
  const PrepareTrial& b = plain.trials.back();
  // the trial state is below 1e-4 already: preconditioned FIRE from it (and a few plain steps
  // at the round-off floor, where they get lower)
  EXPECT_GT(a.preconditioned_steps, 0);
  EXPECT_GT(a.factorisations, 0);
  EXPECT_EQ(plain.preconditioned_steps, 0);
  EXPECT_LT(a.steps, b.steps) << a.steps << " with preconditioning against " << b.steps;
  EXPECT_NEAR(a.gamma_lb, b.gamma_lb, 0.005);
  EXPECT_NEAR(a.pressure, b.pressure, 1e-3 * b.pressure);
}

TEST(Prepare, CompensatedRefinementGoesBelowTheRoundOffOfDoubles) {
  // At 1000 disks near Gamma_lb = 4 double centres hold a static state to ~2-5e-10 of the mean
  // contact force (docs/dem.md, "Limits"); 1e-10 needs the compensated Newton refinement, and the
  // centres it writes (with low parts) are what holds it. By default FIRE hands over to it at
  // 1e-6 in the final relaxation; with refine_from = 0 FIRE goes to its floor first and the
  // refinement follows as a stage of its own. The same static state either way.
  PrepareParameters p;
  p.target = 4.0;
  p.force_tolerance = 1e-10;
  const PrepareResult early = prepare_packing(gas(5), p);
  p.refine_from = 0.0;
  const PrepareResult late = prepare_packing(gas(5), p);
  for (const PrepareResult* r : {&early, &late}) {
    expect_target(*r, 4.0, Route::frictionless);
    EXPECT_LE(r->report.max_force_ratio, 1e-10);
    EXPECT_GT(r->refine_iterations, 0);
    EXPECT_NE(r->message.find("compensated Newton"), std::string::npos) << r->message;
    ASSERT_TRUE(r->packing.particles.has_low_parts());
    // the doubles alone read more: the state is static only with the low parts
    dem::State rounded = r->state;
    dem::ForceWorkspace ws;
    const EquilibriumReport plain = dem::equilibrium_report(rounded, r->law, ws);
    EXPECT_GT(plain.max_force_ratio, 1.5 * r->report.max_force_ratio);
    EXPECT_NEAR(plain.geometry.coordination_load_bearing,
                r->report.geometry.coordination_load_bearing, 1e-12);
  }
  EXPECT_EQ(early.trials.back().stage, "final relaxation");
  EXPECT_NE(early.trials.back().stopped_by.find("compensated Newton"), std::string::npos);
  EXPECT_EQ(late.trials.back().stage, "refinement (compensated Newton)");
  EXPECT_LT(early.steps, late.steps);  // the FIRE tail below 1e-6 is what the hand-over saves
  EXPECT_NEAR(early.report.pressure, late.report.pressure, 1e-6 * late.report.pressure);
  EXPECT_NEAR(early.report.geometry.coordination_load_bearing,
              late.report.geometry.coordination_load_bearing, 0.003);
}

TEST(Prepare, AFailedHandOverToNewtonLeavesTheRelaxationToFire) {
  // From a FIRE state at ~1e-2 the compensated Newton steps do not converge (the contacts are
  // far from settled); plain FIRE must then go on (Newton trying again a decade further each
  // time) and the relaxation still end static.
  PrepareParameters p;
  p.target = 4.0;
  p.trial_tolerance = 1e-2;
  p.refine_from = 1e-2;
  p.precondition_from = 1e-2;
  const PrepareResult r = prepare_packing(gas(5), p);
  expect_target(r, 4.0, Route::frictionless);
  EXPECT_LE(r.report.max_force_ratio, p.force_tolerance);
  const PrepareTrial& last = r.trials.back();
  EXPECT_NE(last.stopped_by.find("compensated Newton from"), std::string::npos) << last.stopped_by;
  EXPECT_NE(last.stopped_by.find("no lower residual"), std::string::npos) << last.stopped_by;
  EXPECT_EQ(last.stopped_by.rfind("converged", 0), 0u) << last.stopped_by;  // FIRE's own ending
  EXPECT_GT(last.steps, 100);
}

TEST(Prepare, TrialToleranceSetsTheIntermediateRelaxations) {
  PrepareParameters p;
  p.target = 4.0;
  p.trial_tolerance = 1e-3;
  const PrepareResult r = prepare_packing(gas(5), p);
  expect_target(r, 4.0, Route::frictionless);
  int looser = 0;
  for (const PrepareTrial& t : r.trials) {
    if (t.stage != "frictionless compression" || t.stopped_by != "converged" || !t.jammed) continue;
    EXPECT_LE(t.residual, 1e-3);
    if (t.residual > 1e-4) ++looser;  // stopped where the default 1e-4 would have gone on
  }
  EXPECT_GT(looser, 0);
}

TEST(Prepare, FurtherCompressionGivesFive) {
  const PrepareResult r = prepare(5.0, 6);
  expect_target(r, 5.0, Route::frictionless);
  EXPECT_GT(r.report.pressure, 1e-2);
}

TEST(Prepare, NewtonPolishGivesTheSameTargetToRoundOff) {
  PrepareParameters p;
  p.target = 4.6;
  p.newton_polish = true;
  const PrepareResult r = prepare_packing(gas(6), p);
  expect_target(r, 4.6, Route::frictionless);
  EXPECT_GT(r.newton_iterations, 0);
  EXPECT_LT(r.report.max_force_ratio, 1e-10);
}

TEST(Prepare, FrictionalCompressionGivesThreePointFive) {
  const PrepareResult r = prepare(3.5, 7);
  expect_target(r, 3.5, Route::frictional);
  EXPECT_GT(r.friction, 0.0);
  // a frictionless packing cannot be below 4: the friction is doing the work
  EXPECT_LT(r.report.geometry.coordination_load_bearing, 3.6);
}

TEST(Prepare, RejectsImpossibleRequests) {
  packing::GasParameters g;
  g.particles = 50;
  const packing::Packing gas = packing::random_gas(g);
  PrepareParameters p;
  p.target = 3.5;
  p.route = Route::frictionless;
  EXPECT_THROW(prepare_packing(gas, p), InputError);
  p.target = 9.0;
  p.route = Route::automatic;
  EXPECT_THROW(prepare_packing(gas, p), InputError);
}

TEST(Prepare, ExhaustedBudgetReturnsTheBestStateAndSaysWhy) {
  packing::GasParameters g;
  g.particles = 300;
  g.seed = 3;
  PrepareParameters p;
  p.target = 4.5;
  p.max_steps = 500;
  const PrepareResult r = prepare_packing(packing::random_gas(g), p);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.message.find("budget"), std::string::npos) << r.message;
  EXPECT_LE(r.steps, 501);
  EXPECT_EQ(r.state.size(), 300u);
}

}  // namespace
}  // namespace granmod::preparation
