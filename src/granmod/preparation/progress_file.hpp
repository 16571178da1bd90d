#pragma once
// The preparation's progress file: everything prepare_packing needs to go on from the last
// trial boundary (the search of its route, the best state so far, the counters and the trial
// log), so that an interrupted preparation resumed from it ends bitwise identical to an
// uninterrupted one. Written with dem::CheckpointWriter (length-prefixed binary arrays and
// States, FNV-1a checksum, atomic rename; docs/formats.md) under the magic
// "GRANMOD-PREPARATION". It also holds a fingerprint of the parameters and of the starting
// packing, so that it only resumes the preparation that wrote it.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "granmod/dem/contact_law.hpp"
#include "granmod/dem/state.hpp"
#include "granmod/packing/particles.hpp"
#include "granmod/preparation/prepare.hpp"

namespace granmod::preparation {

/// The frictionless route between two trials.
struct FrictionlessSearch {
  dem::State s;                                         // the state the next trial starts from
  double phi = 0.0;                                     // the next trial's area fraction
  int trial = 0;                                        // trials done
  std::optional<std::pair<double, double>> prev;        // (phi, (Gamma - 4)^2) of a jammed trial
  std::optional<std::pair<dem::State, double>> jammed;  // the last jammed state and its phi
};

/// The frictional route between two trials.
struct FrictionalSearch {
  bool pre_compressed = false;  // the frictionless pre-compression is done (into `pre`)
  dem::State pre;
  double mu = 0.0;
  int attempt = 0;               // of the friction increases
  bool attempt_started = false;  // s, below, phi, phi_below, step and prev belong to `attempt`
  dem::State s, below;           // the next trial's start; the last state below the target
  double phi = 0.0, phi_below = 0.0, step = 0.0;
  std::optional<std::pair<double, double>> prev;  // (phi, Gamma) of a jammed trial
  int trial = 0;
};

/// What the progress file holds.
struct PreparationProgress {
  std::string fingerprint;  // preparation_fingerprint of the run that wrote it
  Route route = Route::frictionless;
  FrictionlessSearch frictionless;
  FrictionalSearch frictional;
  std::optional<dem::State> best;  // the state closest to the target so far
  double best_miss = 1e300;
  dem::ContactLaw best_law, law;  // the best state's law; the current law
  std::int64_t steps = 0;         // FIRE steps so far
  double seconds = 0.0;           // wall time so far
  double friction = 0.0;
  std::vector<PrepareTrial> trials;
  int newton_iterations = 0, refine_iterations = 0, factorisations = 0;
  std::int64_t preconditioned_steps = 0;
};

/// The parameters that decide the trajectory (not the limits max_steps and max_trials, the
/// threads or the callbacks), a checksum of the starting packing and the build (version, git
/// revision, force loops: the last bits of a trajectory depend on them), as "name=value" lines.
std::string preparation_fingerprint(const PrepareParameters& p, const packing::Packing& start);

/// Throws InputError naming the first parameter in which `stored` (read from `path`) and
/// `wanted` differ.
void check_fingerprint(const std::string& path, const std::string& stored,
                       const std::string& wanted);

/// Writes the progress file atomically (PATH.tmp, renamed).
void write_progress_file(const std::string& path, const PreparationProgress& progress);

/// Reads a progress file; InputError on a missing, truncated, corrupted or foreign file.
PreparationProgress read_progress_file(const std::string& path);

}  // namespace granmod::preparation
