// libFuzzer harness: the preparation's progress file as `granmod prepare --progress-file`
// reads it to resume (preparation::read_progress_file). The input is the record body
// (record_body.hpp).
#include "fuzz_support.hpp"
#include "granmod/preparation/progress_file.hpp"
#include "record_body.hpp"

namespace {

const granmod::fuzz::RecordHeader& header() {
  static const granmod::fuzz::RecordHeader h = [] {
    const std::string path = granmod::fuzz::scratch_path("granmod-fuzz-progress-ref");
    granmod::preparation::write_progress_file(path, granmod::preparation::PreparationProgress{});
    const std::string bytes = granmod::fuzz::read_bytes(path);
    std::filesystem::remove(path);
    return granmod::fuzz::header_of(bytes);
  }();
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmod;
  static const std::string path = fuzz::scratch_path("granmod-fuzz-progress");
  fuzz::write_record(path, header(), fuzz::as_text(data, size));
  return fuzz::expect_library_errors([&] { (void)preparation::read_progress_file(path); });
}
