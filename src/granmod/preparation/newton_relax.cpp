#include "granmod/preparation/newton_relax.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>

#include "granmod/elasticity/solver.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/packing/stress.hpp"

namespace granmod::preparation {

namespace {

/// Energy, net forces and residual of the overlap springs at the current positions.
struct Evaluation {
  packing::ContactNetwork net;
  std::vector<double> fx, fy;
  std::vector<std::uint8_t> in_contact;
  double energy = 0.0;
  double mean_force = 0.0;
  // max |F_i| over the disks in contact, rattlers included (a rattler pressed by a refined
  // neighbour is out of equilibrium too) / mean_force
  double residual = 0.0;
};

Evaluation evaluate(const packing::Packing& pk, double kn) {
  Evaluation e;
  e.net = packing::find_contacts(pk);
  const std::size_t n = pk.particles.size();
  e.fx.assign(n, 0.0);
  e.fy.assign(n, 0.0);
  e.in_contact.assign(n, 0);
  double sum = 0.0;
  for (std::size_t c = 0; c < e.net.size(); ++c) {
    const double f = kn * e.net.overlap[c];  // repulsive magnitude; -f n acts on p
    e.in_contact[e.net.p[c]] = e.in_contact[e.net.q[c]] = 1;
    e.energy += 0.5 * f * e.net.overlap[c];
    sum += f;
  }
  const std::vector<core::Vec2> forces = packing::overlap_net_forces(e.net, kn);
  for (std::size_t i = 0; i < n; ++i) {
    e.fx[i] = forces[i].x;
    e.fy[i] = forces[i].y;
  }
  if (e.net.size() > 0) e.mean_force = sum / static_cast<double>(e.net.size());
  double fmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (e.in_contact[i]) fmax = std::max(fmax, std::hypot(e.fx[i], e.fy[i]));
  }
  e.residual = e.mean_force > 0.0 ? fmax / e.mean_force : 0.0;
  return e;
}

/// lower + shift s I (the Levenberg-Marquardt matrix), lower triangle, with s relative to the
/// mean |diagonal| (a disk with one contact has a negative transverse diagonal entry).
elasticity::SparseMatrix shifted(const elasticity::SparseMatrix& lower, double shift) {
  // NOLINTNEXTLINE(performance-unnecessary-copy-initialization): changed through valueRef
  elasticity::SparseMatrix a = lower;
  if (shift > 0.0 && a.outerSize() > 0) {
    double scale = 0.0;
    for (int k = 0; k < a.outerSize(); ++k) scale += std::fabs(a.coeff(k, k));
    scale *= shift / static_cast<double>(a.outerSize());
    for (int k = 0; k < a.outerSize(); ++k) {
      for (elasticity::SparseMatrix::InnerIterator it(a, k); it; ++it) {
        if (it.row() == it.col()) it.valueRef() += scale;
      }
    }
  }
  return a;
}

/// The Newton system K dx = F on the disks in contact (the first one pinned: the global
/// translation is a zero mode), K the prestressed kt = 0 stiffness, F the net forces.
struct NewtonSystem {
  elasticity::DofMap dofs;
  Eigen::VectorXd rhs;
  elasticity::LinearSystem full;  // with the geometric stiffness on the core
};

NewtonSystem newton_system(const packing::Packing& pk, const Evaluation& cur, double kn) {
  NewtonSystem sys;
  sys.dofs = elasticity::make_dof_map(cur.in_contact, false);
  std::vector<double> f0(cur.net.size());
  // Geometric stiffness on the load-bearing core only (disks with at least 3 contacts after
  // peeling): a disk with one or two repulsive contacts is unstable sideways, and its
  // negative curvature would make every step indefinite. Those disks get the springs only.
  const packing::RattlerMask core_mask = packing::remove_rattlers(cur.net, 3);
  for (std::size_t c = 0; c < f0.size(); ++c) {
    const bool in_core =
        core_mask.load_bearing[cur.net.p[c]] && core_mask.load_bearing[cur.net.q[c]];
    f0[c] = in_core ? -kn * cur.net.overlap[c] : 0.0;
  }
  sys.rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sys.dofs.size));
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    const std::int64_t ax = sys.dofs.dof(i, 0), ay = sys.dofs.dof(i, 1);
    if (ax >= 0) sys.rhs[ax] = cur.fx[i];
    if (ay >= 0) sys.rhs[ay] = cur.fy[i];
  }
  // The full Hessian where it is positive definite (quadratic convergence to a stable
  // minimum); where it is not (a disk with one or two contacts is unstable sideways, a soft
  // mode near jamming), the Hessian without the geometric term, kn n n^T per contact, which is
  // positive semidefinite and bounds the true one from above (the iteration still converges),
  // with a small shift for its zero modes (disks with one contact).
  sys.full = elasticity::assemble_system(cur.net, pk.particles,
                                         elasticity::BondedLinearLaw{kn, 0.0}, sys.dofs, f0);
  return sys;
}

/// pk moved by alpha dx (compensated; not wrapped: the steps are small, and wrapping centres
/// far outside the cell would round them by the shift vector).
packing::Packing moved(const packing::Packing& pk, const elasticity::DofMap& dofs,
                       const Eigen::VectorXd& dx, double alpha) {
  packing::Packing trial = pk;
  for (std::size_t i = 0; i < trial.particles.size(); ++i) {
    const std::int64_t ax = dofs.dof(i, 0), ay = dofs.dof(i, 1);
    if (ax < 0 && ay < 0) continue;
    trial.particles.displace(i, {ax >= 0 ? alpha * dx[ax] : 0.0, ay >= 0 ? alpha * dx[ay] : 0.0});
  }
  return trial;
}

}  // namespace

NewtonResult newton_relax(packing::Packing& pk, const NewtonOptions& o) {
  NewtonResult res;
  // Compensated centres: the forces are evaluated on branch vectors exact to ~ulp(|l|), so the
  // iteration is not stopped by the round-off of the coordinates (docs/dem.md, "Limits").
  pk.particles.add_low_parts();
  Evaluation cur = evaluate(pk, o.kn);
  const elasticity::BondedLinearLaw law{o.kn, 0.0};
  double best = cur.residual;
  int stalled = 0;
  const std::unique_ptr<elasticity::SpdSolver> solver =
      elasticity::make_solver(elasticity::SolverKind::cholmod);
  for (;;) {
    res.residual = cur.residual;
    res.energy = cur.energy;
    // No contacts, or only overlaps at the round-off of the positions (FIRE's unjammed floor).
    if (cur.net.size() == 0 || cur.mean_force < 1e-14 * o.kn) {
      res.reason = "no load-bearing contacts (unjammed)";
      return res;
    }
    if (cur.residual <= o.force_tolerance) {
      res.converged = true;
      res.reason = "converged";
      return res;
    }
    if (o.stop && o.stop()) {
      res.reason = "interrupted";
      return res;
    }
    if (res.iterations >= o.max_iterations) {
      res.reason = fmt::format("{} Newton iterations", o.max_iterations);
      return res;
    }
    const NewtonSystem sys = newton_system(pk, cur, o.kn);
    const elasticity::DofMap& dofs = sys.dofs;
    const Eigen::VectorXd& rhs = sys.rhs;
    const elasticity::LinearSystem& full = sys.full;
    std::optional<elasticity::LinearSystem> springs;
    bool accepted = false;
    double shift = 0.0;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      if (attempt == 4 && !springs) {
        springs = elasticity::assemble_system(cur.net, pk.particles, law, dofs, {});
        shift = 1e-10;
      }
      const elasticity::SparseMatrix a = shifted(springs ? springs->lower : full.lower, shift);
      solver->analyse(a);
      solver->factorise(a);
      if (solver->info() != Eigen::Success || !(solver->pivot_ratio() > 1e-15)) {
        shift = shift > 0.0 ? 100.0 * shift : 1e-10;
        continue;
      }
      ++res.iterations;
      const Eigen::VectorXd dx = solver->solve(rhs);
      const double slope = rhs.dot(dx);  // -dU along dx, > 0 for a positive definite matrix
      // Backtracking on U (Armijo); at the round-off floor U no longer resolves the change and
      // the residual decides.
      for (int halvings = 0; halvings < 20; ++halvings) {  // alpha = 1 down to 2^-19
        const double alpha = std::ldexp(1.0, -halvings);
        packing::Packing trial = moved(pk, dofs, dx, alpha);
        Evaluation next = evaluate(trial, o.kn);
        // Energy changes below ~1e-12 U are round-off of the sum (an exact equilibrium's
        // neighbourhood): there the residual must fall instead.
        const bool resolved = std::fabs(next.energy - cur.energy) > 1e-12 * cur.energy;
        const bool downhill = resolved && next.energy <= cur.energy - 1e-4 * alpha * slope;
        const bool unresolved = !resolved && next.residual < cur.residual;
        if (downhill || unresolved) {
          pk = std::move(trial);
          cur = std::move(next);
          accepted = true;
          break;
        }
      }
      if (!accepted && springs) shift *= 100.0;  // no descent along it: towards gradient steps
    }
    if (!accepted) {
      res.residual = cur.residual;
      res.at_floor = cur.residual < 1e-6;
      res.reason = res.at_floor ? "no further descent (round-off floor of the positions)"
                                : "no descent direction found";
      return res;
    }
    // Stagnation at the round-off floor: no halving of the residual in four steps.
    if (cur.residual < 0.5 * best) {
      best = cur.residual;
      stalled = 0;
    } else if (++stalled >= 20 && cur.residual >= 1e-6) {
      res.reason = "no progress in 20 Newton steps (contacts opening and closing)";
      return res;
    } else if (stalled >= 4 && cur.residual < 1e-6) {
      res.residual = cur.residual;
      res.energy = cur.energy;
      res.at_floor = true;
      res.reason = "stagnated at the round-off floor of the positions";
      return res;
    }
  }
}

RefineResult refine_equilibrium(packing::Packing& pk, const RefineOptions& o) {
  RefineResult res;
  pk.particles.add_low_parts();
  Evaluation cur = evaluate(pk, o.kn);
  res.start_residual = cur.residual;
  res.residual = cur.residual;
  if (cur.net.size() == 0 || cur.mean_force < 1e-14 * o.kn) {
    res.reason = "no load-bearing contacts (unjammed)";
    return res;
  }
  packing::Packing best = pk;
  const std::unique_ptr<elasticity::SpdSolver> solver =
      elasticity::make_solver(elasticity::SolverKind::cholmod);
  int since_best = 0;
  res.reason = fmt::format("{} iterations", o.max_iterations);
  while (res.iterations < o.max_iterations) {
    if (res.residual <= o.force_tolerance) {
      res.converged = true;
      res.reason = "converged";
      break;
    }
    if (since_best >= o.patience) {
      res.reason = fmt::format("no lower residual in {} iterations", o.patience);
      break;
    }
    if (o.stop && o.stop()) {
      res.reason = "interrupted";
      break;
    }
    const NewtonSystem sys = newton_system(pk, cur, o.kn);
    // The full Hessian, with Levenberg-Marquardt shifts where it is indefinite (a soft mode of
    // the core), then the springs only, as in newton_relax.
    // (shifts relative to the mean |diagonal|; the last two attempts use the springs only)
    constexpr std::array<double, 6> kShifts = {0.0, 1e-10, 1e-8, 1e-6, 1e-10, 1e-8};
    constexpr std::size_t kFirstSprings = 4;
    bool factorised = false;
    std::optional<elasticity::LinearSystem> springs;
    for (std::size_t attempt = 0; attempt < kShifts.size() && !factorised; ++attempt) {
      if (attempt == kFirstSprings) {
        springs = elasticity::assemble_system(cur.net, pk.particles,
                                              elasticity::BondedLinearLaw{o.kn, 0.0}, sys.dofs, {});
      }
      const elasticity::SparseMatrix a =
          shifted(springs ? springs->lower : sys.full.lower, kShifts[attempt]);
      solver->analyse(a);
      solver->factorise(a);
      factorised = solver->info() == Eigen::Success && solver->pivot_ratio() > 1e-15;
    }
    if (!factorised) {
      res.reason = "no positive definite Newton matrix";
      break;
    }
    ++res.iterations;
    const Eigen::VectorXd dx = solver->solve(sys.rhs);
    pk = moved(pk, sys.dofs, dx, 1.0);
    cur = evaluate(pk, o.kn);
    if (cur.residual < res.residual) {
      res.residual = cur.residual;
      best = pk;
      since_best = 0;
    } else {
      ++since_best;
    }
  }
  // Held to the precision the files keep (core::round_to_long_double), and measured as held.
  best.particles.round_low_parts_to_long_double();
  res.residual = evaluate(best, o.kn).residual;
  if (res.converged && res.residual > o.force_tolerance) {
    res.converged = false;
    res.reason = "converged, but above the tolerance once held to long double precision";
  }
  pk = std::move(best);
  return res;
}

}  // namespace granmod::preparation
