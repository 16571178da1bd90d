#pragma once
// Shared by the libFuzzer harnesses. The library's own errors (InputError, ComputeError) are
// its answer to bad input and are caught; anything else that escapes (std::bad_alloc,
// std::out_of_range, ...) reaches std::terminate and is reported as a finding, like crashes,
// sanitizer reports, leaks, timeouts and excess memory.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "granmod/core/error.hpp"

namespace granmod::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs f, ignoring the library's expected errors.
template <class F>
int expect_library_errors(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const ComputeError&) {
  }
  return 0;
}

/// A file of this process (in TMPDIR) for parsers that only read from a path.
inline std::string scratch_path(std::string_view stem) {
  return (std::filesystem::temp_directory_path() /
          (std::string(stem) + "-" + std::to_string(::getpid())))
      .string();
}

inline void write_bytes(const std::string& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace granmod::fuzz
