// libFuzzer harness: LAMMPS dump frames (io/lammps_dump_read.hpp), every frame of the input
// through io::DumpReader, the stream reader behind read_packing_file and read_dump_frames.
// Seeds corpus/lammps_dump/, keywords dict/lammps_dump.dict. Built with the other harnesses
// (fuzz/CMakeLists.txt, fuzz_support.hpp):
//   granmod_add_fuzzer(fuzz_lammps_dump SOURCES fuzz_lammps_dump.cpp LIBS granmod_io)
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "granmod/io/lammps_dump_read.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  std::istringstream in{std::string(fuzz::as_text(data, size))};
  return fuzz::expect_library_errors([&] {
    io::DumpReader reader(in, "fuzz.dump");
    // Alternate full reads and skips, so that both paths see every kind of frame.
    for (bool keep = size % 2 == 0; keep ? reader.next().has_value() : reader.skip();
         keep = !keep) {
    }
  });
}
