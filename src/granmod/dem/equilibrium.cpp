#include "granmod/dem/equilibrium.hpp"

#include <algorithm>
#include <cmath>

#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"

namespace granmod::dem {

EquilibriumReport equilibrium_report(State& s, const ContactLaw& law, ForceWorkspace& ws,
                                     int min_contacts) {
  EquilibriumReport rep;
  const ForceSummary fsum = compute_forces(s, law, 0.0, ws, true);
  rep.stress = fsum.stress_raw.sym();
  s.stress = rep.stress;
  rep.pressure = -0.5 * rep.stress.trace();
  const packing::Packing pk = to_packing(s);
  const packing::ContactNetwork net = packing::find_contacts(pk);
  const packing::RattlerMask mask = packing::remove_rattlers(net, min_contacts);
  rep.geometry = packing::geometry_stats(pk, net, mask);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = s.list.row_start[i]; k < s.list.row_start[i + 1]; ++k) {
      const double f = std::sqrt(ws.pair_fx(k) * ws.pair_fx(k) + ws.pair_fy(k) * ws.pair_fy(k));
      if (f == 0.0) continue;
      sum += f;
      ++count;
    }
  }
  rep.mean_contact_force = count ? sum / static_cast<double>(count) : 0.0;
  double fmax = 0.0, tmax = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!mask.load_bearing[i]) continue;
    fmax = std::max(fmax, std::sqrt(s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i]));
    tmax = std::max(tmax, std::fabs(s.torque[i]) / s.radius[i]);
  }
  if (rep.mean_contact_force > 0.0) {
    rep.max_force_ratio = fmax / rep.mean_contact_force;
    rep.max_moment_ratio = tmax / rep.mean_contact_force;
  }
  rep.kinetic_energy = kinetic_energy(s);
  const double ec = contact_energy(s, law);
  rep.kinetic_per_contact_energy = ec > 0.0 ? rep.kinetic_energy / ec : 0.0;
  // Contacts at the Coulomb limit: |kt s| >= mu kn delta (static, no damping) up to round-off.
  if (law.frictional() && !law.bonded) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::uint32_t k = s.list.row_start[i]; k < s.list.row_start[i + 1]; ++k) {
        const std::uint32_t j = s.list.j[k];
        const core::Vec2 sv = s.cell.shift_vector(s.list.shifts[s.list.shift_index[k]]);
        const double dx = s.x[j] + sv.x - s.x[i], dy = s.y[j] + sv.y - s.y[i];
        const double overlap = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy);
        if (!(overlap > 0.0)) continue;
        if (std::fabs(law.kt * s.list.spring[k]) >= law.mu * law.kn * overlap * (1.0 - 1e-12)) {
          ++rep.sliding_contacts;
        }
      }
    }
  }
  return rep;
}

}  // namespace granmod::dem
