#pragma once
// One function per subcommand (one file each, cmd_<name>.cpp): add_<name>(app) creates the
// subcommand with its options and a callback that does the work. main.cpp calls each once.
namespace CLI {
class App;
}

namespace granmod::cli {

void add_generate(CLI::App& app);
void add_info(CLI::App& app);
void add_prepare(CLI::App& app);
void add_run(CLI::App& app);
void add_moduli(CLI::App& app);
void add_theory(CLI::App& app);
void add_study(CLI::App& app);

}  // namespace granmod::cli
