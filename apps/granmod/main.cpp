// The granmod command line (DESIGN.md section 3). Each subcommand lives in cmd_<name>.cpp and is
// registered by one add_<name>(app) call below. Errors become ONE line on stderr,
// "granmod: error: <message>", with exit code 2 for usage and input errors and 1 for
// computation errors.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/version.hpp"
#include "subcommands.hpp"

namespace {

int fail(int code, const std::string& message) {
  // One line, no control characters (a message may quote an input file or an argument).
  std::string line;
  for (char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t') {
      line += ' ';
    } else if (u < 0x20 || u == 0x7f) {
      line += fmt::format("\\x{:02x}", u);
    } else {
      line += c;
    }
  }
  fmt::print(stderr, "granmod: error: {}\n", line);
  return code;
}

/// The command line; main() only adds the last guard (an exception thrown while the
/// subcommands are registered, or a failure to print the error line).
int run(int argc, char** argv) {
  CLI::App app{"granmod: micromechanics and elastic moduli of 2D granular assemblies of disks",
               "granmod"};
  app.set_version_flag("--version",
                       fmt::format("granmod {} (git {}; DEM force loops: {})", granmod::version,
                                   granmod::git_revision, granmod::dem::automatic_loops_name()));
  app.require_subcommand(1);
  app.fallthrough(false);
  granmod::cli::add_generate(app);
  granmod::cli::add_info(app);
  granmod::cli::add_prepare(app);
  granmod::cli::add_run(app);
  granmod::cli::add_moduli(app);
  granmod::cli::add_theory(app);
  granmod::cli::add_study(app);
  try {
    if (argc > 1 && argv[1][0] != '-') {  // name an unknown subcommand (CLI11 would not)
      std::string known;
      bool found = false;
      for (const CLI::App* sub : app.get_subcommands({})) {
        found = found || sub->get_name() == argv[1];
        if (!known.empty()) known += ", ";
        known += sub->get_name();
      }
      if (!found) {
        return fail(2, fmt::format("unknown subcommand '{}' (known: {}; see granmod --help)",
                                   argv[1], known));
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(2, fmt::format("{} (see granmod --help)", e.what()));
  } catch (const granmod::InputError& e) {
    return fail(2, e.what());
  } catch (const granmod::ComputeError& e) {
    return fail(1, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    std::fputs("granmod: error: unexpected failure\n", stderr);
    return 1;
  }
}
