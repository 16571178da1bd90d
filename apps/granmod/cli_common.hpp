#pragma once
// What every subcommand shares: reading a packing file, provenance of the invocation, and
// output-path handling.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "granmod/io/json_output.hpp"
#include "granmod/io/packing_data.hpp"
#include "granmod/io/packing_file.hpp"

namespace granmod::cli {

/// Reads a packing file of any format (picked from the content); `frame` picks a LAMMPS
/// dump's frame (io::read_packing_file).
io::PackingData read_packing(const std::string& path, std::int64_t frame = -1);
/// Adds `--frame N` (a LAMMPS dump's frame: 0 the first, negative from the end, default -1).
void add_frame_option(CLI::App* sub, std::int64_t& frame);

/// Runs f; a ComputeError it throws (e.g. "no load-bearing particles", a floppy network) comes
/// out with the input file's name in front, as the reading errors have it.
void naming_the_input(const std::string& path, const std::function<void()>& f);

/// The command line of a parsed subcommand, rebuilt from what was given: "granmod <sub> <args>"
/// (options in their definition order, values quoted where needed).
std::string command_line(const CLI::App& sub);
/// Every option of a parsed subcommand with its value (given or default), numbers as numbers.
io::Json parameters_json(const CLI::App& sub);
/// Provenance of a parsed subcommand (command line, parameters, seed when given).
io::Provenance provenance(const CLI::App& sub, std::optional<std::uint64_t> seed = std::nullopt,
                          bool has_stress = false);

/// The provenance note of a packing file written by subcommand `sub`: "granmod VERSION
/// <what>" and the command line (LAMMPS data: one title line, the two joined by " | "; native:
/// two comment lines).
std::string file_note(const CLI::App& sub, const std::string& what, io::PackingFormat format);

/// The provenance note of a CSV table or VTK file written by subcommand `sub` (io::write_csv,
/// io::write_*_vtp): "granmod VERSION (git REV, force loops L)", the command line, and
/// "parameters {...}" (every option with its value as JSON, the seed among them).
std::string output_note(const CLI::App& sub);

/// Option validators with short messages (CLI11's PositiveNumber quotes the largest double):
/// a finite number > 0, >= 0, in (0, 1], in [0, 1), or an integer >= 1.
CLI::Validator positive();
CLI::Validator non_negative();
CLI::Validator unit_interval_open_closed();
CLI::Validator unit_interval_closed_open();
CLI::Validator at_least_one();
/// Any finite number (a message that names the option instead of a later, anonymous failure).
CLI::Validator finite_number();
/// A count of steps: a decimal integer from `min` to 2^63 - 1 (CLI11 would clamp "1e23").
CLI::Validator step_count(std::int64_t min = 0);
/// A seed: a decimal integer from 0 to 2^64 - 1 (CLI11 would wrap "-1" to 2^64 - 1).
CLI::Validator seed_value();

/// Throws InputError unless `path` can be written (io::check_writable). A subcommand checks
/// all its files at once, before any work, with io::check_output_paths.
void check_output_path(const std::string& path);

/// The VTK file PREFIX_<part>.vtp of --vtk PREFIX ("" without a prefix).
std::string vtk_file(const std::string& prefix, const char* part);

/// The packing format for an output file: `format` ("lammps" or "native") when not empty, else
/// from the extension (.data/.lmp LAMMPS, .gmp/.txt native); throws InputError otherwise.
io::PackingFormat output_format(const std::string& path, const std::string& format);

}  // namespace granmod::cli
