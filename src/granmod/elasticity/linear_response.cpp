#include "granmod/elasticity/linear_response.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <span>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/floppy.hpp"
#include "granmod/elasticity/ordering.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/stress.hpp"

namespace granmod::elasticity {

namespace {

using Clock = std::chrono::steady_clock;

// Wall clock and process CPU time since construction or the last lap().
struct Stopwatch {
  Clock::time_point wall = Clock::now();
  std::clock_t cpu = std::clock();
  std::pair<double, double> lap() {
    const Clock::time_point w = Clock::now();
    const std::clock_t c = std::clock();
    const std::pair<double, double> out{std::chrono::duration<double>(w - wall).count(),
                                        static_cast<double>(c - cpu) / CLOCKS_PER_SEC};
    wall = w;
    cpu = c;
    return out;
  }
};

struct Context {
  const packing::Packing& packing;
  const packing::ContactNetwork& net;
  const BondedLinearLaw& law;
  const DofMap& dofs;
  const std::vector<double>& f0;
  const std::vector<std::uint8_t>& load_bearing;
  packing::StressSum sigma0;  // stress of the prestress (zero without)
};

double dof_value(const Eigen::VectorXd& x, const DofMap& dofs, std::size_t p, int k) {
  const std::int64_t d = dofs.dof(p, k);
  return d >= 0 ? x[static_cast<Eigen::Index>(d)] : 0.0;
}

// Symmetric part and asymmetry of a raw stress sum (as packing::love_weber_stress reports).
packing::StressSum finish_stress(const core::Mat2& raw) {
  packing::StressSum s;
  s.raw = raw;
  s.sigma = raw.sym();
  const double frob =
      std::sqrt(s.sigma.xx * s.sigma.xx + 2.0 * s.sigma.xy * s.sigma.xy + s.sigma.yy * s.sigma.yy);
  s.asymmetry = frob > 0.0 ? 0.5 * std::abs(raw.xy - raw.yx) / frob : 0.0;
  return s;
}

// Forces, relative displacements, stress increment and residuals of the solution x under E.
// `full` keeps the per-particle and per-contact arrays; otherwise only stress and residuals.
LoadResponse evaluate(const Context& ctx, const Eigen::VectorXd& x, const core::Mat2& strain,
                      bool full) {
  const packing::ContactNetwork& net = ctx.net;
  const packing::Particles& parts = ctx.packing.particles;
  const std::size_t np = parts.size(), nc = net.size();
  const bool pre = !ctx.f0.empty();
  LoadResponse r;
  r.strain = strain;
  std::vector<double> fx(nc), fy(nc), dlx, dly;
  if (pre) {
    dlx.resize(nc);
    dly.resize(nc);
  }
  if (full) {
    r.dn.resize(nc);
    r.dt.resize(nc);
    r.fluct_n.resize(nc);
    r.fluct_t_u.resize(nc);
    r.fluct_t_w.resize(nc);
  }
  std::vector<double> sum_fx(np, 0.0), sum_fy(np, 0.0), sum_m(np, 0.0);
  double fmax = 0.0, rmax = 0.0;
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t p = net.p[c], q = net.q[c];
    const ContactGeometry g = contact_geometry(net, parts, c);
    const core::Vec2 dv{dof_value(x, ctx.dofs, q, 0) - dof_value(x, ctx.dofs, p, 0),
                        dof_value(x, ctx.dofs, q, 1) - dof_value(x, ctx.dofs, p, 1)};
    const double wsum = g.rq * dof_value(x, ctx.dofs, q, 2) + g.rp * dof_value(x, ctx.dofs, p, 2);
    const core::Vec2 du = strain * g.l + dv;
    const core::Vec2 d = BondedLinearLaw::relative(g, du, wsum);
    const double f0 = pre ? ctx.f0[c] : 0.0;
    const core::Vec2 f = ctx.law.force(g, d.x, d.y, f0, core::dot(du, g.t()));
    fx[c] = f.x;
    fy[c] = f.y;
    if (pre) {
      dlx[c] = du.x;
      dly[c] = du.y;
    }
    // Moments about the centres: lever arms R^p n and -R^q n; the normal force is central, so
    // only kt d_t contributes (also with prestress, docs/theory.md).
    const double ft = ctx.law.kt * d.y;
    sum_fx[p] += f.x;
    sum_fy[p] += f.y;
    sum_fx[q] -= f.x;
    sum_fy[q] -= f.y;
    sum_m[p] += g.rp * ft;
    sum_m[q] += g.rq * ft;
    // The scale of the residuals: the largest force, or the largest affine normal force where a
    // mechanism takes up the load and leaves (next to) no force at all.
    fmax = std::max({fmax, core::norm(f), ctx.law.kn * std::abs(core::dot(strain * g.l, g.n))});
    rmax = std::max({rmax, g.rp, g.rq});
    if (full) {
      r.dn[c] = d.x;
      r.dt[c] = d.y;
      r.fluct_n[c] = core::dot(dv, g.n);
      r.fluct_t_u[c] = core::dot(dv, g.t());
      r.fluct_t_w[c] = -wsum;
    }
  }
  double worst_f = 0.0, worst_m = 0.0;
  for (std::size_t i = 0; i < np; ++i) {
    worst_f = std::max(worst_f, std::hypot(sum_fx[i], sum_fy[i]));
    worst_m = std::max(worst_m, std::abs(sum_m[i]));
  }
  r.residual_force = fmax > 0.0 ? worst_f / fmax : 0.0;
  r.residual_moment = fmax > 0.0 ? worst_m / (fmax * rmax) : 0.0;

  const double area = ctx.packing.cell.area();
  core::Mat2 raw = packing::love_weber_stress(area, net, fx, fy).raw;
  if (pre) {
    // f0 (x) dl through the same stress sum, on a copy of the network whose branches are dl.
    packing::ContactNetwork dnet = net;
    dnet.lx = dlx;
    dnet.ly = dly;
    std::vector<double> f0x(nc), f0y(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const core::Vec2 f = ctx.f0[c] * net.normal(c);
      f0x[c] = f.x;
      f0y[c] = f.y;
    }
    raw = raw + packing::love_weber_stress(area, dnet, f0x, f0y).raw -
          strain.trace() * ctx.sigma0.raw;
  }
  r.stress = finish_stress(raw);

  if (full) {
    r.vx.assign(np, 0.0);
    r.vy.assign(np, 0.0);
    r.w.assign(np, 0.0);
    double mx = 0.0, my = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < np; ++i) {
      if (ctx.load_bearing[i]) {
        r.vx[i] = dof_value(x, ctx.dofs, i, 0);
        r.vy[i] = dof_value(x, ctx.dofs, i, 1);
        r.w[i] = dof_value(x, ctx.dofs, i, 2);
        mx += r.vx[i];
        my += r.vy[i];
        ++count;
      }
    }
    mx /= static_cast<double>(count);
    my /= static_cast<double>(count);
    for (std::size_t i = 0; i < np; ++i) {
      if (ctx.load_bearing[i]) {
        r.vx[i] -= mx;
        r.vy[i] -= my;
      }
    }
    r.fx = std::move(fx);
    r.fy = std::move(fy);
  }
  return r;
}

// The components of x along the zero modes Z, cleared: x <- x - Z Z^T x (Z orthonormal).
void clear_modes(Eigen::MatrixXd& x, const Eigen::MatrixXd& z) {
  if (z.cols()) x -= z * (z.transpose() * x);
}

// A singular stiffness (DESIGN.md section 2, mechanisms). K + s I, factorised with the symbolic
// analysis of K, gives the zero modes Z by inverse iteration and the solution of the consistent
// system K x = f by iterative refinement, x <- x + (K + s I)^-1 (f - K x), each iterate cleared
// of its components along Z: every other eigen-direction converges as s / (lambda + s).
// Without prestress f is orthogonal to Z (K = B^T k B); with prestress a load with a component on
// a zero mode has no static response, and a negative mode is an unstable state: both throw.
Eigen::MatrixXd solve_with_mechanisms(const LinearSystem& sys, const DofMap& dofs,
                                      const ModuliOptions& options, SpdSolver& solver,
                                      const std::vector<std::int64_t>& ids,
                                      FloppyReport& mechanisms, Eigen::MatrixXd& basis) {
  const double tol = options.floppy_tolerance;
  const double shift = floppy_shift(sys.lower, tol);
  SparseMatrix shifted = sys.lower;
  for (Eigen::Index j = 0; j < shifted.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(shifted, j); it; ++it) {
      if (it.row() == j) it.valueRef() += shift;  // the pattern holds every diagonal entry
    }
  }
  solver.factorise(shifted);
  if (solver.info() != Eigen::Success) {  // K + s I indefinite: a mode below -s
    FloppyReport rep = analyse_floppy_modes(sys.lower, dofs, tol);
    if (rep.negative_modes > 0) throw FloppyNetworkError(unstable_message(rep, ids), rep);
    throw ComputeError(
        fmt::format("stiffness factorisation failed ({}) but no negative mode was found",
                    solver_name(solver.kind())));
  }
  const auto solve = [&](const Eigen::MatrixXd& b) -> Eigen::MatrixXd { return solver.solve(b); };
  ZeroModes zm = find_zero_modes(sys.lower, dofs, tol, solve);
  if (zm.report.negative_modes > 0) {
    throw FloppyNetworkError(unstable_message(zm.report, ids), zm.report);
  }
  const Eigen::MatrixXd& z = zm.basis;
  if (options.prestress) {
    static const char* const load_names[3] = {"xx", "yy", "xy shear"};
    for (Eigen::Index j = 0; j < sys.loads.cols(); ++j) {
      for (Eigen::Index k = 0; k < z.cols(); ++k) {
        const double along = std::abs(z.col(k).dot(sys.loads.col(j)));
        const double scale = z.col(k).cwiseAbs().dot(sys.loads.col(j).cwiseAbs());
        if (along > 1e-6 * scale) {
          FloppyReport mode;
          mode.modes = 1;
          mode.particles = moved_particles(z.col(k), dofs, 1e-3);  // the particles it mainly moves
          throw FloppyNetworkError(
              fmt::format("the {} strain load excites a mechanism of the prestressed network "
                          "(particles {} (ids)): no static response",
                          load_names[j], mode_particle_list(mode, ids)),
              mode);
        }
      }
    }
  }
  const auto stiffness = sys.lower.selfadjointView<Eigen::Lower>();
  const double fnorm = sys.loads.norm();
  Eigen::MatrixXd x = solve(sys.loads);
  clear_modes(x, z);
  Eigen::MatrixXd r = sys.loads - stiffness * x;
  double rel = fnorm > 0.0 ? r.norm() / fnorm : 0.0;
  for (int it = 0; it < 100 && rel > 1e-15; ++it) {
    Eigen::MatrixXd next = x + solve(r);
    clear_modes(next, z);
    Eigen::MatrixXd next_r = sys.loads - stiffness * next;
    const double next_rel = next_r.norm() / fnorm;
    if (next_rel < rel) {
      x = std::move(next);
      r = std::move(next_r);
    }
    if (!(next_rel < 0.9 * rel)) break;  // at the round-off floor
    rel = next_rel;
  }
  mechanisms = std::move(zm.report);
  basis = std::move(zm.basis);
  return x;
}

// The minimum-norm solution (DESIGN.md section 2): of x + Z c, the one whose reported fields
// (v, w over the load-bearing particles, mean translation removed as evaluate() does) have the
// least Euclidean norm. With S the sums of the x and y translations over the N load-bearing
// particles (the pinned one has none), |fields|^2 = |x|^2 - (S_x^2 + S_y^2) / N, so c solves
// (Z^T Z - S_Z^T S_Z / N) c = -(Z^T x - S_Z^T S_x / N) (a pseudo-inverse for safety).
void minimum_norm(Eigen::MatrixXd& x, const Eigen::MatrixXd& z, const DofMap& dofs,
                  const packing::RattlerMask& mask) {
  if (z.cols() == 0) return;
  const auto sums = [&](const Eigen::MatrixXd& a) {
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2, a.cols());
    for (std::size_t p = 0; p < mask.load_bearing.size(); ++p) {
      for (int k = 0; k < 2; ++k) {
        const std::int64_t d = dofs.dof(p, k);
        if (d >= 0) s.row(k) += a.row(static_cast<Eigen::Index>(d));
      }
    }
    return s;
  };
  const auto count = static_cast<double>(mask.load_bearing_particles);
  const Eigen::MatrixXd sz = sums(z), sx = sums(x);
  const Eigen::MatrixXd gram = z.transpose() * z - sz.transpose() * sz / count;
  const Eigen::MatrixXd rhs = z.transpose() * x - sz.transpose() * sx / count;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (gram + gram.transpose()));
  const Eigen::VectorXd lam = eig.eigenvalues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(lam.size());
  for (Eigen::Index k = 0; k < lam.size(); ++k) {
    if (lam[k] > 1e-12 * lam.cwiseAbs().maxCoeff()) inv[k] = 1.0 / lam[k];
  }
  x -= z * (eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * rhs);
}

void check_options(const ModuliOptions& o) {
  if (!std::isfinite(o.kn) || !(o.kn > 0.0)) {
    throw InputError(fmt::format("kn must be positive and finite (got {})", o.kn));
  }
  if (!std::isfinite(o.kt) || o.kt < 0.0) {
    throw InputError(fmt::format("kt must be non-negative and finite (got {})", o.kt));
  }
  if (!(o.floppy_tolerance > 0.0) || !(o.floppy_tolerance < 1.0)) {
    throw InputError("floppy tolerance must lie in (0, 1)");
  }
}

}  // namespace

ModuliResult compute_moduli(const packing::Packing& packing,
                            const packing::ContactNetwork& contacts, const ModuliOptions& options,
                            ModuliWorkspace* workspace) {
  check_options(options);
  if (contacts.num_particles != packing.particles.size()) {
    throw InputError("contact network does not belong to this packing (particle count differs)");
  }
  Stopwatch watch;
  ModuliResult res;
  res.kn = options.kn;
  res.kt = options.kt;
  res.prestress = options.prestress;
  res.solver = options.solver;
  const bool rotations = options.kt > 0.0;
  res.mask = packing::remove_rattlers(contacts, rotations ? 2 : 3);
  res.network = packing::load_bearing_network(contacts, res.mask);
  const DofMap dofs = make_dof_map(res.mask.load_bearing, rotations);
  if (options.prestress) {
    res.prestress_force.resize(res.network.size());
    for (std::size_t c = 0; c < res.network.size(); ++c) {
      res.prestress_force[c] = -options.kn * res.network.overlap[c];
    }
    res.prestress_imbalance = packing::overlap_force_imbalance(res.network);
  }
  const BondedLinearLaw law{options.kn, options.kt};
  const LinearSystem sys =
      assemble_system(res.network, packing.particles, law, dofs, res.prestress_force);
  res.dofs = dofs.size;
  res.nonzeros = static_cast<std::size_t>(sys.lower.nonZeros());
  std::tie(res.timings.assemble_s, res.cpu_timings.assemble_s) = watch.lap();

  ModuliWorkspace local;
  ModuliWorkspace& ws = workspace ? *workspace : local;
  const bool same_solver = ws.solver && ws.kind == options.solver &&
                           ws.settings.ordering == options.solver_settings.ordering &&
                           ws.settings.supernodal == options.solver_settings.supernodal &&
                           ws.particle_graph_ordering == options.particle_graph_ordering;
  const auto outer = std::span<const int>(sys.lower.outerIndexPtr(), dofs.size + 1);
  const auto inner = std::span<const int>(sys.lower.innerIndexPtr(), res.nonzeros);
  const bool reuse =
      same_solver && std::ranges::equal(outer, ws.outer) && std::ranges::equal(inner, ws.inner);
  if (reuse) {
    ++ws.reuses;
  } else {
    ws.solver = make_solver(options.solver, options.solver_settings);
    ws.kind = options.solver;
    ws.settings = options.solver_settings;
    ws.particle_graph_ordering = options.particle_graph_ordering;
    ws.outer.assign(outer.begin(), outer.end());
    ws.inner.assign(inner.begin(), inner.end());
    std::vector<int> perm;
    if (options.solver == SolverKind::cholmod &&
        options.solver_settings.ordering == Ordering::given) {
      perm = particle_graph_ordering(res.network, dofs, options.particle_graph_ordering);
      std::tie(res.timings.ordering_s, res.cpu_timings.ordering_s) = watch.lap();
    }
    ws.solver->analyse(sys.lower, perm);
  }
  SpdSolver* const solver = ws.solver.get();
  std::tie(res.timings.analyse_s, res.cpu_timings.analyse_s) = watch.lap();
  res.timings.analyse_s += res.timings.ordering_s;
  res.cpu_timings.analyse_s += res.cpu_timings.ordering_s;
  solver->factorise(sys.lower);
  std::tie(res.timings.factorise_s, res.cpu_timings.factorise_s) = watch.lap();
  res.factor = solver->stats();
  res.pivot_ratio = solver->pivot_ratio();
  Eigen::MatrixXd x;
  if (solver->info() == Eigen::Success && res.pivot_ratio > options.floppy_tolerance) {
    x = solver->solve(sys.loads);
    std::tie(res.timings.solve_s, res.cpu_timings.solve_s) = watch.lap();
  } else {
    Eigen::MatrixXd modes;
    x = solve_with_mechanisms(sys, dofs, options, *solver, packing.particles.id, res.mechanisms,
                              modes);
    minimum_norm(x, modes, dofs, res.mask);
    std::tie(res.timings.mechanisms_s, res.cpu_timings.mechanisms_s) = watch.lap();
  }

  const Eigen::MatrixXd kx = sys.lower.selfadjointView<Eigen::Lower>() * x;
  const double bnorm = sys.loads.norm();
  res.solve_residual = bnorm > 0.0 ? (kx - sys.loads).norm() / bnorm : 0.0;
  Context ctx{packing, res.network, law, dofs, res.prestress_force, res.mask.load_bearing, {}};
  if (options.prestress) {
    std::vector<double> f0x(res.network.size()), f0y(res.network.size());
    for (std::size_t c = 0; c < res.network.size(); ++c) {
      const core::Vec2 f = res.prestress_force[c] * res.network.normal(c);
      f0x[c] = f.x;
      f0y[c] = f.y;
    }
    ctx.sigma0 = packing::love_weber_stress(packing.cell.area(), res.network, f0x, f0y);
  }
  // Three evaluations, not five: the responses are linear in (x, E), so the Voigt columns of
  // E_xx and E_yy are (isotropic +- shear) / 2 of the two full evaluations.
  res.isotropic = evaluate(ctx, x.col(0) + x.col(1), core::Mat2::diag(1.0, 1.0), true);
  res.shear = evaluate(ctx, x.col(0) - x.col(1), core::Mat2::diag(1.0, -1.0), true);
  const LoadResponse xy = evaluate(ctx, x.col(2), unit_strains()[2], false);
  const core::Mat2 cols[3] = {0.5 * (res.isotropic.stress.sigma + res.shear.stress.sigma),
                              0.5 * (res.isotropic.stress.sigma - res.shear.stress.sigma),
                              xy.stress.sigma};
  for (std::size_t s = 0; s < 3; ++s) {
    res.voigt[0][s] = cols[s].xx;
    res.voigt[1][s] = cols[s].yy;
    res.voigt[2][s] = cols[s].xy;
  }
  for (const LoadResponse* r : {&std::as_const(res.isotropic), &std::as_const(res.shear), &xy}) {
    res.residual_force = std::max(res.residual_force, r->residual_force);
    res.residual_moment = std::max(res.residual_moment, r->residual_moment);
  }
  res.K = bulk_modulus(res.voigt);
  res.G = shear_modulus(res.voigt);
  res.G_avg = shear_modulus_avg(res.voigt);
  res.anisotropy = anisotropy(res.voigt);
  res.voigt_asymmetry = voigt_asymmetry(res.voigt);
  std::tie(res.timings.post_s, res.cpu_timings.post_s) = watch.lap();
  return res;
}

ModuliResult compute_moduli(const packing::Packing& packing, const ModuliOptions& options) {
  return compute_moduli(packing, packing::find_contacts(packing), options);
}

}  // namespace granmod::elasticity
