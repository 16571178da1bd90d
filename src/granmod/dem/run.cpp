#include "granmod/dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/fire.hpp"

namespace granmod::dem {

RunProgress measure_progress(State& s, const DemParameters& p, ForceWorkspace& ws) {
  RunProgress r;
  r.step = s.step;
  r.pressure = -0.5 * static_stress(s, p.law).trace();
  const ForceResiduals f = force_residuals(s, ws);
  r.gamma_all =
      s.size() ? 2.0 * static_cast<double>(f.contacts) / static_cast<double>(s.size()) : 0.0;
  r.residual = f.mean_contact_force > 0.0 ? f.max_force / f.mean_contact_force : 0.0;
  r.kinetic_energy = kinetic_energy(s);
  return r;
}

RunResult run_dem(State& s, const DemParameters& p, const RunControl& c, ForceWorkspace& ws) {
  using Clock = std::chrono::steady_clock;
  // The clock starts after the first force evaluation (the list build and forces of the start
  // state), like LAMMPS's "Loop time", which excludes the setup of `run`.
  if (!s.forces_valid) prepare_forces(s, p, ws);
  const auto t0 = Clock::now();
  auto last_progress = t0, last_checkpoint = t0;
  const std::int64_t first = s.step;
  RunResult res;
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
    verlet_step(s, p, ws);
    if (c.observer && c.observe_every > 0 && s.step % c.observe_every == 0) c.observer(s);
    const auto now = Clock::now();
    if ((c.checkpoint_every_steps > 0 && s.step % c.checkpoint_every_steps == 0) ||
        (c.checkpoint_every_seconds > 0.0 &&
         std::chrono::duration<double>(now - last_checkpoint).count() >=
             c.checkpoint_every_seconds)) {
      checkpoint();
    }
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
  res.steps = s.step - first;
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  res.steps_per_second = res.seconds > 0.0 ? static_cast<double>(res.steps) / res.seconds : 0.0;
  if (res.stopped || !c.checkpoint_path.empty()) checkpoint();
  res.message = res.stopped ? "stopped on request; checkpoint written" : "completed";
  if (res.stopped && c.checkpoint_path.empty()) res.message = "stopped on request";
  return res;
}

}  // namespace granmod::dem
