// libFuzzer harness: the TOML settings of `granmod run`: --config files (checked as the options
// are) and the notes of checkpoints (resolved values), then resolved into DEM parameters as the
// run does. The parser, RunSettings::merge_toml, is internal to the CLI's cmd_run.cpp, so that
// file is compiled into this harness unchanged.
#include "../apps/granmod/cmd_run.cpp"  // NOLINT(bugprone-suspicious-include)
#include "fuzz_support.hpp"
#include "granmod/packing/lattice.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  static const dem::State state =
      dem::state_from_packing(packing::triangular_lattice(3, 4, 1.0, 0.01));
  const std::string text(fuzz::as_text(data, size));
  for (const bool from_user : {true, false}) {
    fuzz::expect_library_errors([&] {
      cli::RunSettings s;
      s.merge_toml(text, "fuzz.toml", from_user);
      (void)cli::settings_json(s);
      (void)cli::resolve(s, state);
    });
  }
  return 0;
}
