// granmod study: reproduce the paper end to end (packings, moduli, theories, figures, report).
#include <unistd.h>

#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/study/run_study.hpp"
#include "stop_signal.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct StudyOptions {
  std::string config;
  std::string output;
  std::size_t particles = 0;
  std::vector<std::uint64_t> seeds;
  bool no_report = false;
  bool quiet = false;
};

void run_study_command(const CLI::App& sub, const StudyOptions& o) {
  study::StudyConfig config;
  if (!o.config.empty()) config = study::read_study_config(o.config);
  if (o.particles > 0) config.packing.particles = o.particles;
  if (!o.seeds.empty()) config.packing.seeds = o.seeds;
  if (o.no_report) config.report.enabled = false;
  study::validate_config(config);
  io::check_output_directory({"-o", o.output});
  if (!config.cache.empty()) io::check_output_directory({o.config + ": cache", config.cache});
  study::StudyRun run;
  run.results_dir = o.output;
  run.command = command_line(sub);
  run.stop = install_stop_handlers();
  const bool tty = isatty(fileno(stderr)) != 0;
  if (!o.quiet) {
    // a line per stage; on a terminal also where a preparation is (updated once a second)
    run.progress = [tty](const study::StudyProgress& p) {
      if (!p.detail.empty() && !tty) return;
      fmt::print(stderr, "{}[{}/{}] {} ({:.1f} s){}{}", tty ? "\r\033[K" : "", p.done + 1, p.total,
                 p.stage, p.elapsed_s, p.detail.empty() ? "" : ": " + p.detail, tty ? "" : "\n");
      std::fflush(stderr);
    };
  }
  const study::StudySummary s = study::run_study(config, run);
  if (!o.quiet && tty) fmt::print(stderr, "\n");
  for (const std::string& w : s.warnings) fmt::print(stderr, "granmod: warning: {}\n", w);
  fmt::print("study: {} packings ({} from the cache), {} moduli rows, {:.1f} s\n", s.packings,
             s.cache_hits, s.moduli_rows, s.total_seconds);
  fmt::print("results in {}{}\n", o.output,
             s.report.empty() ? "" : fmt::format(" (report: {})", s.report.string()));
}

}  // namespace

void add_study(CLI::App& app) {
  auto opts = std::make_shared<StudyOptions>();
  CLI::App* sub = app.add_subcommand(
      "study", "Reproduce the paper: packings, moduli, theories, figures and report");
  sub->add_option("--config", opts->config,
                  "TOML configuration (docs/study.md); defaults otherwise")
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output, "Results folder (created, with any missing parents)")
      ->required();
  sub->add_option("--particles", opts->particles,
                  "Disks per packing (overrides the configuration; the paper: 50000)")
      ->check(at_least_one());
  sub->add_option("--seeds", opts->seeds, "Seeds (overrides the configuration), e.g. 1,2,3")
      ->delimiter(',')
      ->check(seed_value());
  sub->add_flag("--no-report", opts->no_report, "Write the tables only (no figures or report)");
  sub->add_flag("-q,--quiet", opts->quiet, "No progress lines");
  sub->callback([sub, opts] { run_study_command(*sub, *opts); });
}

}  // namespace granmod::cli
