#include "granmod/dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {

double default_time_step(const State& s, double kn) {
  double mmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) mmin = std::min(mmin, s.mass(i));
  return 0.1 * std::sqrt(mmin / kn);
}

core::Mat2 cell_rate(const CellControl& c, const core::Mat2& stress, double kn) {
  core::Mat2 l = c.rate;
  const auto clamp = [&](double v) { return std::clamp(v, -c.max_rate, c.max_rate); };
  if (c.pressure_servo) {
    const double p = -0.5 * stress.trace();
    const double r = clamp(c.gain * (p - c.target_pressure) / kn);
    l.xx = r;
    l.yy = r;
  } else if (c.stress_servo) {
    if (c.controlled[0]) l.xx = clamp(c.gain * (stress.xx - c.target_stress.xx) / kn);
    if (c.controlled[1]) l.yy = clamp(c.gain * (stress.yy - c.target_stress.yy) / kn);
    if (c.controlled[2]) {
      const double r = clamp(c.gain * (0.5 * (stress.xy + stress.yx) - c.target_stress.xy) / kn);
      l.xy = r;
      l.yx = r;
    }
  }
  return l;
}

void deform_cell(State& s, const core::Mat2& rate, double dt) {
  if (rate.xx == 0.0 && rate.xy == 0.0 && rate.yx == 0.0 && rate.yy == 0.0) return;
  const core::Mat2 a = core::Mat2::identity() + dt * rate;
  s.cell = core::Cell(a * s.cell.h());
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  double* x = s.x.data();
  double* y = s.y.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double xi = x[i], yi = y[i];
    x[i] = a.xx * xi + a.xy * yi;
    y[i] = a.yx * xi + a.yy * yi;
  }
}

void maintain_list(State& s, const DemParameters& p) {
  if (!needs_rebuild(s)) return;
  if (p.reorder_every > 0 && s.list.builds % p.reorder_every == 0) {
    s.list.skin = p.skin;
    reorder_particles(s);
  } else {
    build_list(s, p.skin);
  }
}

void prepare_forces(State& s, const DemParameters& p, ForceWorkspace& ws) {
  if (s.inv_mass.size() != s.size()) refresh_masses(s);
  maintain_list(s, p);
  const ForceSummary f = compute_forces(s, p.law, 0.0, ws, true);
  s.stress = f.stress_raw.sym();
}

namespace {

/// Half kick of particle i (velocity and angular velocity, with the viscous background gb).
inline void kick_one(State& s, std::size_t i, double h, double gb) {
  s.vx[i] += h * (s.fx[i] * s.inv_mass[i] - gb * s.vx[i]);
  s.vy[i] += h * (s.fy[i] * s.inv_mass[i] - gb * s.vy[i]);
  s.omega[i] += h * (s.torque[i] * s.inv_inertia[i] - gb * s.omega[i]);
}

void half_kick(State& s, double h, double gb) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) kick_one(s, static_cast<std::size_t>(k), h, gb);
}

/// The first half kick fused with the drift (one pass over the particles, one barrier).
void kick_drift(State& s, double h, double gb, double dt) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  double *x = s.x.data(), *y = s.y.data(), *rot = s.rotation.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *om = s.omega.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    kick_one(s, i, h, gb);
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    rot[i] += dt * om[i];
  }
}

}  // namespace

void verlet_step(State& s, const DemParameters& p, ForceWorkspace& ws) {
  if (!s.forces_valid) prepare_forces(s, p, ws);
  const double dt = p.dt;
  kick_drift(s, 0.5 * dt, p.background_damping, dt);
  s.strain_rate = cell_rate(p.cell, s.stress, p.law.kn);
  deform_cell(s, s.strain_rate, dt);
  maintain_list(s, p);
  const ForceSummary f = compute_forces(s, p.law, dt, ws, p.cell.servo());
  if (p.cell.servo()) s.stress = f.stress_raw.sym();
  half_kick(s, 0.5 * dt, p.background_damping);
  ++s.step;
  s.time += dt;
}

}  // namespace granmod::dem
