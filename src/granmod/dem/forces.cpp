#include "granmod/dem/forces.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

#include "granmod/core/error.hpp"

namespace granmod::dem {

namespace {

/// Image-shift vectors h * shift of the list's shift table.
void shift_vectors(const State& s, double* sx, double* sy) {
  for (std::size_t k = 0; k < s.list.shifts.size(); ++k) {
    const core::Vec2 v = s.cell.shift_vector(s.list.shifts[k]);
    sx[k] = v.x;
    sy[k] = v.y;
  }
}

template <bool Friction, bool Damped, bool Stress>
void pair_loop(State& s, const ContactLaw& law, double dt, ForceWorkspace& ws) {
  const VerletList& list = s.list;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  double sx[256], sy[256];
  shift_vectors(s, sx, sy);
  const std::uint32_t* row = list.row_start.data();
  const std::uint32_t* jj = list.j.data();
  const std::uint8_t* shi = list.shift_index.data();
  const double* rest = list.rest.empty() ? nullptr : list.rest.data();
  double* spring = s.list.spring.data();
  const double *x = s.x.data(), *y = s.y.data(), *rad = s.radius.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *om = s.omega.data();
  const double* im = s.inv_mass.data();
  double *pfx = ws.pair_fx.data(), *pfy = ws.pair_fy.data(), *pft = ws.pair_ft.data();
  const std::uint32_t* slot = list.col_slot.data();
  double *fxo = s.fx.data(), *fyo = s.fy.data(), *tqo = s.torque.data();
  const core::Mat2 L = s.strain_rate;
  const bool bonded = law.bonded;
  const double kn = law.kn;
  const double gn = law.gamma_n;

#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double xi = x[i], yi = y[i], ri = rad[i], vxi = vx[i], vyi = vy[i], wi = om[i];
    const double imi = im[i];
    double sxx = 0.0, sxy = 0.0, syx = 0.0, syy = 0.0;
    double ax = 0.0, ay = 0.0, at = 0.0;
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) {
      const std::uint32_t j = jj[k];
      const double dx = x[j] + sx[shi[k]] - xi;
      const double dy = y[j] + sy[shi[k]] - yi;
      const double r2 = dx * dx + dy * dy;
      const double rs = ri + rad[j];
      if (!bonded && r2 >= rs * rs) {
        spring[k] = 0.0;
        const std::uint32_t c = slot[k];
        pfx[c] = 0.0;
        pfy[c] = 0.0;
        pft[c] = 0.0;
        continue;
      }
      const double r = std::sqrt(r2);
      const double inv_r = 1.0 / r;
      const double nx = dx * inv_r, ny = dy * inv_r;
      PairInput in;
      in.overlap = rs - r;
      in.rest_overlap = rest ? rest[k] : 0.0;
      const double rvx = vx[j] - vxi + L.xx * dx + L.xy * dy;
      const double rvy = vy[j] - vyi + L.yx * dx + L.yy * dy;
      in.vn = rvx * nx + rvy * ny;
      if constexpr (Damped) in.meff = 1.0 / (imi + im[j]);
      double fn, ft = 0.0;
      if constexpr (Friction) {
        in.vt = ny * -rvx + nx * rvy - (rad[j] * om[j] + ri * wi);
        in.spring = spring[k];
        in.dt = dt;
        const PairOutput out = evaluate(law, in);
        fn = out.fn;
        ft = out.ft;
        spring[k] = out.spring;
      } else {
        fn = -kn * (in.overlap - in.rest_overlap);
        if constexpr (Damped) fn += in.meff * gn * in.vn;
      }
      const double fx = fn * nx - ft * ny;
      const double fy = fn * ny + ft * nx;
      const std::uint32_t c = slot[k];
      pfx[c] = fx;
      pfy[c] = fy;
      pft[c] = ft;
      ax += fx;
      ay += fy;
      at += ft;
      if constexpr (Stress) {
        sxx += fx * dx;
        sxy += fx * dy;
        syx += fy * dx;
        syy += fy * dy;
      }
    }
    fxo[i] = ax;
    fyo[i] = ay;
    tqo[i] = at;
    if constexpr (Stress) {
      ws.row_sxx[i] = sxx;
      ws.row_sxy[i] = sxy;
      ws.row_syx[i] = syx;
      ws.row_syy[i] = syy;
    }
  }
}

void gather(State& s, ForceWorkspace& ws) {
  const VerletList& list = s.list;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  const std::uint32_t* col = list.col_start.data();
  const double *pfx = ws.pair_fx.data(), *pfy = ws.pair_fy.data(), *pft = ws.pair_ft.data();
  double *fx = s.fx.data(), *fy = s.fy.data(), *tq = s.torque.data();
  const double* rad = s.radius.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax = fx[i], ay = fy[i], at = tq[i];  // the row sums from the pair loop
    for (std::uint32_t c = col[i]; c < col[i + 1]; ++c) {
      ax -= pfx[c];
      ay -= pfy[c];
      at += pft[c];
    }
    fx[i] = ax;
    fy[i] = ay;
    tq[i] = rad[i] * at;
  }
}

}  // namespace

ForceSummary compute_forces(State& s, const ContactLaw& law, double dt, ForceWorkspace& ws,
                            bool want_stress) {
  const std::size_t n = s.size();
  const VerletList& list = s.list;
  if (list.row_start.size() != n + 1 || list.col_start.size() != n + 1) {
    throw ComputeError("force loop: the neighbour list does not match the particles");
  }
  if (s.inv_mass.size() != n) refresh_masses(s);
  const std::size_t np = list.size();
  ws.pair_fx.resize(np);
  ws.pair_fy.resize(np);
  ws.pair_ft.resize(np);
  s.fx.resize(n);
  s.fy.resize(n);
  s.torque.resize(n);
  if (want_stress) {
    ws.row_sxx.resize(n);
    ws.row_sxy.resize(n);
    ws.row_syx.resize(n);
    ws.row_syy.resize(n);
  }
  const bool fr = law.frictional();
  const bool damped = law.gamma_n != 0.0 || (fr && law.gamma_t != 0.0);
  if (fr) {
    if (damped) {
      want_stress ? pair_loop<true, true, true>(s, law, dt, ws)
                  : pair_loop<true, true, false>(s, law, dt, ws);
    } else {
      want_stress ? pair_loop<true, false, true>(s, law, dt, ws)
                  : pair_loop<true, false, false>(s, law, dt, ws);
    }
  } else {
    if (damped) {
      want_stress ? pair_loop<false, true, true>(s, law, dt, ws)
                  : pair_loop<false, true, false>(s, law, dt, ws);
    } else {
      want_stress ? pair_loop<false, false, true>(s, law, dt, ws)
                  : pair_loop<false, false, false>(s, law, dt, ws);
    }
  }
  gather(s, ws);
  s.forces_valid = true;
  ForceSummary out;
  if (want_stress) {
    core::Mat2 sum;
    for (std::size_t i = 0; i < n; ++i) {  // fixed order: independent of the thread count
      sum.xx += ws.row_sxx[i];
      sum.xy += ws.row_sxy[i];
      sum.yx += ws.row_syx[i];
      sum.yy += ws.row_syy[i];
    }
    out.stress_raw = (1.0 / s.cell.area()) * sum;
  }
  return out;
}

double contact_energy(const State& s, const ContactLaw& law) {
  const VerletList& list = s.list;
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const double dx = s.x[j] + sv.x - s.x[i], dy = s.y[j] + sv.y - s.y[i];
      const double overlap = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy);
      if (!law.bonded && !(overlap > 0.0)) continue;
      const double d = overlap - (list.rest.empty() ? 0.0 : list.rest[k]);
      e += 0.5 * law.kn * d * d;
      if (law.frictional()) e += 0.5 * law.kt * list.spring[k] * list.spring[k];
    }
  }
  return e;
}

core::Mat2 static_stress(const State& s, const ContactLaw& law) {
  const VerletList& list = s.list;
  core::Mat2 sum;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const core::Vec2 l{s.x[j] + sv.x - s.x[i], s.y[j] + sv.y - s.y[i]};
      const double r = core::norm(l);
      const double overlap = s.radius[i] + s.radius[j] - r;
      if (!law.bonded && !(overlap > 0.0)) continue;
      const core::Vec2 nrm = l / r;
      const double fn = -law.kn * (overlap - (list.rest.empty() ? 0.0 : list.rest[k]));
      const double ft = law.frictional() ? law.kt * list.spring[k] : 0.0;
      const core::Vec2 f = fn * nrm + ft * core::perp(nrm);
      sum += core::outer(f, l);
    }
  }
  return ((1.0 / s.cell.area()) * sum).sym();
}

}  // namespace granmod::dem
