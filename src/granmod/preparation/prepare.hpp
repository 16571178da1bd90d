#pragma once
// Preparation of static packings at a requested load-bearing coordination number Gamma_lb, by
// the routes of the paper (section "DEM simulations"):
//  - frictionless (targets >= 4): "isotropic compression of a frictionless gas" to jamming
//    (Gamma_lb -> 4 from above as p -> 0) and "an additional isotropic compression" above 4.
//    The gas is compressed affinely to a trial area fraction and relaxed by FIRE at fixed cell;
//    the area fraction is then corrected by a secant step on the jamming law
//    (Gamma_lb - 4)^2 = c^2 (phi - phi_J), continuing from the last relaxed state, until
//    Gamma_lb is within the tolerance.
//  - frictional (targets below 4): "a succession of frictionless and frictional compressions":
//    a frictionless compression of the gas to phi_pre (below jamming, relaxed by FIRE), then
//    quasi-static frictional compression in small affine steps, each relaxed by FIRE with the
//    Coulomb law (springs and sliding as in dynamics), so that the packing jams with
//    Gamma_lb between 3 (large mu) and 4 (mu = 0); the step is refined by secant steps on
//    Gamma_lb(phi), backing up to the last state below the target when it overshoots. mu is
//    chosen from the target (friction_for_target) unless given, and raised automatically when
//    the packing jams above the target.
// The final state is relaxed to max |F_i| and max |T_i|/R_i below force_tolerance times the mean
// contact force (FIRE; a frictionless state below precondition_from by preconditioned FIRE,
// preconditioned_fire.hpp), velocities zero. Every loop is bounded (trials, FIRE steps); a target
// that cannot be reached returns the closest state with the reason.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "granmod/dem/equilibrium.hpp"
#include "granmod/dem/state.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::preparation {

enum class Route { automatic, frictionless, frictional };

const char* route_name(Route r);
/// "auto", "frictionless", "frictional"; throws InputError otherwise.
Route parse_route(const std::string& name);

struct PrepareProgress {
  // false: a trial has ended (its values below); true: a relaxation is under way (about once a
  // second: trial is the one being relaxed, residual and steps are current, the area fraction
  // is its own, Gamma_lb and pressure those of the last trial)
  bool relaxing = false;
  int trial = 0;
  const char* stage = "";
  double area_fraction = 0.0;
  double gamma_lb = 0.0;
  double pressure = 0.0;
  double residual = 0.0;       // max |F| / mean contact force of the last relaxation
  std::int64_t steps = 0;      // FIRE steps so far
  std::int64_t max_steps = 0;  // the budget
  double seconds = 0.0;        // wall time so far
};

struct PrepareParameters {
  double target = 4.0;  // Gamma_lb
  double tolerance = 0.02;
  Route route = Route::automatic;
  double friction = -1.0;  // mu for the frictional route; < 0: friction_for_target
  double kn = 1.0;
  double kt_over_kn = 0.5;            // tangential stiffness during frictional compression
  double start_area_fraction = -1.0;  // first trial phi (frictionless) or phi_pre (frictional)
  double force_tolerance = 5e-10;     // final equilibrium, relative to the mean contact force
  double trial_tolerance = 1e-4;      // relaxation of intermediate states (frictional route)
  // Frictionless final relaxation by Newton's method (newton_relax.hpp) before FIRE. Off by
  // default: it converges in tens of factorisations above p ~ 1e-3 kn, but near jamming
  // (Gamma_lb -> 4) its steps along the soft modes change the contact set and it rarely beats
  // FIRE's tail (docs/dem.md).
  bool newton_polish = false;
  double newton_start = 1e-4;  // the Newton polish starts below this FIRE residual
  // Frictionless relaxations to below precondition_from (the final relaxation): plain FIRE down
  // to precondition_from, then FIRE with the contact springs as mass matrix
  // (preconditioned_fire.hpp), whose tail near jamming needs 10-40x fewer steps; plain FIRE
  // again where it stalls or stagnates at the round-off floor. Off: plain FIRE throughout. The
  // trials (trial_tolerance) stay with plain FIRE: there the contacts keep changing, P is
  // refactorised every few steps, and the preconditioned relaxation is slower in wall time
  // (docs/dem.md).
  bool preconditioned = true;
  double precondition_from = 1e-4;
  // The frictionless final relaxation hands over to the compensated Newton refinement
  // (refine_equilibrium) below this FIRE residual; FIRE goes on to force_tolerance where it
  // fails, and the refinement runs once more at the end if the round-off of double centres
  // still keeps the residual above force_tolerance. 0: FIRE to force_tolerance first.
  double refine_from = 1e-6;
  double skin = 0.3;
  std::int64_t max_steps = 4'000'000;  // FIRE steps in total
  int max_trials = 60;
  std::int64_t trial_steps = 300'000;  // FIRE steps per relaxation
  // Progress file (progress_file.hpp): written at the start and at trial boundaries, at most
  // every progress_minutes (0: after every trial), removed when the preparation is over for
  // good (the target reached, or an ending a rerun would repeat). A file
  // that a preparation with the same parameters and starting packing wrote is resumed from
  // (bitwise the same result as without the interruption); one written by another preparation
  // is an InputError. Empty: none.
  std::string progress_file;
  double progress_minutes = 0.0;
  // The caller removes the progress file itself once it has stored the result (the CLI after
  // writing the packing: a failed write must not lose the preparation); else prepare_packing
  // removes it when the preparation is over for good (PrepareResult::resumable false).
  bool keep_progress_file = false;
  std::function<bool()> stop;                            // polled; true ends the run
  std::function<void(const PrepareProgress&)> progress;  // after each trial, and while relaxing
};

/// The route a preparation takes: p.route, or for automatic the frictionless route when the
/// target reaches Gamma_lb = 4 (within 3/4 of the tolerance), else the frictional one.
Route resolved_route(const PrepareParameters& p);

struct PrepareTrial {
  double area_fraction = 0.0, gamma_lb = 0.0, pressure = 0.0, friction = 0.0;
  std::int64_t steps = 0;                 // FIRE steps of this relaxation
  int newton_iterations = 0;              // factorised Newton steps of this relaxation
  std::int64_t preconditioned_steps = 0;  // of `steps`, those of preconditioned FIRE
  int factorisations = 0;                 // of its mass matrix
  double seconds = 0.0;  // wall time since the start of the preparation, at its end
  bool jammed = false;
  std::string stage;       // e.g. "frictionless compression", "final relaxation"
  double residual = 0.0;   // max |F_i| / mean contact force at its end
  std::string stopped_by;  // why its last FIRE relaxation ended (converged, stagnated, ...)
};

struct PrepareResult {
  dem::State state;  // the final (or best) state, velocities zero
  // The same as a packing, with the compensated centres of the refinement where there was one
  // (packing::Particles::x_low): write this one, not to_packing(state), whose doubles are the
  // refined centres rounded.
  packing::Packing packing;
  bool reached = false;  // |Gamma_lb - target| <= tolerance and in equilibrium
  std::string message;   // what happened (why not, when not reached)
  Route route = Route::frictionless;
  double friction = 0.0;
  dem::ContactLaw law;  // the law the final state is in equilibrium with
  dem::EquilibriumReport report;
  std::vector<PrepareTrial> trials;
  std::int64_t steps = 0;                 // FIRE steps (plain and preconditioned)
  int newton_iterations = 0;              // factorised Newton steps (frictionless route)
  int refine_iterations = 0;              // of the compensated refinement (refine_equilibrium)
  std::int64_t preconditioned_steps = 0;  // of `steps`, those of preconditioned FIRE
  int factorisations = 0;                 // of its mass matrix
  double seconds = 0.0;                   // wall time (of the earlier runs too when resumed)
  bool resumed = false;                   // went on from a progress file
  // Not reached, but a rerun with the progress file goes on: interrupted, or out of FIRE steps
  // or trials (rerun with more).
  bool resumable = false;
  std::size_t resumed_trials = 0;  // of `trials`, those the progress file held
};

/// The friction coefficient the frictional route starts from for a target Gamma_lb < 4
/// (calibrated on 1000-disk packings; docs/dem.md).
double friction_for_target(double target);

/// Prepares a packing from `start` (a gas or any packing; positions are the initial guess).
/// Throws InputError for an invalid target or parameters.
PrepareResult prepare_packing(const packing::Packing& start, const PrepareParameters& params);

}  // namespace granmod::preparation
