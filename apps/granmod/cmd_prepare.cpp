// granmod prepare: a static packing at a target load-bearing coordination number Gamma_lb, by the
// paper's DEM routes (preparation::prepare_packing; docs/dem.md).
#include <omp.h>
#include <unistd.h>
#include <cstdint>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/prepare_json.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/preparation/prepare.hpp"
#include "stop_signal.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct PrepareOptions {
  std::string input;
  std::int64_t frame = -1;  // of a LAMMPS dump
  std::size_t particles = 0;
  double radius_cv = 0.25;
  std::uint64_t seed = 1;
  double target = 0.0;
  double tolerance = 0.02;
  double friction = -1.0;
  std::string route = "auto";
  bool newton_polish = false;
  double newton_start = 1e-4;
  std::string relaxation = "preconditioned";
  double precondition_from = 1e-4;
  double refine_from = 1e-6;
  double kn = 1.0;
  double kt_over_kn = 0.5;
  double skin = 0.3;
  double start_area_fraction = -1.0;
  double force_tolerance = 5e-10;
  double trial_tolerance = 1e-4;
  std::int64_t max_steps = 4'000'000;
  int threads = 0;
  std::string output;
  std::string format;
  std::string json;
  std::string checkpoint;
  std::string progress_file;
  double progress_minutes = 0.0;
  bool quiet = false;
};

void run_prepare(const CLI::App& sub, const PrepareOptions& o) {
  // the progress file is read too (to resume), as an output it may equal no other file
  io::check_output_paths({{"-o", o.output},
                          {"--json", o.json},
                          {"--checkpoint", o.checkpoint},
                          {"--progress-file", o.progress_file}},
                         {{"the input packing", o.input}});
  const io::PackingFormat format = output_format(o.output, o.format);
  if (o.input.empty() == (o.particles == 0)) {
    throw InputError(o.input.empty() ? "give an INPUT packing or --particles N"
                                     : "give an INPUT packing or --particles N, not both");
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  packing::Packing start;
  if (!o.input.empty()) {
    start = read_packing(o.input, o.frame).packing;
  } else {
    packing::GasParameters gas;
    gas.particles = o.particles;
    gas.radii.radius_cv = o.radius_cv;
    gas.seed = o.seed;
    start = packing::random_gas(gas);
  }
  preparation::PrepareParameters p;
  p.target = o.target;
  p.tolerance = o.tolerance;
  p.friction = o.friction;
  p.route = preparation::parse_route(o.route);
  if (o.friction >= 0.0 && preparation::resolved_route(p) == preparation::Route::frictionless) {
    throw InputError(fmt::format(
        "--friction applies to the frictional route only (target {} takes the frictionless "
        "route)",
        o.target));
  }
  p.newton_polish = o.newton_polish;
  p.newton_start = o.newton_start;
  p.preconditioned = o.relaxation == "preconditioned";
  p.precondition_from = o.precondition_from;
  p.refine_from = o.refine_from;
  p.kn = o.kn;
  p.kt_over_kn = o.kt_over_kn;
  p.skin = o.skin;
  p.start_area_fraction = o.start_area_fraction;
  p.force_tolerance = o.force_tolerance;
  p.trial_tolerance = o.trial_tolerance;
  p.max_steps = o.max_steps;
  p.progress_file = o.progress_file;
  p.progress_minutes = o.progress_minutes;
  p.keep_progress_file = true;  // removed below, once the results are written
  p.stop = install_stop_handlers();
  const bool live = !o.quiet && isatty(fileno(stderr));
  if (live) {
    // after each trial its result; while relaxing (once a second) the residual and steps so
    // far, with the last trial's Gamma_lb and pressure
    p.progress = [](const preparation::PrepareProgress& pr) {
      const std::string last =
          pr.relaxing && pr.trial == 1
              ? "relaxing"
              : fmt::format("{}Gamma_lb {:.4f}  p {:.3e}", pr.relaxing ? "relaxing; last " : "",
                            pr.gamma_lb, pr.pressure);
      fmt::print(stderr,
                 "\r\033[K[{:3d}] {:<28} phi {:.5f}  {}  residual {:.1e}  steps {} / {}  {:.0f} s",
                 pr.trial, pr.stage, pr.area_fraction, last, pr.residual, pr.steps, pr.max_steps,
                 pr.seconds);
      std::fflush(stderr);
    };
  }
  const preparation::PrepareResult r = preparation::prepare_packing(start, p);
  if (live) fmt::print(stderr, "\n");

  io::PackingData data;
  data.packing = r.packing;
  const dem::EquilibriumReport& e = r.report;
  const std::string what =
      fmt::format("prepare: Gamma_lb {:.6f} (target {}), route {}, mu {}, p {:.6g}, kn {}",
                  e.geometry.coordination_load_bearing, o.target, preparation::route_name(r.route),
                  r.friction, e.pressure, o.kn);
  const std::string note = file_note(sub, what, format);
  io::write_packing_file(o.output, data, format, note);
  if (!o.checkpoint.empty()) {
    // The checkpoint's note is what `granmod run --resume` reads: the law of the prepared state
    // as run settings (TOML), after the provenance as comments.
    std::string settings = "# " + file_note(sub, what, io::PackingFormat::native);
    for (std::size_t k = settings.find('\n'); k != std::string::npos;
         k = settings.find('\n', k + 1)) {
      settings.insert(k + 1, "# ");
    }
    settings += fmt::format("\nkn = {:.17g}\nkt = {:.17g}\nfriction = {:.17g}\n", r.law.kn,
                            r.law.kt, r.law.mu);
    dem::write_checkpoint(o.checkpoint, r.state, settings);
  }
  fmt::print("{}: {}\n", r.reached ? "prepared" : "NOT prepared", r.message);
  if (r.resumed) {
    fmt::print("  resumed from {} after {} trials\n", o.progress_file, r.resumed_trials);
  }
  fmt::print("  route {}, friction {}, kn {}, kt {}\n", preparation::route_name(r.route),
             r.friction, r.law.kn, r.law.kt);
  fmt::print("  pressure {:.6g} (compression positive), area fraction {:.6f}\n", e.pressure,
             e.geometry.area_fraction);
  fmt::print("  Gamma_all {:.4f}, Gamma_lb {:.4f}, rattlers {} of {}, contacts {}\n",
             e.geometry.coordination_all, e.geometry.coordination_load_bearing, e.geometry.rattlers,
             e.geometry.particles, e.geometry.contacts);
  fmt::print(
      "  residuals: max |F| / mean contact force {:.2e}, max |T|/R / mean contact force {:.2e}, "
      "kinetic energy {:.2e}\n",
      e.max_force_ratio, e.max_moment_ratio, e.kinetic_energy);
  fmt::print(
      "  {} FIRE steps ({} of them preconditioned, {} factorisations), {} trials, {:.1f} s\n",
      r.steps, r.preconditioned_steps, r.factorisations, r.trials.size(), r.seconds);
  if (r.refine_iterations > 0) {
    fmt::print("  {} compensated Newton steps{}\n", r.refine_iterations,
               r.packing.particles.has_low_parts()
                   ? "; centres written with 21 digits, their low parts included (docs/formats.md)"
                   : "");
  }
  fmt::print("wrote {} ({}){}\n", o.output, io::format_name(format),
             o.checkpoint.empty() ? "" : ", checkpoint " + o.checkpoint);
  if (!o.json.empty()) {
    io::Json doc = io::provenance_json(
        provenance(sub, o.particles ? std::optional(o.seed) : std::nullopt, true));
    doc["prepare"] = io::prepare_report_json(r, o.target);
    io::write_json(o.json, std::move(doc));
    fmt::print("wrote {}\n", o.json);
  }
  if (!o.progress_file.empty() && !r.resumable) {
    std::error_code ec;  // a file that cannot be removed only stays behind
    std::filesystem::remove(o.progress_file, ec);
  }
  if (!r.reached) {
    throw ComputeError(
        fmt::format("{} (best state written to {}{})", r.message, o.output,
                    r.resumable && !o.progress_file.empty()
                        ? "; the same command goes on from the progress file " + o.progress_file
                        : ""));
  }
}

}  // namespace

void add_prepare(CLI::App& app) {
  auto opts = std::make_shared<PrepareOptions>();
  CLI::App* sub = app.add_subcommand(
      "prepare", "Prepare a static packing at a target coordination number Gamma_lb (DEM)");
  sub->add_option("input", opts->input, "Starting packing (a gas or any packing)");
  add_frame_option(sub, opts->frame);
  sub->add_option("-n,--particles", opts->particles, "Start from a random gas of N disks")
      ->check(positive());
  sub->add_option("--radius-cv", opts->radius_cv, "Gas: coefficient of variation of the radius")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Gas: random seed")
      ->capture_default_str()
      ->check(seed_value());
  sub->add_option(
         "-g,--target-coordination", opts->target,
         "Target Gamma_lb (2 Nc_lb / N_lb after rattler removal): reached from about 3.2 to "
         "5.5; accepted in [2.5, 6]")
      ->required();
  sub->add_option("--tolerance", opts->tolerance, "Accepted |Gamma_lb - target|")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--friction", opts->friction,
                  "Friction coefficient of the frictional route (default: from the target)")
      ->check(non_negative());
  sub->add_flag("--newton-polish", opts->newton_polish,
                "Frictionless: final relaxation by Newton's method (CHOLMOD) before FIRE");
  sub->add_option("--newton-start", opts->newton_start,
                  "Frictionless with Newton: FIRE residual at which Newton's method takes over")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--relaxation", opts->relaxation,
                  "Frictionless relaxations: preconditioned (FIRE with the contact springs as "
                  "mass matrix, below --precondition-from) or fire (plain FIRE)")
      ->capture_default_str()
      ->check(CLI::IsMember({"preconditioned", "fire"}));
  sub->add_option("--precondition-from", opts->precondition_from,
                  "Residual at which preconditioned FIRE takes over from plain FIRE")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--refine-from", opts->refine_from,
                  "Frictionless final relaxation: FIRE residual at which the compensated Newton "
                  "refinement takes over (0: FIRE to --force-tolerance first)")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--route", opts->route, "auto, frictionless (Gamma >= 4) or frictional (< 4)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "frictionless", "frictional"}));
  sub->add_option("--kn", opts->kn, "Normal stiffness")->capture_default_str()->check(positive());
  sub->add_option("--kt-over-kn", opts->kt_over_kn,
                  "Tangential stiffness of the frictional compression")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--skin", opts->skin, "Verlet skin of the neighbour lists (length)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--start-area-fraction", opts->start_area_fraction,
                  "First trial area fraction (frictionless) or pre-compression (frictional)")
      ->check(unit_interval_open_closed());
  sub->add_option("--force-tolerance", opts->force_tolerance,
                  "Final max net force / mean contact force")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--trial-tolerance", opts->trial_tolerance,
                  "Max net force / mean contact force of the intermediate trial states")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--max-steps", opts->max_steps, "Budget of FIRE steps in total")
      ->capture_default_str()
      ->check(at_least_one());
  sub->add_option("--threads", opts->threads, "OpenMP threads (default: OMP_NUM_THREADS)")
      ->check(at_least_one());
  sub->add_option("--format", opts->format, "Output format: lammps or native")
      ->check(CLI::IsMember({"lammps", "native"}));
  sub->add_option("--json", opts->json, "Write the preparation report as JSON");
  sub->add_option("--progress-file", opts->progress_file,
                  "Keep the preparation's progress in this file (after each trial; removed when "
                  "the preparation is over for good): after an interruption or an exhausted "
                  "budget the same command goes on from it, bitwise exactly");
  sub->add_option("--progress-minutes", opts->progress_minutes,
                  "Write the progress file at most every M minutes (0: after every trial)")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--checkpoint", opts->checkpoint,
                  "Also write the final state (with tangential springs) as a checkpoint");
  sub->add_flag("-q,--quiet", opts->quiet, "No progress line on stderr");
  sub->add_option("-o,--output", opts->output, "Output packing file")->required();
  sub->callback([sub, opts] { run_prepare(*sub, *opts); });
}

}  // namespace granmod::cli
