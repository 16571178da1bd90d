#pragma once
// FIRE energy minimisation (Bitzek et al., PRL 97, 170201 (2006)), in the FIRE 2.0 form of
// Guenole et al., Comput. Mater. Sci. 175, 109584 (2020): semi-implicit Euler, velocity mixing
// v <- (1 - alpha) v + alpha |v| F/|F| after the kick, time-step growth after N_min downhill
// steps, and on an uphill step (P = F.v < 0) a half back-step, zero velocities, dt halved.
// Translations, rotations and (optionally) the cell are the degrees of freedom; each block is
// mixed with its own norms. With a target pressure the cell is a degree of freedom (3 symmetric
// strain components, "velocity" L, mass W): the generalised force on it is S (sigma* - sigma)
// with sigma* = -p* I (the enthalpy U + p* S is minimised). The springs of a frictional state
// grow by the contact displacements like in dynamics (the back-step is skipped there, so springs
// and positions stay consistent).
//
// Converged when max_i |F_i| and max_i |T_i| / R_i are below force_tolerance times the mean
// contact force (and, with the cell, max |sigma - sigma*| below stress_tolerance times p*).
#include <cstdint>
#include <functional>
#include <string>

#include "granmod/dem/integrator.hpp"

namespace granmod::dem {

struct FireParameters {
  double dt_start = 0.0;  // 0: default_time_step
  double dt_max = 0.0;    // 0: 4 * the default time step
  double dt_min = 0.0;    // 0: dt_start / 50
  int n_min = 5;
  double f_inc = 1.1;
  double f_dec = 0.5;
  double alpha_start = 0.1;
  double f_alpha = 0.99;
  double force_tolerance = 1e-10;       // relative to the mean contact force
  double stress_tolerance = 1e-8;       // relative to the target pressure
  double absolute_force_floor = 1e-14;  // max |F| and mean contact force below: unjammed
  std::int64_t max_steps = 200000;
  // Stop when the residual has not improved by 10% for this many steps: the round-off floor of
  // the positions (|x| ulp * kn) has been reached (reason "stagnated ..."), or, above 50
  // floor_residual, a plateau of the slow modes (reason "stalled at residual ...").
  std::int64_t stagnation_steps = 30000;
  // Below this residual (the neighbourhood of the round-off floor, where the residual only
  // wanders between a few kn ulp(x) / <f>) the stagnation window is floor_stagnation_steps.
  double floor_residual = 2e-8;
  std::int64_t floor_stagnation_steps = 5000;
  int check_every = 10;
  // Fictitious masses: FIRE only needs a descent dynamics, so every particle gets the mean
  // mass (inertia mean mass * R^2 / 2), which lets small particles take the same large steps.
  bool uniform_mass = true;
  // (step, max(max |F|, max |T|/R) / mean contact force; 0 without contact forces)
  std::function<void(std::int64_t, double)> on_check;
  // cell as a degree of freedom
  bool relax_cell = false;
  double target_pressure = 0.0;
  double cell_mass_factor = 1.0 / 40.0;  // W = factor * rho S^2
  double max_cell_strain_step = 2e-4;    // clamp on |L dt| per component
};

struct FireResult {
  bool converged = false;
  std::int64_t steps = 0;
  double max_force = 0.0;   // largest net force on a particle
  double max_torque = 0.0;  // largest |T| / R
  double mean_contact_force = 0.0;
  double stress_error = 0.0;  // max component of |sigma - sigma*| (relax_cell)
  std::size_t contacts = 0;   // pairs in touch
  bool unjammed = false;      // all forces below the absolute floor: no load-bearing network
  bool at_floor = false;      // stagnated at the round-off floor of the positions
  bool diverged = false;      // the residual grew far above its best (preconditioned FIRE)
  std::string reason;         // why it stopped
};

/// Minimises from `state` (velocities are zeroed first and at the end). `stop` is polled every
/// check; returning true ends the minimisation with reason "stopped".
FireResult fire_minimise(State& state, const DemParameters& params, const FireParameters& fire,
                         ForceWorkspace& ws, const std::function<bool()>& stop = {});

/// Max |F_i|, max |T_i|/R_i over all particles, mean |f| over pairs in touch, from the last
/// force evaluation.
struct ForceResiduals {
  double max_force = 0.0, max_torque = 0.0, mean_contact_force = 0.0;
  std::size_t contacts = 0;
};
ForceResiduals force_residuals(const State& state, const ForceWorkspace& ws);

}  // namespace granmod::dem
