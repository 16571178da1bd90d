#include "granmod/dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/fire.hpp"

namespace granmod::dem {

RunProgress measure_progress(State& s, const DemParameters& p, ForceWorkspace& ws) {
  RunProgress r;
  r.step = s.step;
  r.pressure = -0.5 * static_stress(s, p.law).trace();
  // The workspace holds the pair forces only after an evaluation in this process (not after a
  // resume from a checkpoint with no step since): evaluate them on a copy then.
  const bool have_pairs =
      ws.contact_sums_current || ws.pair_force.size() >= ws.pair_stride * s.list.size();
  ForceResiduals f;
  if (have_pairs) {
    f = force_residuals(s, ws);
  } else {
    State copy = s;
    ForceWorkspace fresh;
    prepare_forces(copy, p, fresh);
    f = force_residuals(copy, fresh);
  }
  r.gamma_all =
      s.size() ? 2.0 * static_cast<double>(f.contacts) / static_cast<double>(s.size()) : 0.0;
  r.residual = f.mean_contact_force > 0.0 ? f.max_force / f.mean_contact_force : 0.0;
  r.kinetic_energy = kinetic_energy(s);
  return r;
}

namespace {

/// Throws ComputeError when the integration is unstable: a state no longer finite, or a
/// particle that moves more than kMaxStepOverRadius of its radius in one step (|v| dt), which no
/// stable velocity-Verlet step of the contact law does (checked before every state handed out,
/// after every list rebuild, every kStabilityCheckEvery steps and at the end: a blown-up run
/// writes nothing more).
constexpr double kMaxStepOverRadius = 0.5;

void require_stable(const State& s, const DemParameters& p) {
  const auto advice = [&] {
    return fmt::format(
        "the time step {:.4g} is too large for the contact stiffness (the default, 0.1 sqrt(m_min "
        "/ kn), is {:.4g}); nothing written after the last good checkpoint or frame",
        p.dt, default_time_step(s, p.law.kn));
  };
  if (!is_finite(s)) {
    throw ComputeError(
        fmt::format("the run became unstable (non-finite positions or velocities) by step {}: {}",
                    s.step, advice()));
  }
  double worst = 0.0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v =
        std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) + std::fabs(s.omega[i]) * s.radius[i];
    const double moved = v * p.dt / s.radius[i];
    if (moved > worst) {
      worst = moved;
      at = i;
    }
  }
  if (worst > kMaxStepOverRadius) {
    throw ComputeError(fmt::format(
        "the run became unstable by step {}: particle {} moves {:.3g} of its radius per step "
        "(more than {}); {}",
        s.step, s.id[at], worst, kMaxStepOverRadius, advice()));
  }
}

constexpr std::int64_t kStabilityCheckEvery = 1000;

}  // namespace

RunResult run_dem(State& s, const DemParameters& p, const RunControl& c, ForceWorkspace& ws) {
  using Clock = std::chrono::steady_clock;
  // The clock starts after the first force evaluation (the list build and forces of the start
  // state), like LAMMPS's "Loop time", which excludes the setup of `run`.
  if (!s.forces_valid) prepare_forces(s, p, ws);
  const auto t0 = Clock::now();
  auto last_progress = t0, last_checkpoint = t0;
  const std::int64_t first = s.step;
  std::uint64_t builds = s.list.builds;
  RunResult res;
  ThreadGovernor governor(c.adapt_threads, c.cpu_sampler, c.thread_period);
  const auto checkpoint = [&] {
    if (c.checkpoint_path.empty()) return;
    write_checkpoint(c.checkpoint_path, s, c.checkpoint_note);
    ++res.checkpoints;
    last_checkpoint = Clock::now();
  };
  while (s.step < c.target_step) {
    if (c.stop && c.stop()) {
      res.stopped = true;
      break;
    }
    governor.update();
    verlet_step(s, p, ws);
    // after each list rebuild too: an exploding run rebuilds every step (checked before its
    // centres overflow)
    const bool rebuilt = s.list.builds != builds;
    builds = s.list.builds;
    const bool observe = c.observer && c.observe_every > 0 && s.step % c.observe_every == 0;
    const auto now = Clock::now();
    const bool save = (c.checkpoint_every_steps > 0 && s.step % c.checkpoint_every_steps == 0) ||
                      (c.checkpoint_every_seconds > 0.0 &&
                       std::chrono::duration<double>(now - last_checkpoint).count() >=
                           c.checkpoint_every_seconds);
    if (observe || save || rebuilt || s.step % kStabilityCheckEvery == 0) require_stable(s, p);
    if (observe) c.observer(s);
    if (save) checkpoint();
    if (c.progress &&
        std::chrono::duration<double>(now - last_progress).count() >= c.progress_seconds) {
      RunProgress pr = measure_progress(s, p, ws);
      pr.target_step = c.target_step;
      pr.seconds = std::chrono::duration<double>(now - t0).count();
      pr.steps_per_second = static_cast<double>(s.step - first) / pr.seconds;
      pr.eta_seconds = static_cast<double>(c.target_step - s.step) / pr.steps_per_second;
      c.progress(pr);
      last_progress = now;
    }
  }
  require_stable(s, p);
  res.steps = s.step - first;
  res.threads = governor.cap();
  res.fewest_threads = governor.fewest();
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  res.steps_per_second = res.seconds > 0.0 ? static_cast<double>(res.steps) / res.seconds : 0.0;
  if (res.stopped || !c.checkpoint_path.empty()) checkpoint();
  res.message = res.stopped ? "stopped on request; checkpoint written" : "completed";
  if (res.stopped && c.checkpoint_path.empty()) res.message = "stopped on request";
  return res;
}

}  // namespace granmod::dem
