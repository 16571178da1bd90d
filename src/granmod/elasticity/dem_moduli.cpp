#include "granmod/elasticity/dem_moduli.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/elasticity/stiffness.hpp"

namespace granmod::elasticity {

namespace {

// The affine tangential displacement of every bond under the map I + E (first order).
void add_affine_springs(dem::State& s, const core::Mat2& strain) {
  dem::VerletList& list = s.list;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t q = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const core::Vec2 l{s.x[q] + sv.x - s.x[i], s.y[q] + sv.y - s.y[i]};
      const core::Vec2 t = core::perp(l / core::norm(l));
      list.spring[k] += core::dot(t, strain * l);
    }
  }
}

}  // namespace

DemModuliResult dem_moduli(const packing::Packing& packing, const DemModuliOptions& o) {
  if (!(o.kn > 0.0) || !(o.kt >= 0.0) || !std::isfinite(o.kn) || !std::isfinite(o.kt)) {
    throw InputError("dem moduli: kn must be positive and kt non-negative");
  }
  if (!(o.eps0 > 0.0) || !(o.eps0 < 0.1)) throw InputError("dem moduli: eps0 must lie in (0, 0.1)");
  const auto t0 = std::chrono::steady_clock::now();
  dem::State ref = dem::state_from_packing(packing);
  dem::DemParameters params;
  params.law.kn = o.kn;
  params.law.kt = o.kt;
  params.law.bonded = true;
  params.dt = dem::default_time_step(ref, o.kn);
  params.reorder_every = 0;
  dem::build_list(ref, 0.0);
  dem::freeze_bonds(ref, o.prestress);
  dem::ForceWorkspace ws;
  dem::FireParameters fire;
  fire.force_tolerance = o.force_tolerance;
  fire.max_steps = o.max_steps;
  DemModuliResult res;
  res.converged = true;
  auto relax = [&](dem::State& s) {
    const dem::FireResult fr = dem::fire_minimise(s, params, fire, ws);
    res.steps += fr.steps;
    const double r = fr.mean_contact_force > 0.0 ? fr.max_force / fr.mean_contact_force : 0.0;
    res.residual = std::max(res.residual, r);
    if (!fr.converged) {
      throw ComputeError(fmt::format(
          "dem moduli: the bonded relaxation did not converge ({}; residual {:.3g} after {} "
          "steps)",
          fr.reason, r, fr.steps));
    }
  };
  // The reference: the prepared state, relaxed with its bonds (already static without
  // prestress, where every bond is at rest).
  if (o.prestress) relax(ref);
  dem::prepare_forces(ref, params, ws);
  const core::Mat2 sigma0 = dem::static_stress(ref, params.law);

  auto path = [&](const core::Mat2& unit) {
    dem::State s = ref;
    const core::Mat2 e = o.eps0 * unit;
    add_affine_springs(s, e);
    dem::deform_cell(s, e, 1.0);
    s.forces_valid = false;
    relax(s);
    return (1.0 / o.eps0) * (dem::static_stress(s, params.law) - sigma0);
  };
  res.stress_isotropic = path(core::Mat2::diag(1.0, 1.0));
  res.stress_shear = path(core::Mat2::diag(1.0, -1.0));
  res.K = (res.stress_isotropic.xx + res.stress_isotropic.yy) / 4.0;
  res.G = (res.stress_shear.xx - res.stress_shear.yy) / 4.0;
  if (o.voigt) {
    // C columns from the two paths and the xy path: E^xx = (iso + shear)/2, E^yy = (iso - shear)/2.
    const core::Mat2 cxx = 0.5 * (res.stress_isotropic + res.stress_shear);
    const core::Mat2 cyy = 0.5 * (res.stress_isotropic - res.stress_shear);
    const core::Mat2 cxy = path(unit_strains()[2]);
    const core::Mat2 cols[3] = {cxx, cyy, cxy};
    for (std::size_t s = 0; s < 3; ++s) {
      res.voigt[0][s] = cols[s].xx;
      res.voigt[1][s] = cols[s].yy;
      res.voigt[2][s] = cols[s].xy;
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace granmod::elasticity
