#include "granmod/elasticity/dem_moduli.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/elasticity/contact_law.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/stress.hpp"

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

// The field of a relaxed path s (strain e = eps0 * unit) against the reference ref, per unit
// strain: v = (x - (I + e) x_ref) / eps0 (a tiny displacement, taken at its minimum image),
// w = (rotation - rotation_ref) / eps0 on the load-bearing particles, mean translation removed;
// then the relative displacements and force increments of the load-bearing contacts
// (contact_law.hpp, as linear_response.cpp evaluates the exact solution).
void path_field(const dem::State& ref, const dem::State& s, const core::Mat2& unit, double eps0,
                const packing::Packing& packing, const DemModuliResult& res,
                const BondedLinearLaw& law, LoadResponse& out) {
  const std::size_t np = ref.size(), nc = res.network.size();
  const core::Mat2 a = core::Mat2::identity() + eps0 * unit;
  out.strain = unit;
  out.vx.assign(np, 0.0);
  out.vy.assign(np, 0.0);
  out.w.assign(np, 0.0);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < np; ++i) {
    if (!res.mask.load_bearing[i]) continue;
    const core::Vec2 affine = a * core::Vec2{ref.x[i], ref.y[i]};
    const core::Vec2 u = s.cell.minimum_image(core::Vec2{s.x[i], s.y[i]} - affine).d;
    out.vx[i] = u.x / eps0;
    out.vy[i] = u.y / eps0;
    out.w[i] = (s.rotation[i] - ref.rotation[i]) / eps0;
    mx += out.vx[i];
    my += out.vy[i];
  }
  const auto count = static_cast<double>(res.mask.load_bearing_particles);
  for (std::size_t i = 0; i < np; ++i) {
    if (!res.mask.load_bearing[i]) continue;
    out.vx[i] -= mx / count;
    out.vy[i] -= my / count;
  }
  for (auto* v :
       {&out.dn, &out.dt, &out.fluct_n, &out.fluct_t_u, &out.fluct_t_w, &out.fx, &out.fy}) {
    v->assign(nc, 0.0);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t p = res.network.p[c], q = res.network.q[c];
    const ContactGeometry g = contact_geometry(res.network, packing.particles, c);
    const core::Vec2 dv{out.vx[q] - out.vx[p], out.vy[q] - out.vy[p]};
    const double wsum = g.rq * out.w[q] + g.rp * out.w[p];
    const core::Vec2 du = unit * g.l + dv;
    const core::Vec2 d = BondedLinearLaw::relative(g, du, wsum);
    const double f0 = res.prestress_force.empty() ? 0.0 : res.prestress_force[c];
    const core::Vec2 f = law.force(g, d.x, d.y, f0, core::dot(du, g.t()));
    out.dn[c] = d.x;
    out.dt[c] = d.y;
    out.fluct_n[c] = core::dot(dv, g.n);
    out.fluct_t_u[c] = core::dot(dv, g.t());
    out.fluct_t_w[c] = -wsum;
    out.fx[c] = f.x;
    out.fy[c] = f.y;
  }
}

}  // namespace

DemModuliResult dem_moduli(const packing::Packing& packing, const DemModuliOptions& o) {
  if (!(o.kn > 0.0) || !(o.kt >= 0.0) || !std::isfinite(o.kn) || !std::isfinite(o.kt)) {
    throw InputError("dem moduli: kn must be positive and kt non-negative");
  }
  if (!(o.eps0 > 0.0) || !(o.eps0 < 0.1)) throw InputError("dem moduli: eps0 must lie in (0, 0.1)");
  if (!(o.force_tolerance > 0.0) || !std::isfinite(o.force_tolerance)) {
    throw InputError("dem moduli: the force tolerance must be a positive number");
  }
  if (o.max_steps < 1) throw InputError("dem moduli: max_steps must be at least 1");
  if (!(o.damping > 0.0) || !std::isfinite(o.damping)) {
    throw InputError("dem moduli: the damping must be positive");
  }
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
  // The load-bearing contacts of the prepared packing carry the per-contact field.
  const packing::ContactNetwork contacts = packing::find_contacts(packing);
  res.mask = packing::remove_rattlers(contacts, o.kt > 0.0 ? 2 : 3);
  res.network = packing::load_bearing_network(contacts, res.mask);
  // As the exact route: without a load-bearing contact there is no modulus to measure.
  if (res.network.size() == 0) {
    throw ComputeError("no load-bearing particles: the network carries no load");
  }
  if (o.prestress) {
    res.prestress_force.resize(res.network.size());
    for (std::size_t c = 0; c < res.network.size(); ++c) {
      res.prestress_force[c] = -o.kn * res.network.overlap[c];
    }
    res.prestress_imbalance = packing::overlap_force_imbalance(res.network);
  }
  if (ref.id != packing.particles.id) {
    throw ComputeError("dem moduli: the DEM state does not keep the packing's particle order");
  }
  // Damped dynamics: the real masses, velocity Verlet at the default time step, a drag
  // -m g_b v (and -I g_b w) with g_b = damping sqrt(kn / <m>).
  dem::DemParameters damped = params;
  if (o.relaxation == Relaxation::damped) {
    double mass = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) mass += ref.mass(i);
    mass /= static_cast<double>(std::max<std::size_t>(ref.size(), 1));
    damped.background_damping = o.damping * std::sqrt(o.kn / mass);
  }
  // Progress: which relaxation of how many (the reference under prestress, two paths, xy).
  DemModuliProgress progress;
  progress.paths = (o.prestress ? 1 : 0) + 2 + (o.voigt ? 1 : 0);
  progress.tolerance = o.force_tolerance;
  auto report = [&](std::int64_t steps, double residual) {
    if (!o.progress) return;
    progress.steps = steps;
    progress.residual = residual;
    o.progress(progress);
  };
  auto start_relaxation = [&](const char* name) {
    progress.path = name;
    ++progress.path_index;
  };
  if (o.progress) fire.on_check = report;
  auto relax_damped = [&](dem::State& s) {
    constexpr int kCheckEvery = 10;
    std::int64_t steps = 0;
    double r = 0.0;
    for (;;) {
      if (!s.forces_valid) dem::prepare_forces(s, damped, ws);
      const dem::ForceResiduals fr = dem::force_residuals(s, ws);
      r = fr.mean_contact_force > 0.0
              ? std::max(fr.max_force, fr.max_torque) / fr.mean_contact_force
              : 0.0;
      report(steps, r);
      if (r <= o.force_tolerance || steps >= o.max_steps) break;
      if (o.stop && o.stop()) throw ComputeError("dem moduli: stopped");
      for (int k = 0; k < kCheckEvery; ++k) dem::verlet_step(s, damped, ws);
      steps += kCheckEvery;
    }
    res.steps += steps;
    res.residual = std::max(res.residual, r);
    if (r > o.force_tolerance) {
      throw ComputeError(fmt::format(
          "dem moduli: the damped relaxation did not converge (residual {:.3g} after {} steps)", r,
          steps));
    }
  };
  auto relax = [&](dem::State& s, const char* name) {
    start_relaxation(name);
    if (o.relaxation == Relaxation::damped) {
      relax_damped(s);
      return;
    }
    const dem::FireResult fr = dem::fire_minimise(s, params, fire, ws, o.stop);
    if (fr.reason == "stopped") throw ComputeError("dem moduli: stopped");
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
  if (o.prestress) relax(ref, "reference");
  dem::prepare_forces(ref, params, ws);
  const core::Mat2 sigma0 = dem::static_stress(ref, params.law);

  const BondedLinearLaw law{o.kn, o.kt};
  auto path = [&](const char* name, const core::Mat2& unit, LoadResponse* field) {
    dem::State s = ref;
    const core::Mat2 e = o.eps0 * unit;
    add_affine_springs(s, e);
    dem::deform_cell(s, e, 1.0);
    s.forces_valid = false;
    relax(s, name);
    const core::Mat2 dsigma = (1.0 / o.eps0) * (dem::static_stress(s, params.law) - sigma0);
    if (field) {
      path_field(ref, s, unit, o.eps0, packing, res, law, *field);
      field->stress.sigma = dsigma;
      field->stress.raw = dsigma;
    }
    return dsigma;
  };
  res.stress_isotropic = path("isotropic", core::Mat2::diag(1.0, 1.0), &res.isotropic);
  res.stress_shear = path("shear", core::Mat2::diag(1.0, -1.0), &res.shear);
  res.K = (res.stress_isotropic.xx + res.stress_isotropic.yy) / 4.0;
  res.G = (res.stress_shear.xx - res.stress_shear.yy) / 4.0;
  if (o.voigt) {
    // C columns from the two paths and the xy path: E^xx = (iso + shear)/2, E^yy = (iso - shear)/2.
    const core::Mat2 cxx = 0.5 * (res.stress_isotropic + res.stress_shear);
    const core::Mat2 cyy = 0.5 * (res.stress_isotropic - res.stress_shear);
    const core::Mat2 cxy = path("xy", unit_strains()[2], nullptr);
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
