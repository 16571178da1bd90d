#pragma once
// The configuration of `granmod study` (docs/study.md): every parameter with its default, read
// from an optional TOML file and command-line overrides, and written back in full into the
// results (study.json `configuration`) so that a study can be repeated exactly.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "granmod/io/json_output.hpp"

namespace granmod::study {

struct PackingConfig {
  std::size_t particles = 4000;
  // Log-normal CV of the radius: 0.28 comes closest to the paper's branch statistics (mean l /
  // mean d = 1.03, mean l^2 / mean d^2 = 1.15; measurements in docs/study.md).
  double radius_cv = 0.28;
  double gas_area_fraction = 0.5;  // random gas before compression
  std::vector<double> gamma_targets = {3.5, 4.0, 5.0};
  std::vector<std::uint64_t> seeds = {1};
};

struct PrepareConfig {
  double tolerance = 0.02;        // on Gamma_lb
  double friction = -1.0;         // < 0: chosen from the target
  double kt_over_kn = 0.5;        // during frictional compression
  double force_tolerance = 1e-9;  // the equilibrium criterion of the DEM issue
  std::int64_t max_steps = 4'000'000;
};

struct ModuliConfig {
  std::vector<double> kt_over_kn = {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0};
  std::vector<double> dem_kt_over_kn = {1.0};  // validated by quasi-static DEM
  double dem_force_tolerance = 1e-4;           // DEM relaxation: max |F| / mean contact force
  double eps0 = 1e-4;                          // DEM strain amplitude
  std::size_t bins = 18;                       // orientation bins of the group averages
};

struct TheoryConfig {
  std::vector<int> shells = {1, 2, 3};  // particle-centred shell(m)
  std::vector<int> pair_shells = {1};   // pair-centred shell(m)
};

struct ReportConfig {
  bool enabled = true;
  std::string python = "/usr/bin/python3";
  std::string scripts;              // folder of report.py; empty: the build's python/
  double picture_kt_over_kn = 0.5;  // fluctuation-field picture
};

struct StudyConfig {
  PackingConfig packing;
  PrepareConfig prepare;
  ModuliConfig moduli;
  TheoryConfig theory;
  ReportConfig report;
  std::filesystem::path cache;  // packing cache; empty: RESULTS_DIR/packings
};

/// Reads a TOML file over the defaults; unknown keys and wrong types are errors naming the file,
/// line and key. Then validates (validate_config).
StudyConfig read_study_config(const std::filesystem::path& path);
/// Parses TOML text (for tests); `name` appears in error messages.
StudyConfig parse_study_config(const std::string& text, const std::string& name);
/// Throws InputError for impossible values (empty grids, kt < 0, Gamma targets out of range...).
void validate_config(const StudyConfig& config);
/// Every parameter, nested as in the TOML file.
io::Json config_json(const StudyConfig& config);

}  // namespace granmod::study
