// libFuzzer harness: LAMMPS data files through the entry of every packing command
// (io::parse_packing_text, as read_packing_file); native-format inputs are left to
// fuzz_native_packing.
#include "fuzz_support.hpp"
#include "granmod/io/packing_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  const std::string_view text = fuzz::as_text(data, size);
  if (io::detect_packing_format(text) != io::PackingFormat::lammps_data) return 0;
  return fuzz::expect_library_errors([&] { (void)io::parse_packing_text(text, "fuzz.data"); });
}
