// libFuzzer harness: DEM checkpoints as `granmod run --resume` reads them (dem::read_checkpoint,
// with its note). The input is the record body (record_body.hpp).
#include "fuzz_support.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "record_body.hpp"

namespace {

const granmod::fuzz::RecordHeader& header() {
  static const granmod::fuzz::RecordHeader h = [] {
    const std::string path = granmod::fuzz::scratch_path("granmod-fuzz-checkpoint-ref");
    granmod::dem::write_checkpoint(path, granmod::dem::State{});
    const std::string bytes = granmod::fuzz::read_bytes(path);
    std::filesystem::remove(path);
    return granmod::fuzz::header_of(bytes);
  }();
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  static const std::string path = fuzz::scratch_path("granmod-fuzz-checkpoint");
  fuzz::write_record(path, header(), fuzz::as_text(data, size));
  return fuzz::expect_library_errors([&] {
    std::string note;
    (void)dem::read_checkpoint(path, &note);
  });
}
