// granmod generate: a random non-overlapping gas of log-normal disks (packing::random_gas).
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/text_reader.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/version.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct GenerateOptions {
  std::size_t particles = 0;
  double radius_cv = 0.25;
  std::uint64_t seed = 1;
  double area_fraction = 0.5;
  double mean_diameter = 1.0;
  std::string truncate;
  double aspect_ratio = 1.0;
  std::string format;
  std::string output;
};

// "MIN,MAX": bounds on R / mean(R).
void parse_truncation(const std::string& text, packing::RadiusDistribution& dist) {
  const std::size_t comma = text.find(',');
  const auto lo =
      comma == std::string::npos ? std::nullopt : io::parse_double(text.substr(0, comma));
  const auto hi =
      comma == std::string::npos ? std::nullopt : io::parse_double(text.substr(comma + 1));
  if (!lo || !hi || !(*lo >= 0.0) || !(*hi > *lo) || !(*hi > 1.0) || !(*lo < 1.0)) {
    throw InputError(fmt::format(
        "--truncate '{}': expected MIN,MAX with 0 <= MIN < 1 < MAX (bounds on R / mean R)", text));
  }
  dist.min_ratio = *lo;
  dist.max_ratio = *hi;
}

void run_generate(const CLI::App& sub, const GenerateOptions& o) {
  io::check_output_paths({{"-o", o.output}});
  const io::PackingFormat format = output_format(o.output, o.format);
  packing::GasParameters gas;
  gas.particles = o.particles;
  gas.radii.mean_diameter = o.mean_diameter;
  gas.radii.radius_cv = o.radius_cv;
  if (!o.truncate.empty()) parse_truncation(o.truncate, gas.radii);
  gas.area_fraction = o.area_fraction;
  gas.aspect_ratio = o.aspect_ratio;
  gas.seed = o.seed;
  io::PackingData data;
  data.packing = packing::random_gas(gas);
  const std::string what =
      fmt::format("generate: {} disks, radius_cv {}, area_fraction {}, mean_diameter {}, seed {}",
                  o.particles, o.radius_cv, o.area_fraction, o.mean_diameter, o.seed);
  io::write_packing_file(o.output, data, format, file_note(sub, what, format));
  const core::Mat2& h = data.packing.cell.h();
  fmt::print(
      "generated {} disks (seed {}): cell {:.6g} x {:.6g}, area fraction {:.6g}, mean diameter "
      "{:.6g}\nwrote {} ({})\n",
      data.packing.particles.size(), o.seed, h.xx, h.yy, packing::area_fraction(data.packing),
      packing::mean_diameter(data.packing.particles), o.output, io::format_name(format));
}

}  // namespace

void add_generate(CLI::App& app) {
  auto opts = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Write a random non-overlapping gas of log-normal disks in a periodic cell");
  sub->add_option("-n,--particles", opts->particles, "Number of disks")
      ->required()
      ->check(positive());
  sub->add_option("--radius-cv", opts->radius_cv, "Coefficient of variation of the radius")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--seed", opts->seed, "Random seed (same seed, same packing on any machine)")
      ->capture_default_str()
      ->check(seed_value());
  sub->add_option("--area-fraction", opts->area_fraction,
                  "Area fraction of the disks, below 0.7 (random placement; prepare compresses)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--mean-diameter", opts->mean_diameter, "Mean diameter (exact over the sample)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--truncate", opts->truncate,
                  "MIN,MAX: redraw radii with R/mean(R) outside [MIN, MAX]");
  sub->add_option("--aspect-ratio", opts->aspect_ratio, "Cell aspect ratio ly/lx")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--format", opts->format,
                  "Output format: lammps or native (default: from the extension, .data/.lmp "
                  "LAMMPS, .gmp/.txt native)")
      ->check(CLI::IsMember({"lammps", "native"}));
  sub->add_option("-o,--output", opts->output, "Output packing file")->required();
  sub->callback([sub, opts] { run_generate(*sub, *opts); });
}

}  // namespace granmod::cli
