// libFuzzer harness: native packing files (io/native_format.hpp) through the entry of every
// packing command (io::parse_packing_text, as read_packing_file); LAMMPS inputs are left to
// fuzz_lammps_data.
#include "fuzz_support.hpp"
#include "granmod/io/packing_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  const std::string_view text = fuzz::as_text(data, size);
  if (io::detect_packing_format(text) != io::PackingFormat::native) return 0;
  return fuzz::expect_library_errors([&] { (void)io::parse_packing_text(text, "fuzz.gmp"); });
}
