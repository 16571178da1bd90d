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

void prepare_forces(State& s, const DemParameters& p, ForceWorkspace& ws) {
  if (s.inv_mass.size() != s.size()) refresh_masses(s);
  maintain_list(s, p);
  const ForceSummary f = compute_forces(s, p.law, 0.0, ws, true);
  s.stress = f.stress_raw.sym();
}

namespace {

/// The first half kick, the drift, the affine map of the centres by A = I + L dt (the cell is
/// mapped first), the list's displacement criterion and the force loop's packed records, in one
/// pass over the particles (one barrier). Returns whether the list must be rebuilt. The same
/// arithmetic as a half kick, a drift and deform_cell one after the other.
template <bool Deforming>
bool kick_drift_deform(State& s, double h, double gb, double dt, const core::Mat2& rate,
                       ForceWorkspace& ws) {
  const core::Mat2 a = core::Mat2::identity() + dt * rate;
  if constexpr (Deforming) s.cell = core::Cell(a * s.cell.h());
  const RebuildCheck check = rebuild_check(s);
  const bool test = !check.decided;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  double *x = s.x.data(), *y = s.y.data(), *rot = s.rotation.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *om = s.omega.data();
  bool moved = false;
  ws.packed.resize(s.size());
  PackedParticle* packed = ws.packed.data();
#pragma omp parallel for schedule(static) reduction(|| : moved) if (n > kParallelThreshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    half_kick_one(s, i, h, gb);
    double xi = x[i] + dt * vx[i], yi = y[i] + dt * vy[i];
    if constexpr (Deforming) {
      const double xa = a.xx * xi + a.xy * yi;
      yi = a.yx * xi + a.yy * yi;
      xi = xa;
    }
    x[i] = xi;
    y[i] = yi;
    rot[i] += dt * om[i];
    if (test) moved = moved || check.moved(xi, yi, i);
    packed[i] = packed_particle(s, i);
  }
  ws.packed_current = true;
  return check.decided ? check.rebuild : moved;
}

/// Rebuilds (and periodically reorders) the list.
void rebuild_list(State& s, const DemParameters& p) {
  if (p.reorder_every > 0 && s.list.builds % p.reorder_every == 0) {
    s.list.skin = p.skin;
    reorder_particles(s);
  } else {
    build_list(s, p.skin);
  }
}

}  // namespace

void maintain_list(State& s, const DemParameters& p) {
  if (needs_rebuild(s)) rebuild_list(s, p);
}

void verlet_step(State& s, const DemParameters& p, ForceWorkspace& ws) {
  if (!s.forces_valid) prepare_forces(s, p, ws);
  const double dt = p.dt;
  const double gb = p.background_damping;
  s.strain_rate = cell_rate(p.cell, s.stress, p.law.kn);
  const core::Mat2& l = s.strain_rate;
  const bool deforming = l.xx != 0.0 || l.xy != 0.0 || l.yx != 0.0 || l.yy != 0.0;
  const bool rebuild = deforming ? kick_drift_deform<true>(s, 0.5 * dt, gb, dt, l, ws)
                                 : kick_drift_deform<false>(s, 0.5 * dt, gb, dt, l, ws);
  if (rebuild) {
    rebuild_list(s, p);  // wraps and may reorder the particles
    ws.packed_current = false;
  }
  const ForceSummary f =
      compute_forces(s, p.law, dt, ws, p.cell.servo(), HalfKick{true, 0.5 * dt, gb});
  if (p.cell.servo()) s.stress = f.stress_raw.sym();
  ++s.step;
  s.time += dt;
}

}  // namespace granmod::dem
