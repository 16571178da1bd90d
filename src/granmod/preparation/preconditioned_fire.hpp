#pragma once
// FIRE with the stiffness of the contact springs as its mass matrix (preconditioned FIRE, in
// the spirit of Packwood et al., J. Chem. Phys. 144, 164109 (2016)), for frictionless states at
// fixed cell. The descent dynamics is P v' = F (P symmetric positive definite) with the FIRE 2.0
// rules of dem/fire.hpp: semi-implicit Euler, mixing v <- (1 - alpha) v + alpha |v|_P z / |z|_P
// with z = P^-1 F, dt growth after n_min downhill steps, a half back-step on P = F.v < 0.
//
// P = sum kn n n^T over the pairs in contact or closer than gap_factor mean overlaps (the
// kt = 0 bonded stiffness of the elasticity layer, elasticity/stiffness.hpp), plus kn I on the
// disks outside the load-bearing core (fewer than 3 contacts after peeling) and a small shift
// (the global translation). Near jamming the Hessian H = sum kn n n^T - (f/|l|) t t^T has a
// condition number of ~1e6-1e7 (soft modes, long shear waves of a vanishing modulus), so plain
// FIRE needs ~3,000 steps per decade of residual at 10,000 disks and ~27,000 at 50,000; while P
// has a spring on every contact, eig(P^-1 H) lies in (0, 1] and the tail needs hundreds of
// steps (docs/dem.md, "Preconditioned FIRE"). Each step costs one sparse solve with P
// (CHOLMOD); P is refactorised every refresh_every steps, after every list rebuild, and when a
// contact forms that P has no spring for.
#include <cstdint>
#include <functional>

#include "granmod/dem/fire.hpp"

namespace granmod::preparation {

struct PreconditionedFireParameters {
  double force_tolerance = 1e-10;  // max |F_i| / mean contact force
  std::int64_t max_steps = 100000;
  // Stop without a 10% gain of the residual in this many steps; below floor_residual (the
  // neighbourhood of the round-off floor of the positions) after floor_stagnation_steps.
  std::int64_t stagnation_steps = 3000;
  double floor_residual = 2e-8;
  std::int64_t floor_stagnation_steps = 300;
  // Stop when the residual exceeds this multiple of the best one (P has lost track of the
  // contacts): the caller falls back to plain FIRE.
  double divergence_factor = 1e4;
  double gap_factor = 2.0;  // pairs closer than gap_factor * mean overlap are springs of P
  int refresh_every = 100;  // steps between refactorisations of P
  // ... and sooner (but not within min_refresh_interval steps) when a contact forms that P
  // does not have
  int min_refresh_interval = 5;
  double max_move_factor = 1.0;  // largest step of a disk coordinate, in mean overlaps
  double shift = 1e-6;           // kn * shift on the diagonal (the global translation)
  double dt_start = 0.1;         // in units of the P metric (eig(P^-1 H) <= 1)
  double dt_max = 1.0;
  double dt_min = 0.002;
  int n_min = 5;
  double f_inc = 1.1;
  double f_dec = 0.5;
  double alpha_start = 0.1;
  double f_alpha = 0.99;
  int check_every = 10;
  std::function<void(std::int64_t, double)> on_check;  // (step, residual)
};

/// Relaxes a frictionless state (law.kt = law.mu = 0, fixed cell) towards zero net force.
/// Velocities are zeroed at the start and at the end; `factorisations` (optional) gets the
/// number of factorisations of P. Throws ComputeError for a frictional law.
dem::FireResult preconditioned_fire(dem::State& state, const dem::DemParameters& params,
                                    const PreconditionedFireParameters& fire,
                                    dem::ForceWorkspace& ws, const std::function<bool()>& stop = {},
                                    int* factorisations = nullptr);

}  // namespace granmod::preparation
