#include "granmod/preparation/preconditioned_fire.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>

#include "granmod/core/error.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/elasticity/solver.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"

namespace granmod::preparation {

namespace {

/// P = sum kn n n^T over the near pairs + kn on the disks outside the core + kn shift,
/// factorised; unknowns (v_x, v_y) of every disk but the pinned one (the global translation).
class Preconditioner {
 public:
  Preconditioner()
      : solver_(elasticity::make_solver(
            elasticity::SolverKind::cholmod,
            elasticity::SolverSettings{elasticity::Ordering::amd, false})) {}

  /// Assembles and factorises P for the positions of `s` and the pair forces of `ws` (the last
  /// force evaluation). False when no shift makes it positive definite.
  bool build(const dem::State& s, const dem::ForceWorkspace& ws, double kn,
             const PreconditionedFireParameters& fp) {
    const std::size_t n = s.size();
    const dem::VerletList& list = s.list;
    double sum = 0.0;
    std::size_t touching = 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const double f = std::hypot(ws.pair_fx(k), ws.pair_fy(k));
      if (f > 0.0) {
        sum += f;
        ++touching;
      }
    }
    const double gap_limit =
        touching > 0 ? fp.gap_factor * sum / (kn * static_cast<double>(touching)) : 0.0;
    in_p_.assign(list.size(), 0);
    mean_overlap_ = touching > 0 ? sum / (kn * static_cast<double>(touching)) : 0.0;
    packing::ContactNetwork near, touch;
    near.num_particles = touch.num_particles = n;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::uint32_t i = list.pair_i[k], j = list.j[k];
      const core::ImageShift shift = list.shifts[list.shift_index[k]];
      const core::Vec2 sv = s.cell.shift_vector(shift);
      const core::Vec2 l{s.x[j] + sv.x - s.x[i], s.y[j] + sv.y - s.y[i]};
      const double overlap = s.radius[i] + s.radius[j] - std::hypot(l.x, l.y);
      in_p_[k] = overlap >= -gap_limit;
      if (!in_p_[k]) continue;
      near.push_back(i, j, shift, l, overlap);
      if (overlap > 0.0) touch.push_back(i, j, shift, l, overlap);
    }
    const packing::RattlerMask core_mask = packing::remove_rattlers(touch, 3);
    // every disk moves (no pinned one: the shift takes the global translation, which the
    // forces never excite)
    dofs_.rotations = false;
    dofs_.pinned = -1;
    dofs_.size = 2 * n;
    dofs_.index.assign(3 * n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      dofs_.index[3 * i] = static_cast<std::int64_t>(2 * i);
      dofs_.index[3 * i + 1] = static_cast<std::int64_t>(2 * i + 1);
    }
    packing::Particles particles;
    particles.radius = s.radius;
    particles.x = s.x;
    particles.y = s.y;
    const elasticity::LinearSystem springs = elasticity::assemble_system(
        near, particles, elasticity::BondedLinearLaw{kn, 0.0}, dofs_, {});
    const auto size = static_cast<Eigen::Index>(dofs_.size);
    double shift = fp.shift;
    for (int attempt = 0; attempt < 4; ++attempt, shift *= 100.0) {  // up to 1e6 fp.shift
      std::vector<Eigen::Triplet<double>> diagonal;
      diagonal.reserve(dofs_.size);
      for (std::size_t i = 0; i < n; ++i) {
        const double d = kn * (shift + (core_mask.load_bearing[i] ? 0.0 : 1.0));
        for (int c = 0; c < 2; ++c) {
          const std::int64_t a = dofs_.dof(i, c);
          if (a >= 0) diagonal.emplace_back(a, a, d);
        }
      }
      elasticity::SparseMatrix extra(size, size);
      extra.setFromTriplets(diagonal.begin(), diagonal.end());
      matrix_ = springs.lower + extra;
      solver_->analyse(matrix_);
      solver_->factorise(matrix_);
      if (solver_->info() == Eigen::Success && solver_->pivot_ratio() > 1e-14) return true;
    }
    return false;
  }

  const elasticity::DofMap& dofs() const { return dofs_; }
  double mean_overlap() const { return mean_overlap_; }
  /// True when a pair of the (unchanged) list is in contact but not a spring of P: P no longer
  /// bounds the Hessian there.
  bool missing_contact(const dem::ForceWorkspace& ws) const {
    for (std::size_t k = 0; k < in_p_.size(); ++k) {
      if (!in_p_[k] && (ws.pair_fx(k) != 0.0 || ws.pair_fy(k) != 0.0)) return true;
    }
    return false;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& f) const { return solver_->solve(f); }
  /// v^T P v.
  double norm_squared(const Eigen::VectorXd& v) const {
    return v.dot(matrix_.selfadjointView<Eigen::Lower>() * v);
  }

 private:
  std::unique_ptr<elasticity::SpdSolver> solver_;
  elasticity::DofMap dofs_;
  elasticity::SparseMatrix matrix_;
  std::vector<std::uint8_t> in_p_;  // per list pair: a spring of P
  double mean_overlap_ = 0.0;
};

void zero_velocities(dem::State& s) {
  std::fill(s.vx.begin(), s.vx.end(), 0.0);
  std::fill(s.vy.begin(), s.vy.end(), 0.0);
  std::fill(s.omega.begin(), s.omega.end(), 0.0);
}

/// Gathers (a[i].x, a[i].y) of every disk with unknowns into the unknown vector.
template <class X, class Y>
Eigen::VectorXd gather(const elasticity::DofMap& dofs, std::size_t n, X x, Y y) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(dofs.size));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t a = dofs.dof(i, 0), b = dofs.dof(i, 1);
    if (a >= 0) out[a] = x(i);
    if (b >= 0) out[b] = y(i);
  }
  return out;
}

}  // namespace

dem::FireResult preconditioned_fire(dem::State& s, const dem::DemParameters& p,
                                    const PreconditionedFireParameters& fp, dem::ForceWorkspace& ws,
                                    const std::function<bool()>& stop, int* factorisations) {
  if (p.law.kt != 0.0 || p.law.mu != 0.0) {
    throw ComputeError("preconditioned FIRE relaxes frictionless states only (kt = mu = 0)");
  }
  const std::size_t n = s.size();
  zero_velocities(s);
  s.strain_rate = core::Mat2{};
  dem::maintain_list(s, p);
  ws.packed_current = ws.positions_current = false;
  dem::compute_forces(s, p.law, 0.0, ws, false);
  Preconditioner pre;
  int builds = 0;
  std::uint64_t list_builds = s.list.builds;
  std::int64_t built_at = 0;
  const auto refresh = [&](std::int64_t it) {
    ++builds;
    built_at = it;
    list_builds = s.list.builds;
    return pre.build(s, ws, p.law.kn, fp);
  };
  // all forces below plain FIRE's absolute floor: no load-bearing network
  const double absolute_floor = dem::FireParameters{}.absolute_force_floor;
  dem::FireResult res;
  if (!refresh(0)) {
    res.reason = "preconditioner not positive definite";
    return res;
  }
  const auto forces = [&] {
    return gather(
        pre.dofs(), n, [&](std::size_t i) { return s.fx[i]; },
        [&](std::size_t i) { return s.fy[i]; });
  };
  Eigen::VectorXd f = forces();
  Eigen::VectorXd z = pre.solve(f);
  double dt = fp.dt_start, alpha = fp.alpha_start, last_dt = 0.0;
  int n_pos = 0;
  double best = 1e300;
  std::int64_t best_at = 0;
  for (std::int64_t it = 0;; ++it) {
    if (it % fp.check_every == 0 || it >= fp.max_steps) {
      const dem::ForceResiduals r = dem::force_residuals(s, ws);
      res.max_force = r.max_force;
      res.max_torque = r.max_torque;
      res.mean_contact_force = r.mean_contact_force;
      res.contacts = r.contacts;
      res.steps = it;
      const double residual = r.mean_contact_force > 0.0 ? r.max_force / r.mean_contact_force : 0.0;
      if (fp.on_check) fp.on_check(it, residual);
      res.unjammed = r.max_force <= absolute_floor && r.mean_contact_force <= absolute_floor;
      if ((r.contacts > 0 && r.max_force <= fp.force_tolerance * r.mean_contact_force) ||
          res.unjammed) {
        res.converged = true;
        res.reason = "converged";
        break;
      }
      if (it >= fp.max_steps) {
        res.reason = "step limit reached";
        break;
      }
      if (residual < 0.9 * best) {
        best = residual;
        best_at = it;
      } else if (residual > fp.divergence_factor * best) {
        res.reason = fmt::format("diverged (residual {:.2g} from {:.2g})", residual, best);
        res.diverged = true;
        break;
      } else if (it - best_at >
                 (residual < fp.floor_residual ? fp.floor_stagnation_steps : fp.stagnation_steps)) {
        constexpr double kPlateauFactor = 50.0;  // as in dem::fire_minimise
        res.at_floor = residual < kPlateauFactor * fp.floor_residual;
        res.reason = res.at_floor ? "stagnated (round-off floor of the positions)"
                                  : fmt::format("stalled at residual {:.2g}", residual);
        break;
      }
      if (stop && stop()) {
        res.reason = "stopped";
        break;
      }
    }
    const elasticity::DofMap& dofs = pre.dofs();
    Eigen::VectorXd v = gather(
        dofs, n, [&](std::size_t i) { return s.vx[i]; }, [&](std::size_t i) { return s.vy[i]; });
    if (f.dot(v) > 0.0) {
      if (++n_pos > fp.n_min) {
        dt = std::min(dt * fp.f_inc, fp.dt_max);
        alpha *= fp.f_alpha;
      }
    } else {
      n_pos = 0;
      dt = std::max(dt * fp.f_dec, fp.dt_min);
      alpha = fp.alpha_start;
      for (std::size_t i = 0; i < n; ++i) {
        s.x[i] -= 0.5 * last_dt * s.vx[i];
        s.y[i] -= 0.5 * last_dt * s.vy[i];
      }
      v.setZero();
    }
    v += dt * z;
    const double vp = std::sqrt(std::max(pre.norm_squared(v), 0.0));
    const double zp = std::sqrt(std::max(z.dot(f), 0.0));
    if (zp > 0.0) v = (1.0 - alpha) * v + (alpha * vp / zp) * z;
    // no disk moves by more than max_move_factor mean overlaps in one step
    const double vmax = v.cwiseAbs().maxCoeff();
    const double move_limit = fp.max_move_factor * pre.mean_overlap();
    if (move_limit > 0.0 && dt * vmax > move_limit) v *= move_limit / (dt * vmax);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t a = dofs.dof(i, 0), b = dofs.dof(i, 1);
      s.vx[i] = a >= 0 ? v[a] : 0.0;
      s.vy[i] = b >= 0 ? v[b] : 0.0;
      s.x[i] += dt * s.vx[i];
      s.y[i] += dt * s.vy[i];
    }
    last_dt = dt;
    dem::maintain_list(s, p);  // wraps and may reorder the particles (velocities with them)
    ws.packed_current = ws.positions_current = false;
    dem::compute_forces(s, p.law, 0.0, ws, false);
    const bool stale = it + 1 - built_at >= fp.refresh_every ||
                       (it + 1 - built_at >= fp.min_refresh_interval && pre.missing_contact(ws));
    if (s.list.builds != list_builds || stale) {
      if (!refresh(it + 1)) {
        res.reason = "preconditioner not positive definite";
        break;
      }
    }
    f = forces();
    z = pre.solve(f);
  }
  zero_velocities(s);
  if (factorisations) *factorisations = builds;
  return res;
}

}  // namespace granmod::preparation
