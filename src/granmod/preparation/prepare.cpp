#include "granmod/preparation/prepare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/preparation/newton_relax.hpp"
#include "granmod/preparation/preconditioned_fire.hpp"
#include "granmod/preparation/progress_file.hpp"

namespace granmod::preparation {

using dem::ContactLaw;
using dem::DemParameters;
using dem::EquilibriumReport;
using dem::FireParameters;
using dem::FireResult;
using dem::ForceWorkspace;
using dem::State;

const char* route_name(Route r) {
  switch (r) {
    case Route::automatic:
      return "auto";
    case Route::frictionless:
      return "frictionless";
    case Route::frictional:
      return "frictional";
  }
  return "?";
}

Route parse_route(const std::string& name) {
  if (name == "auto") return Route::automatic;
  if (name == "frictionless") return Route::frictionless;
  if (name == "frictional") return Route::frictional;
  throw InputError(
      fmt::format("unknown preparation route '{}' (auto, frictionless, frictional)", name));
}

Route resolved_route(const PrepareParameters& p) {
  if (p.route != Route::automatic) return p.route;
  return p.target + 0.75 * p.tolerance >= 4.005 ? Route::frictionless : Route::frictional;
}

double friction_for_target(double target) {
  // Gamma_lb at jamming (p ~ 3e-4 kn) against mu for this quasi-static frictional compression,
  // measured on 1000 disks with log-normal radii (cv 0.25): mu 0.02: 3.93, 0.05: 3.85,
  // 0.1: 3.78, 0.2: 3.56, 0.4: 3.32, 1.0: 3.13 (docs/dem.md). The table asks for the mu that
  // jams about 0.05 below the target, which the compression then closes; log-linear in mu.
  struct Point {
    double gamma, mu;
  };
  static constexpr Point kTable[] = {{3.98, 0.02}, {3.9, 0.05}, {3.83, 0.1},
                                     {3.6, 0.2},   {3.37, 0.4}, {3.18, 1.0}};
  if (target >= kTable[0].gamma) return kTable[0].mu;
  for (std::size_t k = 1; k < std::size(kTable); ++k) {
    if (target >= kTable[k].gamma) {
      const double t = (target - kTable[k].gamma) / (kTable[k - 1].gamma - kTable[k].gamma);
      return std::exp(std::log(kTable[k].mu) +
                      t * (std::log(kTable[k - 1].mu) - std::log(kTable[k].mu)));
    }
  }
  return 2.0;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Scales the cell and centres isotropically to area fraction phi.
void scale_to_area_fraction(State& s, double phi) {
  const double current = packing::total_particle_area(to_packing(s).particles) / s.cell.area();
  const double f = std::sqrt(current / phi) - 1.0;
  deform_cell(s, core::Mat2::diag(f, f), 1.0);
  s.forces_valid = false;
}

double area_fraction_of(const State& s) {
  double a = 0.0;
  for (double r : s.radius) a += r * r;
  return M_PI * a / s.cell.area();
}

class Preparer {
 public:
  Preparer(const PrepareParameters& p, State s, std::string fingerprint)
      : p_(p), state_(std::move(s)) {
    g_.fingerprint = std::move(fingerprint);
    params_.skin = p.skin;
    params_.law.kn = p.kn;
    t0_ = Clock::now();
  }

  PrepareResult run() {
    std::error_code ec;
    if (!p_.progress_file.empty() && std::filesystem::exists(p_.progress_file, ec)) {
      resume(read_progress_file(p_.progress_file));
    } else {
      result_.route = resolved_route(p_);
    }
    if (result_.route == Route::frictionless) {
      frictionless();
    } else {
      frictional();
    }
    return finish();
  }

 private:
  struct Measured {
    double gamma = 0.0, pressure = 0.0, residual = 0.0;
    bool jammed = false, converged = false;
    bool at_floor = false;  // stagnated at the round-off floor of the positions
  };

  bool out_of_budget() const { return g_.steps >= p_.max_steps; }
  /// The user's stop request as the relaxations poll it (it latches stopped_); empty if none.
  std::function<bool()> stop_request() {
    if (!p_.stop) return {};
    return [this] {
      if (p_.stop()) stopped_ = true;
      return stopped_;
    };
  }
  bool stopped() const { return stopped_; }

  /// Newton's method on the positions of a frictionless state (newton_relax.hpp): the slow
  /// tail of FIRE near jamming in a few factorisations. Velocities are zeroed.
  NewtonResult newton(State& s, double tolerance) {
    packing::Packing pk = dem::to_packing(s);
    NewtonOptions o;
    o.kn = p_.kn;
    o.force_tolerance = tolerance;
    o.stop = stop_request();
    NewtonResult r = newton_relax(pk, o);
    s.x = pk.particles.x;
    s.y = pk.particles.y;
    std::fill(s.vx.begin(), s.vx.end(), 0.0);
    std::fill(s.vy.begin(), s.vy.end(), 0.0);
    std::fill(s.omega.begin(), s.omega.end(), 0.0);
    dem::build_list(s, params_.skin);
    s.forces_valid = false;
    result_.newton_iterations += r.iterations;
    return r;
  }

  /// FIRE at fixed cell with the current law (to `tolerance`, or to newton_start before
  /// Newton's method takes over when `use_newton`); then Gamma_lb and pressure.
  Measured relax(State& s, double tolerance, const char* stage, bool use_newton = false,
                 bool final_stage = false) {
    const std::function<bool()> stop = stop_request();
    std::int64_t trial_steps = 0, trial_preconditioned = 0;
    std::string preconditioned_reason;  // why preconditioned FIRE ended, when plain FIRE followed
    int trial_factorisations = 0;
    // the live progress (PrepareProgress::relaxing), at most once a second
    const double phi_now = area_fraction_of(s);
    const auto live = [&, last = Clock::now()](std::int64_t step, double residual) mutable {
      const auto now = Clock::now();
      if (!p_.progress || now - last < std::chrono::seconds(1)) return;
      last = now;
      PrepareProgress pr;
      pr.relaxing = true;
      pr.trial = static_cast<int>(result_.trials.size()) + 1;
      pr.stage = stage;
      pr.area_fraction = phi_now;
      if (!result_.trials.empty()) {
        pr.gamma_lb = result_.trials.back().gamma_lb;
        pr.pressure = result_.trials.back().pressure;
      }
      pr.residual = residual;
      pr.steps = g_.steps + step;
      pr.max_steps = p_.max_steps;
      pr.seconds = std::chrono::duration<double>(now - t0_).count();
      p_.progress(pr);
    };
    const auto plain_fire = [&](double tol, std::int64_t max_steps) {
      FireParameters f;
      f.force_tolerance = tol;
      f.on_check = live;
      f.max_steps = std::clamp<std::int64_t>(p_.max_steps - g_.steps, 1, max_steps);
      // The slowest modes near jamming relax in a time ~ L ~ sqrt(N): at 50,000 disks the
      // residual plateaus for more than 30,000 steps and still converges afterwards.
      f.stagnation_steps = std::max<std::int64_t>(
          f.stagnation_steps,
          static_cast<std::int64_t>(300.0 * std::sqrt(static_cast<double>(s.size()))));
      FireResult r = fire_minimise(s, params_, f, ws_, stop);
      g_.steps += r.steps;
      trial_steps += r.steps;
      return r;
    };
    const bool frictionless = params_.law.kt == 0.0 && params_.law.mu == 0.0;
    const auto fire = [&](double tol) {
      if (!p_.preconditioned || !frictionless || tol >= p_.precondition_from) {
        return plain_fire(tol, p_.trial_steps);
      }
      // Plain FIRE down to precondition_from, unless the state is there already (a trial
      // state: FIRE's first steps from rest would only stir it up again).
      dem::prepare_forces(s, params_, ws_);
      const dem::ForceResiduals start = dem::force_residuals(s, ws_);
      if (!(start.contacts > 0 &&
            start.max_force <= p_.precondition_from * start.mean_contact_force)) {
        FireResult r = plain_fire(p_.precondition_from, p_.trial_steps);
        if (!r.converged || r.unjammed || stopped() || out_of_budget()) return r;
      }
      PreconditionedFireParameters pf;
      pf.force_tolerance = tol;
      pf.on_check = live;
      pf.max_steps = std::clamp<std::int64_t>(p_.max_steps - g_.steps, 1, p_.trial_steps);
      int factorisations = 0;
      const State before = s;  // where plain FIRE goes on from if it diverges
      FireResult r = preconditioned_fire(s, params_, pf, ws_, stop, &factorisations);
      g_.steps += r.steps;
      trial_steps += r.steps;
      trial_preconditioned += r.steps;
      trial_factorisations += factorisations;
      result_.preconditioned_steps += r.steps;
      result_.factorisations += factorisations;
      if (r.converged || stopped() || out_of_budget()) return r;
      preconditioned_reason = "preconditioned FIRE " + r.reason + ", then plain FIRE: ";
      if (r.diverged) {
        s = before;
        preconditioned_reason = "preconditioned FIRE " + r.reason +
                                ", then plain FIRE from the state it started from: ";
      }
      if (!r.at_floor) return plain_fire(tol, p_.trial_steps);  // stalled: FIRE goes on
      // At the round-off floor the solves with P amplify the noise of the forces along the soft
      // modes; a few thousand steps of plain FIRE often get a little lower (1,000 disks:
      // 8.5e-10 -> 4.2e-10 in 70 steps). Its state is kept only if it is better.
      constexpr std::int64_t kFloorPolishSteps = 5000;
      State at_floor = s;
      FireResult q = plain_fire(tol, kFloorPolishSteps);
      if (q.converged) return q;
      if (q.max_force * r.mean_contact_force <= r.max_force * q.mean_contact_force) {
        q.at_floor = true;  // still the floor, a little lower (its step limit is not a stall)
        return q;
      }
      s = std::move(at_floor);
      preconditioned_reason.clear();  // its state is the result
      return r;
    };
    // The final relaxation of a frictionless state hands over to the compensated Newton
    // refinement at refine_from (FIRE's tail near jamming and the round-off floor of double
    // centres in a few factorisations). Where Newton does not converge, plain FIRE goes on from
    // its own state a decade further and Newton tries again, down to the tolerance.
    const bool refine_early =
        final_stage && frictionless && !use_newton && p_.refine_from > tolerance;
    if (final_stage) refined_.reset();
    FireResult r = fire(use_newton     ? std::max(tolerance, p_.newton_start)
                        : refine_early ? p_.refine_from
                                       : tolerance);
    Measured m;
    const auto measure_fire = [&] {
      m.converged = r.converged;
      m.at_floor = r.at_floor;
      m.residual = r.mean_contact_force > 0.0 ? r.max_force / r.mean_contact_force : 0.0;
      m.jammed = !r.unjammed && r.contacts > 0;
    };
    measure_fire();
    int newton_iterations = 0;
    std::string refine_reason;
    if (m.jammed && refine_early && !stopped()) {
      bool refined = false;
      for (double level = p_.refine_from; r.converged && !stopped();) {  // FIRE got to level
        packing::Packing pk = dem::to_packing(s);
        const RefineResult rr = refine_equilibrium(pk, refine_options(tolerance));
        newton_iterations += rr.iterations;
        result_.refine_iterations += rr.iterations;
        result_.newton_iterations += rr.iterations;
        refine_reason +=
            fmt::format("; compensated Newton from {:.2g}: {}", rr.start_residual, rr.reason);
        if (rr.converged) {
          // Newton's steps are ~1e-7: the Verlet list stays valid (a rebuild would re-wrap,
          // i.e. round, the centres just placed)
          s.x = pk.particles.x;
          s.y = pk.particles.y;
          s.forces_valid = false;
          refined_ = Refined{std::move(pk), rr.residual, newton_iterations};
          refined = true;
          break;
        }
        level *= 0.1;
        if (level <= tolerance || out_of_budget()) break;
        r = plain_fire(level, p_.trial_steps);
        measure_fire();
      }
      if (refined) {
        m.converged = true;
        m.at_floor = false;
        m.residual = refined_->residual;
      } else {
        m.converged = false;
        // FIRE converged to the last level tried: it goes on to the tolerance (or its floor).
        // Where it stalled or stagnated at the floor on the way, that is its result.
        if (r.converged && !stopped() && !out_of_budget()) {
          r = plain_fire(tolerance, p_.trial_steps);
          measure_fire();
        }
      }
    }
    if (m.jammed && use_newton && !stopped()) {
      const NewtonResult nr = newton(s, 0.5 * tolerance);
      newton_iterations = nr.iterations;
      m.at_floor = nr.at_floor;
      if (!nr.converged && !nr.at_floor && !stopped()) {
        // Newton did not get there (contacts opening and closing at every step): FIRE finishes
        r = fire(tolerance);
        m.at_floor = r.at_floor;
        m.jammed = !r.unjammed && r.contacts > 0;
      }
    }
    if (m.jammed) {
      const EquilibriumReport rep = equilibrium_report(s, params_.law, ws_);
      if (use_newton) {
        m.residual = rep.max_force_ratio;
        m.converged = m.residual <= tolerance;
      }
      m.gamma = rep.geometry.coordination_load_bearing;
      m.pressure = rep.pressure;
      // an unconverged relaxation with a vanishing pressure is an unjammed state still decaying
      m.jammed = rep.geometry.load_bearing_particles > 0 && rep.pressure > 0.0 &&
                 (r.converged || rep.pressure > 1e-8 * p_.kn);
    }
    PrepareTrial t;
    t.area_fraction = area_fraction_of(s);
    t.gamma_lb = m.gamma;
    t.pressure = m.pressure;
    t.friction = params_.law.mu;
    t.steps = trial_steps;
    t.jammed = m.jammed;
    t.newton_iterations = newton_iterations;
    t.preconditioned_steps = trial_preconditioned;
    t.factorisations = trial_factorisations;
    t.stage = stage;
    t.residual = m.residual;
    t.stopped_by = preconditioned_reason + r.reason + refine_reason;
    t.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    result_.trials.push_back(t);
    if (p_.progress) {
      PrepareProgress pr;
      pr.trial = static_cast<int>(result_.trials.size());
      pr.stage = stage;
      pr.area_fraction = t.area_fraction;
      pr.gamma_lb = m.gamma;
      pr.pressure = m.pressure;
      pr.residual = m.residual;
      pr.steps = g_.steps;
      pr.max_steps = p_.max_steps;
      pr.seconds = t.seconds;
      p_.progress(pr);
    }
    const double miss = m.jammed ? std::fabs(m.gamma - p_.target) : 1e300;
    if (!g_.best || miss < g_.best_miss) {
      g_.best = s;
      g_.best_miss = miss;
      g_.best_law = params_.law;
    }
    return m;
  }

  /// Final relaxation: Newton from the trial state (frictionless; FIRE's slow tail near
  /// jamming in a few factorisations), FIRE where Newton does not get there. True when the
  /// target holds after it; `relaxed` (optional) gets the measurement of the relaxed state.
  bool polish(State& s, bool use_newton, Measured* relaxed = nullptr) {
    refined_.reset();  // only this polish's refinement may be the result
    Measured m;
    if (use_newton) {
      State by_newton = s;
      m = relax(by_newton, p_.force_tolerance, "final relaxation (Newton)", true);
      if (accept(m)) {
        s = std::move(by_newton);
        if (relaxed) *relaxed = m;
        return true;
      }
    }
    m = relax(s, p_.force_tolerance, "final relaxation", false, true);
    if (relaxed) *relaxed = m;
    return accept(m);
  }

  /// True when a relaxed state is on target and static. Near Gamma = 4 the pressure is so low
  /// that the requested residual can lie below the round-off floor of the positions
  /// (docs/dem.md, "Limits"); a relaxation that stagnates there, below kFloorAcceptance, is
  /// static to machine precision: it is accepted and the message says so, with the residual
  /// reached (instead of compressing again and again without end).
  bool accept(const Measured& m) {
    constexpr double kFloorAcceptance = 1e-7;
    const bool on_target = m.jammed && std::fabs(m.gamma - p_.target) <= p_.tolerance;
    if (on_target && !m.converged && m.at_floor && m.residual < kFloorAcceptance) {
      floor_note_ = floor_note(m.residual);
      return true;
    }
    return m.converged && m.residual <= p_.force_tolerance && on_target;
  }

  /// The progress file's view of what the Preparer keeps elsewhere (the law, the trial log and
  /// the counters); the searches, the best state and the step count live in g_ itself.
  void fill_progress() {
    g_.route = result_.route;
    g_.law = params_.law;
    g_.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    g_.friction = result_.friction;
    g_.trials = result_.trials;
    g_.newton_iterations = result_.newton_iterations;
    g_.refine_iterations = result_.refine_iterations;
    g_.factorisations = result_.factorisations;
    g_.preconditioned_steps = result_.preconditioned_steps;
  }

  void resume(PreparationProgress g) {
    check_fingerprint(p_.progress_file, g.fingerprint, g_.fingerprint);
    g_ = std::move(g);
    result_.route = g_.route;
    params_.law = g_.law;
    t0_ = Clock::now() -
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(g_.seconds));
    result_.friction = g_.friction;
    result_.trials = std::move(g_.trials);
    result_.newton_iterations = g_.newton_iterations;
    result_.refine_iterations = g_.refine_iterations;
    result_.factorisations = g_.factorisations;
    result_.preconditioned_steps = g_.preconditioned_steps;
    result_.resumed = true;
    result_.resumed_trials = result_.trials.size();
    saved_trials_ = result_.trials.size();
    resumed_ = true;
    last_save_ = Clock::now();
  }

  /// At a trial boundary: the progress file, when there is one and a trial has ended since it
  /// was last written (and progress_minutes have passed).
  void save_progress() {
    if (p_.progress_file.empty()) return;
    const std::size_t done = result_.trials.size();
    if (saved_trials_ != kNeverSaved && done <= saved_trials_) return;
    const double minutes = std::chrono::duration<double>(Clock::now() - last_save_).count() / 60.0;
    if (saved_trials_ != kNeverSaved && minutes < p_.progress_minutes) return;
    fill_progress();
    write_progress_file(p_.progress_file, g_);
    saved_trials_ = done;
    last_save_ = Clock::now();
  }

  bool limits_hit(int trial) {
    if (stopped()) {
      message_ = "interrupted";
      return true;
    }
    if (out_of_budget()) {
      message_ = fmt::format("FIRE step budget of {} exhausted", p_.max_steps);
      return true;
    }
    if (trial >= p_.max_trials) {
      message_ = fmt::format("the trial limit of {} reached", p_.max_trials);
      trials_exhausted_ = true;
      return true;
    }
    return false;
  }

  void frictionless() {
    params_.law.kt = 0.0;
    params_.law.mu = 0.0;
    // Near 4 aim at the upper part of the window: the highest pressure allowed keeps the forces
    // far above the round-off of the positions.
    // The window left above the aim is wider than below it: the final relaxation from the trial
    // tolerance to the force tolerance moves Gamma_lb by up to ~0.003 (contacts of the soft modes
    // closing), more often up than down.
    const bool raised = p_.target < 4.0 + 0.65 * p_.tolerance;
    const double aim = raised ? p_.target + 0.65 * p_.tolerance : p_.target;
    // Trials are accepted from aim - 0.4 tol (pressure still well above the round-off floor:
    // Gamma_lb - 4 ~ 4 sqrt(p / kn)) to aim + 0.2 tol.
    const double inner_below = 0.4 * p_.tolerance;
    const double inner_above = raised ? 0.2 * p_.tolerance : 0.4 * p_.tolerance;
    FrictionlessSearch& g = g_.frictionless;
    if (!resumed_) {
      g.phi = p_.start_area_fraction > 0.0 ? p_.start_area_fraction
                                           : 0.86 + std::pow(std::max(aim - 4.4, 0.0) / 3.0, 2.0);
      g.s = state_;
      g.trial = 0;
    }
    State& s = g.s;
    double& phi = g.phi;
    auto& prev = g.prev;
    auto& jammed = g.jammed;
    for (;; ++g.trial) {
      if (limits_hit(g.trial)) return;
      save_progress();
      scale_to_area_fraction(s, phi);
      Measured m = relax(s, p_.trial_tolerance, "frictionless compression");
      if (stopped()) continue;
      if (!m.jammed) {
        if (jammed) {
          // decompressed below jamming: back to the last jammed state, half the step
          s = jammed->first;
          phi = 0.5 * (phi + jammed->second);
        } else {
          phi += 0.01;
        }
        continue;
      }
      if (m.gamma >= aim - inner_below && m.gamma <= aim + inner_above) {
        State candidate = s;
        Measured polished;
        if (polish(candidate, p_.newton_polish, &polished)) {
          state_ = std::move(candidate);
          reached_ = true;
          return;
        }
        if (stopped() || out_of_budget()) continue;
        // The relaxed state left the window (contacts of the soft modes closing or opening):
        // go on from it and from its Gamma_lb. Going on from the trial state would repeat the
        // same secant step and the same final relaxation.
        if (polished.jammed) {
          s = std::move(candidate);
          m = polished;
        }
      }
      jammed = std::make_pair(s, phi);
      // secant on y = (Gamma - 4)^2 = a (phi - phi_J); a ~ 13 for log-normal radii (cv 0.25)
      const double y = std::pow(std::max(m.gamma - 4.0, 0.0), 2.0);
      const double y_aim = std::pow(aim - 4.0, 2.0);
      double slope = 13.0;
      if (prev && std::fabs(phi - prev->first) > 1e-6) {
        const double sl = (y - prev->second) / (phi - prev->first);
        if (sl > 0.5 && sl < 200.0) slope = sl;
      }
      prev = std::make_pair(phi, y);
      double step = (y_aim - y) / slope;
      // Decompression by at most 3/4 of the distance to the predicted jamming point per trial
      // (the pressure drops at most ~4x): the relaxation starts close to its equilibrium, and
      // a misjudged slope does not throw the packing below jamming.
      if (step < 0.0) step = std::max(step, -0.75 * y / slope);
      phi += std::clamp(step, -0.03, 0.03);
    }
  }

  void frictional() {
    FrictionalSearch& g = g_.frictional;
    const bool auto_mu = !(p_.friction > 0.0);
    const double inner = 0.4 * p_.tolerance;
    if (!g.pre_compressed) {
      // frictionless compression of the gas to phi_pre
      save_progress();
      g.mu = p_.friction > 0.0 ? p_.friction : friction_for_target(p_.target);
      params_.law.kt = 0.0;
      params_.law.mu = 0.0;
      const double phi_pre = p_.start_area_fraction > 0.0 ? p_.start_area_fraction : 0.70;
      g.pre = state_;
      if (area_fraction_of(g.pre) < phi_pre) scale_to_area_fraction(g.pre, phi_pre);
      relax(g.pre, p_.trial_tolerance, "frictionless pre-compression");
      g.pre_compressed = true;
    }
    double& mu = g.mu;
    for (; g.attempt < 8; ++g.attempt) {
      params_.law.kt = p_.kt_over_kn * p_.kn;
      params_.law.mu = mu;
      result_.friction = mu;
      if (!g.attempt_started) {
        g.s = g.pre;
        g.below = g.s;  // last state with Gamma below the target
        g.phi = area_fraction_of(g.s);
        g.phi_below = g.phi;
        g.step = 0.01;
        g.prev.reset();  // (phi, Gamma) of a jammed trial
        g.attempt_started = true;
      }
      State& s = g.s;
      State& below = g.below;
      double& phi = g.phi;
      double& phi_below = g.phi_below;
      double& step = g.step;
      auto& prev = g.prev;
      bool restart = false;
      for (;; ++g.trial) {
        if (limits_hit(g.trial)) return;
        save_progress();
        phi += step;
        scale_to_area_fraction(s, phi);
        const Measured m = relax(s, p_.trial_tolerance, "frictional compression");
        if (stopped()) continue;
        if (!m.jammed) {
          below = s;
          phi_below = phi;
          continue;
        }
        if (std::fabs(m.gamma - p_.target) <= inner) {
          State candidate = s;
          if (polish(candidate, false)) {
            state_ = std::move(candidate);
            reached_ = true;
            return;
          }
          if (stopped() || out_of_budget()) continue;
        }
        if (m.gamma > p_.target) {
          if (!prev && auto_mu && m.gamma > p_.target + p_.tolerance && step <= 0.0011) {
            // jams above the target even in fine steps: more friction
            mu *= 2.0;
            restart = true;
            break;
          }
          // overshoot: back to the last state below, smaller step
          s = below;
          phi = phi_below;
          double guess = 0.5 * step;
          if (prev && m.gamma != prev->second) {
            guess = (p_.target - prev->second) / (m.gamma - prev->second) *
                    (phi_below + step - prev->first);
          }
          step = std::clamp(guess, 0.1 * step, 0.7 * step);
          if (step < 1e-6) {
            message_ = "Gamma_lb jumps over the target: no state within the tolerance";
            return;
          }
          continue;
        }
        // below the target: secant step in phi
        below = s;
        phi_below = phi;
        double guess = step;
        if (prev && m.gamma > prev->second && phi > prev->first) {
          guess = (p_.target - m.gamma) * (phi - prev->first) / (m.gamma - prev->second);
        }
        prev = std::make_pair(phi, m.gamma);
        step = std::clamp(guess, 2e-4, 0.01);
      }
      g.attempt_started = false;  // a restart begins from the pre-compressed state
      if (!restart) return;
    }
    message_ = "friction increased eight times without reaching the target";
  }

  PrepareResult finish() {
    if (!reached_ && g_.best) {
      state_ = *g_.best;
      params_.law = g_.best_law;
    }
    result_.state = std::move(state_);
    result_.law = params_.law;
    result_.friction = params_.law.mu;
    result_.report = equilibrium_report(result_.state, result_.law, ws_);
    result_.packing = dem::to_packing(result_.state);
    if (reached_ && refined_) {
      // refined in the final relaxation: its compensated centres and their residual
      result_.packing = std::move(refined_->packing);
      result_.report.max_force_ratio = refined_->residual;
      floor_note_ = refined_note(refined_->residual, refined_->iterations);
    } else if (reached_) {
      refine();
    }
    // Contacts, rattlers and Gamma_lb of the packing as written (compensated centres where the
    // refinement ran): contacts of overlap ~1e-16 open or close between those centres and
    // their doubles, and `granmod info` of the file must report what this report says.
    const packing::ContactNetwork net = packing::find_contacts(result_.packing);
    result_.report.geometry =
        packing::geometry_stats(result_.packing, net, packing::remove_rattlers(net, 2));
    result_.steps = g_.steps;
    result_.reached = reached_;
    // A rerun with the progress file goes on after a stop request or from a limit (a larger
    // budget or trial count); other endings would repeat themselves.
    result_.resumable = !reached_ && (stopped_ || out_of_budget() || trials_exhausted_);
    if (!p_.progress_file.empty() && !p_.keep_progress_file && !result_.resumable) {
      std::error_code ec;  // a file that cannot be removed only stays behind
      std::filesystem::remove(p_.progress_file, ec);
    }
    if (reached_) {
      result_.message = "target reached" + floor_note_;
    } else {
      const double residual =
          std::max(result_.report.max_force_ratio, result_.report.max_moment_ratio);
      result_.message = fmt::format(
          "target Gamma_lb = {} not reached ({}); best state: Gamma_lb {:.4f}, residual {:.2g}{}",
          p_.target, message_.empty() ? "unknown" : message_,
          result_.report.geometry.coordination_load_bearing, residual,
          residual > p_.force_tolerance ? " (not in static equilibrium)" : "");
    }
    result_.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    return std::move(result_);
  }

  std::string floor_note(double residual) const {
    return fmt::format(
        "; equilibrium at the round-off floor of the positions: residual {:.2g} above the "
        "requested {:.2g}",
        residual, p_.force_tolerance);
  }

  static std::string refined_note(double residual, int steps) {
    return fmt::format("; residual {:.2g} after {} compensated Newton steps (centres to 21 digits)",
                       residual, steps);
  }

  /// stoppable: a stop request ends the refinement (inside a trial, which a resumed run does
  /// again); the last refinement, after the target is reached, runs to its end (a few steps),
  /// so that the packing is the same whenever a stop request comes.
  RefineOptions refine_options(double tolerance, bool stoppable = true) {
    RefineOptions o;
    o.kn = p_.kn;
    o.force_tolerance = tolerance;
    if (stoppable) o.stop = stop_request();
    return o;
  }

  /// The last digits of a frictionless equilibrium whose residual the round-off of double
  /// centres keeps above the tolerance (docs/dem.md, "Limits"): compensated Newton steps
  /// (refine_equilibrium). Kept when the residual falls and Gamma_lb stays on target.
  void refine() {
    const bool frictionless = result_.law.kt == 0.0 && result_.law.mu == 0.0;
    if (!frictionless || result_.report.max_force_ratio <= p_.force_tolerance) return;
    packing::Packing pk = result_.packing;
    const RefineResult r = refine_equilibrium(pk, refine_options(p_.force_tolerance, false));
    result_.refine_iterations += r.iterations;
    State refined = result_.state;
    // The steps are ~1e-7: the Verlet list stays valid (a rebuild would re-wrap and so round the
    // centres the refinement has just placed).
    refined.x = pk.particles.x;
    refined.y = pk.particles.y;
    refined.forces_valid = false;
    EquilibriumReport rep = equilibrium_report(refined, result_.law, ws_);
    rep.max_force_ratio = r.residual;  // of the compensated centres (the doubles read more)
    const bool on_target =
        std::fabs(rep.geometry.coordination_load_bearing - p_.target) <= p_.tolerance;
    PrepareTrial t;
    t.area_fraction = area_fraction_of(refined);
    t.gamma_lb = rep.geometry.coordination_load_bearing;
    t.pressure = rep.pressure;
    t.jammed = true;
    t.newton_iterations = r.iterations;
    t.stage = "refinement (compensated Newton)";
    t.residual = r.residual;
    t.stopped_by = r.reason + (on_target ? "" : "; Gamma_lb left the window: not kept");
    t.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    result_.trials.push_back(t);
    result_.newton_iterations += r.iterations;
    if (!on_target || !(r.residual < result_.report.max_force_ratio)) return;
    result_.state = std::move(refined);
    result_.report = rep;
    result_.packing = std::move(pk);
    if (rep.max_force_ratio <= p_.force_tolerance) {
      floor_note_ = refined_note(rep.max_force_ratio, r.iterations);
    } else if (!floor_note_.empty()) {
      floor_note_ = floor_note(rep.max_force_ratio);
    }
  }

  PrepareParameters p_;
  State state_;
  // what the progress file holds: the route's search between trials, the best state so far, the
  // FIRE steps, the fingerprint (and, filled in by fill_progress, the rest of the result so far)
  PreparationProgress g_;
  bool resumed_ = false;
  bool trials_exhausted_ = false;  // ended by max_trials
  static constexpr std::size_t kNeverSaved = static_cast<std::size_t>(-1);
  std::size_t saved_trials_ = kNeverSaved;  // trials done at the last write of the progress file
  Clock::time_point last_save_;
  DemParameters params_;
  ForceWorkspace ws_;
  PrepareResult result_;
  bool stopped_ = false;
  bool reached_ = false;
  std::string message_;
  std::string floor_note_;  // set when the final state was accepted at the round-off floor
  struct Refined {
    packing::Packing packing;  // the compensated centres of the last final relaxation
    double residual = 0.0;
    int iterations = 0;  // Newton steps of that relaxation (failed hand-overs included)
  };
  std::optional<Refined> refined_;
  Clock::time_point t0_;
};

}  // namespace

PrepareResult prepare_packing(const packing::Packing& start, const PrepareParameters& p) {
  if (!(p.target >= 2.5 && p.target <= 6.0)) {
    throw InputError(
        fmt::format("target coordination {} outside the supported range [2.5, 6]", p.target));
  }
  if (!(p.tolerance > 0.0)) throw InputError("coordination tolerance must be positive");
  if (!(p.kn > 0.0) || !(p.kt_over_kn >= 0.0)) throw InputError("invalid contact stiffness");
  if (p.route == Route::frictional && p.target >= 4.0 + p.tolerance) {
    throw InputError("the frictional route gives Gamma_lb below 4; use the frictionless route");
  }
  if (p.route == Route::frictionless && p.target + 0.75 * p.tolerance < 4.005) {
    throw InputError(fmt::format(
        "frictionless packings have Gamma_lb >= 4; {} needs friction (route frictional)",
        p.target));
  }
  if (!(p.progress_minutes >= 0.0)) throw InputError("progress_minutes must be >= 0");
  packing::validate(start, "prepare");
  State s = dem::state_from_packing(start);
  return Preparer(p, std::move(s), preparation_fingerprint(p, start)).run();
}

}  // namespace granmod::preparation
