#pragma once
// A plain DEM run: velocity-Verlet steps until state.step reaches a target, with observers
// (trajectory writers get a const State&), periodic progress reports, checkpoints every K steps
// and/or every T seconds, and a stop-request callback polled every step (the CLI's signal flag),
// after which a final checkpoint is written so that the run can be resumed exactly.
#include <cstdint>
#include <functional>
#include <string>

#include "granmod/dem/integrator.hpp"
#include "granmod/dem/thread_governor.hpp"

namespace granmod::dem {

struct RunProgress {
  std::int64_t step = 0, target_step = 0;
  double seconds = 0.0;  // since the start of this run
  double steps_per_second = 0.0;
  double eta_seconds = 0.0;
  double pressure = 0.0;   // compression positive
  double gamma_all = 0.0;  // 2 (pairs in touch) / N
  double residual = 0.0;   // max |F_i| / mean contact force
  double kinetic_energy = 0.0;
};

struct RunControl {
  std::int64_t target_step = 0;    // run until state.step == target_step
  std::int64_t observe_every = 0;  // call observer every K steps (0: never)
  std::function<void(const State&)> observer;
  double progress_seconds = 1.0;  // progress callback period (wall clock)
  std::function<void(const RunProgress&)> progress;
  std::int64_t checkpoint_every_steps = 0;
  double checkpoint_every_seconds = 0.0;
  std::string checkpoint_path;  // empty: no checkpoints
  std::string checkpoint_note;  // stored in each checkpoint (the run parameters)
  std::function<bool()> stop;   // polled every step
  // Threads: up to omp_get_max_threads(), fewer while other processes keep the CPUs busy
  // (ThreadGovernor; false: exactly omp_get_max_threads(), e.g. an explicit --threads).
  bool adapt_threads = true;
  std::function<CpuSample()> cpu_sampler = sample_cpus;  // where the CPU times come from
  double thread_period = 0.1;                            // seconds between two samples
};

struct RunResult {
  std::int64_t steps = 0;  // steps done by this call
  double seconds = 0.0;    // of the stepping loop (after the first force evaluation)
  double steps_per_second = 0.0;
  bool stopped = false;  // ended by the stop request
  int checkpoints = 0;
  int threads = 1;         // omp_get_max_threads() of the caller: the most used
  int fewest_threads = 1;  // the fewest used (< threads: the CPUs were busy)
  std::string message;
};

/// The progress figures of the current state (recomputes the stress; O(pairs)).
RunProgress measure_progress(State& state, const DemParameters& params, ForceWorkspace& ws);

RunResult run_dem(State& state, const DemParameters& params, const RunControl& control,
                  ForceWorkspace& ws);

}  // namespace granmod::dem
