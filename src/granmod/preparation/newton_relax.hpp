#pragma once
// Static equilibrium of a frictionless packing of overlap springs at fixed cell, by Newton's
// method on the elastic energy U = sum_c kn delta_c^2 / 2 (delta the overlap). Its Hessian is
// the prestressed stiffness of the contact network with kt = 0 (docs/theory.md section 4:
// kn n n^T + (f0/|l|) t t^T per contact, f0 = -kn delta), assembled and factorised by the
// elasticity layer (CHOLMOD), so no second copy of that physics exists. Levenberg-Marquardt
// shifts keep the steps downhill where the Hessian is indefinite (disks with one or two
// contacts, soft modes near jamming) and a backtracking line search on U globalises them.
// Contacts are found afresh at every trial point (they open and close as the disks move).
//
// FIRE needs ~1e5 steps to go from 1e-4 to 1e-9 of the mean contact force near jamming (the
// relaxation time diverges with the softest mode); Newton converges quadratically from there in
// a handful of factorisations, and to the round-off floor of the positions (docs/dem.md).
#include <functional>
#include <string>

#include "granmod/packing/particles.hpp"

namespace granmod::preparation {

struct NewtonOptions {
  double kn = 1.0;
  double force_tolerance = 5e-10;  // max |F_i| over disks in contact / mean contact force
  int max_iterations = 60;
  std::function<bool()> stop;  // polled every iteration; true ends the relaxation
};

struct NewtonResult {
  bool converged = false;  // residual <= force_tolerance
  bool at_floor = false;   // stopped improving at the round-off floor of the positions
  int iterations = 0;      // factorised Newton steps
  double residual = 0.0;   // max |F_i| / mean contact force at the end
  double energy = 0.0;     // U at the end
  std::string reason;      // why it stopped
};

/// Relaxes the positions of `packing` (the cell is kept) to a local minimum of U. Disks without
/// contacts do not move.
NewtonResult newton_relax(packing::Packing& packing, const NewtonOptions& options);

/// The last digits of a frictionless equilibrium. From a state at the round-off floor of double
/// centres (docs/dem.md, "Limits": ~1e-8 of the mean contact force at 50,000 disks near
/// Gamma_lb = 4), full Newton steps on compensated centres (packing::Particles::x_low): the
/// forces are evaluated on branch vectors exact to ~ulp(|l|), and the contacts of nearly zero
/// overlap that the steps open and close are taken as they come (a semi-smooth Newton method
/// on the piecewise quadratic energy); the iterate of lowest residual is kept. The Hessian is
/// newton_relax's.
struct RefineOptions {
  double kn = 1.0;
  double force_tolerance = 5e-10;  // max |F_i| over the disks in contact / mean contact force
  int max_iterations = 40;
  int patience = 15;  // iterations without a lower residual before it gives up
  std::function<bool()> stop;
};

struct RefineResult {
  bool converged = false;
  int iterations = 0;           // factorised Newton steps
  double start_residual = 0.0;  // residual of the compensated evaluation at the start
  double residual = 0.0;        // of the state kept
  std::string reason;
};

/// Refines `packing` in place (adds low parts to its centres; the cell is kept). The state kept
/// is never worse than the start.
RefineResult refine_equilibrium(packing::Packing& packing, const RefineOptions& options);

}  // namespace granmod::preparation
