#pragma once
// Velocity-Verlet time integration with rotations (I = m R^2 / 2) in a deformable periodic cell.
// One step: half kick v += dt/2 (F/m - g_b v), w += dt/2 T/I; drift x += v dt, rotation += w dt;
// cell update h -> (I + L dt) h with the centres mapped affinely (DESIGN.md section 2); list
// rebuild if needed; forces at the new positions with the half-step velocities; second half
// kick. Velocities are peculiar (relative to the affine flow L x; the -L v term of SLLOD is
// omitted, which is immaterial for the quasi-static rates used here).
//
// Cell control: an imposed velocity gradient L (any 2x2: isotropic compression diag(-r,-r),
// pure shear diag(r,-r), simple shear [[0, r],[0, 0]]), plus optionally a stress servo that sets
// the controlled components from the error of the measured stress:
//   L_ab = gain (sigma_ab - sigma*_ab) / kn,   clamped to |L_ab| <= max_rate,
// (tension positive: a stress more compressive than its target expands the cell), or an
// isotropic pressure servo L = gain (p - p*) / kn I.
#include <array>
#include <cstdint>
#include <functional>

#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/state.hpp"

namespace granmod::dem {

struct CellControl {
  core::Mat2 rate;               // imposed velocity gradient L
  bool pressure_servo = false;   // isotropic servo on the pressure (replaces the diagonal)
  double target_pressure = 0.0;  // compression positive
  bool stress_servo = false;     // per-component servo on sigma (tension positive)
  core::Mat2 target_stress;
  std::array<bool, 3> controlled{true, true, false};  // xx, yy, xy (symmetric)
  double gain = 1.0;       // rate per unit relative stress error (1/time)
  double max_rate = 1e-3;  // clamp on each servo component (1/time)

  bool servo() const { return pressure_servo || stress_servo; }
  bool deforming() const {
    return servo() || rate.xx != 0.0 || rate.xy != 0.0 || rate.yx != 0.0 || rate.yy != 0.0;
  }
};

struct DemParameters {
  ContactLaw law;
  double dt = 0.01;
  double background_damping = 0.0;   // g_b: viscous drag on peculiar and angular velocities
  double skin = 0.3;                 // Verlet skin (length)
  std::uint64_t reorder_every = 20;  // Hilbert reorder every K list builds (0: never)
  CellControl cell;
};

/// Default time step: 0.1 sqrt(m_min / kn), about 1/22 of the shortest contact duration.
double default_time_step(const State& state, double kn);

/// The servo's (or the imposed) velocity gradient for the current measured stress.
core::Mat2 cell_rate(const CellControl& control, const core::Mat2& stress, double kn);

/// Makes the list current and the forces valid for the current positions (no spring increment).
void prepare_forces(State& state, const DemParameters& params, ForceWorkspace& ws);

/// Advances one velocity-Verlet step.
void verlet_step(State& state, const DemParameters& params, ForceWorkspace& ws);

/// Applies the affine map A = I + L dt to the cell and every centre.
void deform_cell(State& state, const core::Mat2& rate, double dt);

/// Rebuilds (and periodically reorders) the list when the skin criterion asks for it.
void maintain_list(State& state, const DemParameters& params);

}  // namespace granmod::dem
