#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/text_reader.hpp"
#include "granmod/version.hpp"

namespace granmod::cli {

io::PackingData read_packing(const std::string& path, std::int64_t frame) {
  return io::read_packing_file(path, frame);
}

void add_frame_option(CLI::App* sub, std::int64_t& frame) {
  sub->add_option("--frame", frame,
                  "Frame of a LAMMPS dump: 0 the first, negative from the end (-1 the last)")
      ->capture_default_str();
}

namespace {

std::string quoted(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\n'\"\\$`*?;&|<>()") == std::string::npos) return s;
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string option_key(const CLI::Option* opt) {
  if (!opt->get_lnames().empty()) return opt->get_lnames().front();
  if (!opt->get_snames().empty()) return opt->get_snames().front();
  return opt->get_name();
}

bool is_flag(const CLI::Option* opt) {
  return opt->get_expected_max() == 0;  // add_flag sets expected(0)
}

/// A validator accepting a finite number for which `ok` holds, else "must be DESCRIPTION".
template <class Ok>
CLI::Validator number_validator(const char* description, Ok ok) {
  return CLI::Validator(
      [description, ok](std::string& text) -> std::string {
        const std::optional<double> v = io::parse_double(text);
        const std::string got = io::excerpt(text);
        if (!v) return fmt::format("must be a number (got '{}')", got);
        if (!std::isfinite(*v)) return fmt::format("must be finite (got {})", got);
        if (*v != 0.0 && !std::isnormal(*v)) {
          return fmt::format("must be 0 or of magnitude at least {:.4g} (got {})",
                             std::numeric_limits<double>::min(), got);
        }
        if (!ok(*v)) return fmt::format("must be {} (got {})", description, got);
        return {};
      },
      description);
}

}  // namespace

CLI::Validator positive() {
  return number_validator("> 0", [](double v) { return v > 0.0; });
}
CLI::Validator non_negative() {
  return number_validator(">= 0", [](double v) { return v >= 0.0; });
}
CLI::Validator unit_interval_open_closed() {
  return number_validator("in (0, 1]", [](double v) { return v > 0.0 && v <= 1.0; });
}
CLI::Validator unit_interval_closed_open() {
  return number_validator("in [0, 1)", [](double v) { return v >= 0.0 && v < 1.0; });
}
CLI::Validator at_least_one() {
  // below 2^63: CLI11 would clamp a larger count silently
  return number_validator(">= 1 and an integer below 2^63", [](double v) {
    return v >= 1.0 && v == std::floor(v) && v < 9223372036854775808.0;
  });
}
CLI::Validator finite_number() {
  return number_validator("a finite number", [](double) { return true; });
}

CLI::Validator step_count(std::int64_t min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        const std::optional<std::int64_t> v = io::parse_int(text);
        if (!v || *v < min) {
          return fmt::format("must be >= {} and an integer up to {} (got '{}')", min,
                             std::numeric_limits<std::int64_t>::max(), io::excerpt(text));
        }
        return {};
      },
      fmt::format("{} to 2^63 - 1", min));
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        // 20 digits: at most 18446744073709551615
        if (!digits || (text.size() == 20 && text > "18446744073709551615")) {
          return fmt::format("must be an integer from 0 to 18446744073709551615 (got {})", text);
        }
        return {};
      },
      "0 to 2^64 - 1");
}

std::string command_line(const CLI::App& sub) {
  std::string line = "granmod " + sub.get_name();
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->count() == 0 || opt->get_name() == "--help" || opt->get_name().empty()) continue;
    if (opt->get_positional() && opt->get_lnames().empty() && opt->get_snames().empty()) {
      for (const std::string& r : opt->results()) line += " " + quoted(r);
      continue;
    }
    const std::string flag = "--" + option_key(opt);
    if (is_flag(opt)) {
      line += " " + flag;
      continue;
    }
    const std::vector<std::string>& rs = opt->results();
    if (opt->get_delimiter() != '\0') {  // e.g. --seeds 1,2,3, as given
      std::string joined;
      for (std::size_t k = 0; k < rs.size(); ++k) {
        joined += (k > 0 ? std::string(1, opt->get_delimiter()) : "") + rs[k];
      }
      line += " " + flag + " " + quoted(std::as_const(joined));
      continue;
    }
    // Each occurrence with its values (--strain-rate xx xy yx yy once, not four times).
    const auto per = static_cast<std::size_t>(std::max(1, opt->get_items_expected_max()));
    for (std::size_t k = 0; k < rs.size(); ++k) {
      if (k % per == 0) line += " " + flag;
      line += " " + quoted(rs[k]);
    }
  }
  return line;
}

std::string file_note(const CLI::App& sub, const std::string& what, io::PackingFormat format) {
  const std::string note = fmt::format("granmod {} {}", granmod::version, what);
  return note + (format == io::PackingFormat::native ? "\n" : " | ") + command_line(sub);
}

io::Json parameters_json(const CLI::App& sub) {
  io::Json j = io::Json::object();
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->get_name() == "--help" || opt->get_name().empty()) continue;
    const std::string key =
        opt->get_positional() && opt->get_lnames().empty() ? opt->get_name() : option_key(opt);
    if (is_flag(opt)) {
      j[key] = opt->count() > 0;
      continue;
    }
    std::string value;
    if (opt->count() > 0) {
      const auto& r = opt->results();
      for (std::size_t k = 0; k < r.size(); ++k) {
        if (k > 0) value.push_back(',');
        value += r[k];
      }
    } else {
      value = opt->get_default_str();
    }
    if (value.empty() && opt->count() == 0) {
      j[key] = nullptr;
    } else if (const auto i = io::parse_int(value)) {
      j[key] = *i;
    } else if (const auto d = io::parse_double(value)) {
      j[key] = *d;
    } else {
      j[key] = value;
    }
  }
  return j;
}

io::Provenance provenance(const CLI::App& sub, std::optional<std::uint64_t> seed, bool has_stress) {
  io::Provenance p;
  p.command = command_line(sub);
  p.parameters = parameters_json(sub);
  p.seed = seed;
  p.has_stress = has_stress;
  p.force_loops = dem::automatic_loops_name();
  return p;
}

std::string output_note(const CLI::App& sub) {
  // One line each: control characters of the command line (an argument may hold a newline)
  // become '?'; invalid UTF-8 in the parameters is replaced.
  std::string command = command_line(sub);
  for (char& c : command) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return fmt::format("granmod {} (git {}, force loops {})\n{}\nparameters {}", granmod::version,
                     granmod::git_revision, dem::automatic_loops_name(), command,
                     parameters_json(sub).dump(-1, ' ', false, io::Json::error_handler_t::replace));
}

void naming_the_input(const std::string& path, const std::function<void()>& f) {
  try {
    f();
  } catch (const ComputeError& e) {
    throw ComputeError(fmt::format("{}: {}", path, e.what()));
  }
}

void check_output_path(const std::string& path) {
  io::check_writable({"", path});
}

std::string vtk_file(const std::string& prefix, const char* part) {
  return prefix.empty() ? std::string() : fmt::format("{}_{}.vtp", prefix, part);
}

io::PackingFormat output_format(const std::string& path, const std::string& format) {
  if (!format.empty()) return io::parse_packing_format(format);
  if (const auto f = io::format_from_extension(path)) return *f;
  throw InputError(fmt::format(
      "cannot tell the format of '{}' from its extension (use .data/.lmp for LAMMPS, .gmp/.txt "
      "for native, or --format)",
      path));
}

}  // namespace granmod::cli
