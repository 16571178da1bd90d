#include "granmod/dem/fire.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {

namespace {

/// Sums of K terms per item (particle or pair) over fixed chunks of items, the chunks added in
/// order: bitwise the same for any thread count. term(i, acc) adds item i's terms to acc[0..K).
constexpr std::size_t kSumChunk = 1024;

template <std::size_t K, class Term>
std::array<double, K> chunked_sums(std::size_t n, std::vector<double>& partial, Term term) {
  const std::size_t chunks = (n + kSumChunk - 1) / kSumChunk;
  partial.assign(K * chunks, 0.0);
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(static) if (static_cast <std::ptrdiff_t>(n) > kParallelThreshold)
  for (std::ptrdiff_t c = 0; c < nc; ++c) {
    std::array<double, K> acc{};
    const std::size_t begin = static_cast<std::size_t>(c) * kSumChunk;
    const std::size_t end = std::min(n, begin + kSumChunk);
    for (std::size_t i = begin; i < end; ++i) term(i, acc.data());
    for (std::size_t q = 0; q < K; ++q) partial[K * static_cast<std::size_t>(c) + q] = acc[q];
  }
  std::array<double, K> total{};
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t q = 0; q < K; ++q) total[q] += partial[K * c + q];
  }
  return total;
}

void zero_velocities(State& s) {
  std::fill(s.vx.begin(), s.vx.end(), 0.0);
  std::fill(s.vy.begin(), s.vy.end(), 0.0);
  std::fill(s.omega.begin(), s.omega.end(), 0.0);
}

}  // namespace

ForceResiduals force_residuals(const State& s, const ForceWorkspace& ws) {
  ForceResiduals r;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  double max_force = 0.0, max_torque = 0.0;  // maxima in any order are exact
#pragma omp parallel for schedule(static) \
    reduction(max                         \
              : max_force, max_torque) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    max_force = std::max(max_force, std::sqrt(s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i]));
    max_torque = std::max(max_torque, std::fabs(s.torque[i]) / s.radius[i]);
  }
  r.max_force = max_force;
  r.max_torque = max_torque;
  double force_sum = ws.contact_force_sum;
  r.contacts = ws.contacts;
  if (!ws.contact_sums_current) {  // the force loop ran without its sums
    std::vector<double> partial;
    const std::array<double, 2> sum =
        chunked_sums<2>(s.list.size(), partial, [&](std::size_t k, double* acc) {
          const double fx = ws.pair_fx(k), fy = ws.pair_fy(k);
          const double f = std::sqrt(fx * fx + fy * fy);
          acc[0] += f;
          acc[1] += f > 0.0 ? 1.0 : 0.0;  // the count, exact in a double
        });
    force_sum = sum[0];
    r.contacts = static_cast<std::size_t>(sum[1]);
  }
  r.mean_contact_force = r.contacts ? force_sum / static_cast<double>(r.contacts) : 0.0;
  return r;
}

FireResult fire_minimise(State& s, const DemParameters& params, const FireParameters& fp,
                         ForceWorkspace& ws, const std::function<bool()>& stop) {
  DemParameters p = params;
  p.law.gamma_n = 0.0;  // FIRE is the dissipation
  p.law.gamma_t = 0.0;
  p.background_damping = 0.0;
  p.cell = CellControl{};
  // fictitious masses (restored on exit)
  const std::vector<double> inv_mass = s.inv_mass, inv_inertia = s.inv_inertia;
  double mean_mass = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) mean_mass += s.mass(i) / static_cast<double>(s.size());
  if (fp.uniform_mass) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.inv_mass[i] = 1.0 / mean_mass;
      s.inv_inertia[i] = 2.0 / (mean_mass * s.radius[i] * s.radius[i]);
    }
  }
  const double dt0 =
      fp.uniform_mass ? 0.1 * std::sqrt(mean_mass / p.law.kn) : default_time_step(s, p.law.kn);
  double dt = fp.dt_start > 0.0 ? fp.dt_start : dt0;
  const double dt_max = fp.dt_max > 0.0 ? fp.dt_max : 4.0 * dt0;
  const double dt_min = fp.dt_min > 0.0 ? fp.dt_min : dt / 50.0;
  const bool frictional = p.law.frictional();
  double alpha = fp.alpha_start;
  int n_pos = 0;
  zero_velocities(s);
  s.strain_rate = core::Mat2{};
  core::Mat2 cell_v;  // symmetric L
  double total_mass = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) total_mass += s.mass(i);
  const double rho = total_mass / packing::total_particle_area(to_packing(s).particles);
  const core::Mat2 target = core::Mat2::diag(-fp.target_pressure, -fp.target_pressure);

  maintain_list(s, p);
  ForceSummary fs = compute_forces(s, p.law, 0.0, ws, true);
  s.stress = fs.stress_raw.sym();
  double last_dt = 0.0;
  FireResult res;
  const std::size_t n = s.size();
  // the records the force loop reads for this law (positions only when frictionless)
  const bool positions_only = reads_positions_only(p.law);
  double best_residual = 1e300;
  std::int64_t best_at = 0;
  std::vector<double> partial;  // chunk sums
  for (std::int64_t it = 0;; ++it) {
    // generalised cell force S (sigma* - sigma)
    const double area = s.cell.area();
    const core::Mat2 cf = area * (target - s.stress);
    if (it % fp.check_every == 0 || it >= fp.max_steps) {
      const ForceResiduals r = force_residuals(s, ws);
      res.max_force = r.max_force;
      res.max_torque = r.max_torque;
      res.mean_contact_force = r.mean_contact_force;
      res.contacts = r.contacts;
      res.steps = it;
      const core::Mat2 e = s.stress - target;
      res.stress_error =
          fp.relax_cell ? std::max({std::fabs(e.xx), std::fabs(e.yy), std::fabs(e.xy)}) : 0.0;
      if (fp.on_check) {
        fp.on_check(it, r.mean_contact_force > 0.0
                            ? std::max(r.max_force, r.max_torque) / r.mean_contact_force
                            : 0.0);
      }
      const double tol = fp.force_tolerance * r.mean_contact_force;
      const bool unjammed =
          r.max_force <= fp.absolute_force_floor && r.mean_contact_force <= fp.absolute_force_floor;
      const bool forces_ok =
          (r.contacts > 0 && r.max_force <= tol && r.max_torque <= tol) || unjammed;
      res.unjammed = unjammed;
      const bool cell_ok =
          !fp.relax_cell || res.stress_error <= fp.stress_tolerance * fp.target_pressure;
      if (forces_ok && cell_ok && it > 0) {
        res.converged = true;
        res.reason = "converged";
        break;
      }
      if (it >= fp.max_steps) {
        res.reason = "step limit reached";
        break;
      }
      const double residual = r.mean_contact_force > 0.0 ? r.max_force / r.mean_contact_force : 0.0;
      const std::int64_t window = residual < fp.floor_residual
                                      ? std::min(fp.stagnation_steps, fp.floor_stagnation_steps)
                                      : fp.stagnation_steps;
      if (residual < 0.9 * best_residual) {
        best_residual = residual;
        best_at = it;
      } else if (it - best_at > window) {
        // Far above the floor (a plateau of the slow modes near jamming) it is not the floor.
        constexpr double kPlateauFactor = 50.0;
        res.at_floor = residual < kPlateauFactor * fp.floor_residual;
        res.reason = res.at_floor
                         ? "stagnated (round-off floor of the positions)"
                         : fmt::format("stalled at residual {:.2g} (no 10% gain in {} steps)",
                                       residual, window);
        break;
      }
      if (stop && stop()) {
        res.reason = "stopped";
        break;
      }
    }
    // One pass for the power P = F.v + T.w and the norms of the mixing. The kick
    // v' = v + dt F/m comes after the choice of dt, so |v'|^2 = |v|^2 + 2 dt (F/m).v +
    // dt^2 |F/m|^2 is assembled from sums taken before it (v = 0 after an uphill step).
    enum : std::size_t { kFv, kFf, kVv, kFmv, kFmFm, kTw, kTt, kWw, kTiw, kTiTi, kTerms };
    const std::array<double, kTerms> sums =
        chunked_sums<kTerms>(n, partial, [&](std::size_t i, double* acc) {
          const double fx = s.fx[i], fy = s.fy[i], vx = s.vx[i], vy = s.vy[i];
          const double fv = fx * vx + fy * vy, ff = fx * fx + fy * fy, m = s.inv_mass[i];
          acc[kFv] += fv;
          acc[kFf] += ff;
          acc[kVv] += vx * vx + vy * vy;
          acc[kFmv] += m * fv;
          acc[kFmFm] += m * m * ff;
          if (frictional) {
            const double t = s.torque[i], w = s.omega[i], j = s.inv_inertia[i];
            acc[kTw] += t * w;
            acc[kTt] += t * t;
            acc[kWw] += w * w;
            acc[kTiw] += j * t * w;
            acc[kTiTi] += j * j * t * t;
          }
        });
    double power = sums[kFv] + sums[kTw];
    if (fp.relax_cell) power += cf.xx * cell_v.xx + cf.yy * cell_v.yy + 2.0 * cf.xy * cell_v.xy;
    const bool uphill = !(power > 0.0);
    if (!uphill) {
      if (++n_pos > fp.n_min) {
        dt = std::min(dt * fp.f_inc, dt_max);
        alpha *= fp.f_alpha;
      }
    } else {
      n_pos = 0;
      dt = std::max(dt * fp.f_dec, dt_min);
      alpha = fp.alpha_start;
      cell_v = core::Mat2{};
    }
    const double ff = sums[kFf], tt = sums[kTt];  // squared norms of F and T
    // of the kicked velocities (uphill: of dt F/m alone); >= 0 up to round-off
    const double vv =
        std::max(0.0, (uphill ? 0.0 : sums[kVv] + 2.0 * dt * sums[kFmv]) + dt * dt * sums[kFmFm]);
    const double ww =
        std::max(0.0, (uphill ? 0.0 : sums[kWw] + 2.0 * dt * sums[kTiw]) + dt * dt * sums[kTiTi]);
    // after an uphill step: a half back-step (frictionless only: springs and positions of a
    // frictional state stay consistent) and the velocities zeroed; then the kick, the mixing
    // v <- (1 - alpha) v + alpha |v| F / |F| block by block, the drift and, at fixed cell, the
    // list's displacement test and the force loop's packed records (one pass)
    const double back = uphill && !frictional ? -0.5 * last_dt : 0.0;
    const double keep_old = uphill ? 0.0 : 1.0;
    const double cv = ff > 0.0 ? alpha * std::sqrt(vv / ff) : 0.0;
    const double keep_v = ff > 0.0 ? 1.0 - alpha : 1.0;
    const double cw = tt > 0.0 ? alpha * std::sqrt(ww / tt) : 0.0;
    const double keep_w = tt > 0.0 ? 1.0 - alpha : 1.0;
    const bool fixed_cell = !fp.relax_cell;
    const RebuildCheck check = rebuild_check(s);
    const bool test = fixed_cell && !check.decided;
    bool moved = false;
    if (positions_only) {
      ws.positions.resize(n);
    } else {
      ws.packed.resize(n);
    }
    PackedParticle* packed = ws.packed.data();
    PackedPosition* positions = ws.positions.data();
    const auto ni = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(|| : moved) if (ni > kParallelThreshold)
    for (std::ptrdiff_t ii = 0; ii < ni; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double vx = keep_old * s.vx[i] + dt * s.fx[i] * s.inv_mass[i];
      const double vy = keep_old * s.vy[i] + dt * s.fy[i] * s.inv_mass[i];
      s.x[i] += back * s.vx[i];
      s.y[i] += back * s.vy[i];
      s.vx[i] = keep_v * vx + cv * s.fx[i];
      s.vy[i] = keep_v * vy + cv * s.fy[i];
      s.x[i] += dt * s.vx[i];
      s.y[i] += dt * s.vy[i];
      if (frictional) {
        const double w = keep_old * s.omega[i] + dt * s.torque[i] * s.inv_inertia[i];
        s.omega[i] = keep_w * w + cw * s.torque[i];
        s.rotation[i] += dt * s.omega[i];
      }
      if (fixed_cell) {
        if (test) moved = moved || check.moved(s.x[i], s.y[i], i);
        if (positions_only) {
          positions[i] = packed_position(s, i);
        } else {
          packed[i] = packed_particle(s, i);
        }
      }
    }
    if (fp.relax_cell) {
      const double w = fp.cell_mass_factor * rho * area * area;
      cell_v.xx += dt * cf.xx / w;
      cell_v.yy += dt * cf.yy / w;
      cell_v.xy += dt * cf.xy / w;
      const double lim = fp.max_cell_strain_step / dt;
      cell_v.xx = std::clamp(cell_v.xx, -lim, lim);
      cell_v.yy = std::clamp(cell_v.yy, -lim, lim);
      cell_v.xy = std::clamp(cell_v.xy, -lim, lim);
      cell_v.yx = cell_v.xy;
      const double fnorm = std::sqrt(cf.xx * cf.xx + cf.yy * cf.yy + 2.0 * cf.xy * cf.xy);
      const double vnorm =
          std::sqrt(cell_v.xx * cell_v.xx + cell_v.yy * cell_v.yy + 2.0 * cell_v.xy * cell_v.xy);
      if (fnorm > 0.0) {
        const double c = alpha * vnorm / fnorm;
        cell_v.xx = (1.0 - alpha) * cell_v.xx + c * cf.xx;
        cell_v.yy = (1.0 - alpha) * cell_v.yy + c * cf.yy;
        cell_v.xy = (1.0 - alpha) * cell_v.xy + c * cf.xy;
        cell_v.yx = cell_v.xy;
      }
    }
    if (fixed_cell) {
      s.strain_rate = core::Mat2{};
      const bool rebuild = check.decided ? check.rebuild : moved;
      if (rebuild) maintain_list(s, p);  // wraps and may reorder the particles
      ws.positions_current = positions_only && !rebuild;
      ws.packed_current = !positions_only && !rebuild;
    } else {
      s.strain_rate = cell_v;
      deform_cell(s, s.strain_rate, dt);
      maintain_list(s, p);
      ws.packed_current = false;
    }
    fs = compute_forces(s, p.law, dt, ws, true);
    s.stress = fs.stress_raw.sym();
    last_dt = dt;
  }
  zero_velocities(s);
  s.strain_rate = core::Mat2{};
  s.inv_mass = inv_mass;
  s.inv_inertia = inv_inertia;
  return res;
}

}  // namespace granmod::dem
