#pragma once
// Static-equilibrium diagnostics and coordination statistics of a DEM state (DESIGN.md section 2:
// Gamma_all = 2 Nc / N, Gamma_lb = 2 Nc_lb / N_lb after repeated removal of rattlers with fewer
// than 2 contacts).
#include <cstddef>

#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/state.hpp"
#include "granmod/packing/geometry_stats.hpp"

namespace granmod::dem {

struct EquilibriumReport {
  packing::GeometryStats geometry;
  double pressure = 0.0;            // -tr(sigma)/2 of the contact forces, compression positive
  core::Mat2 stress;                // sym Love-Weber stress, tension positive
  double mean_contact_force = 0.0;  // mean |f| over contacts in touch
  double max_force_ratio = 0.0;     // max |F_i| over load-bearing particles / mean contact force
  double max_moment_ratio = 0.0;    // max |T_i| / R_i over load-bearing / mean contact force
  double kinetic_energy = 0.0;
  double kinetic_per_contact_energy = 0.0;  // kinetic energy / elastic contact energy
  std::size_t sliding_contacts = 0;         // contacts at the Coulomb limit (frictional)
};

/// Re-evaluates the forces at the current positions (no spring increment) and reports. The
/// rattler rule uses min_contacts (2: the kt > 0 rule of DESIGN.md).
EquilibriumReport equilibrium_report(State& state, const ContactLaw& law, ForceWorkspace& ws,
                                     int min_contacts = 2);

}  // namespace granmod::dem
