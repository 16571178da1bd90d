// libFuzzer harness: the TOML configuration of `granmod study --config`
// (study::parse_study_config, which read_study_config applies to the file's text).
#include "fuzz_support.hpp"
#include "granmod/study/study_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  const std::string text(fuzz::as_text(data, size));
  return fuzz::expect_library_errors([&] {
    const study::StudyConfig c = study::parse_study_config(text, "fuzz.toml");
    (void)study::config_json(c);
  });
}
