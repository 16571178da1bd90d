#pragma once
// Checkpoints: a native, bit-exact binary image of a State (DESIGN.md section 3): particles,
// velocities, forces of the last evaluation, cell and its rate, the measured stress, the Verlet
// list with its springs, rest overlaps and build reference, the step and time. Restoring it and
// continuing with the same parameters gives a trajectory bitwise identical to the uninterrupted
// one. Layout: magic "GRANMOD-CHECKPOINT", format version, then length-prefixed little-endian
// arrays, a free-text `note` (the caller's parameters), and an FNV-1a 64 checksum of everything
// before it. Written to PATH.tmp and renamed, so a crash never leaves a half-written file.
//
// CheckpointWriter / CheckpointReader are that encoding for other records built on it (the
// preparation's progress file, preparation/progress_file.hpp): the same arrays, states and checksum
// under the caller's magic and version.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "granmod/core/mat2.hpp"
#include "granmod/dem/state.hpp"

namespace granmod::dem {

inline constexpr int kCheckpointVersion = 1;

/// Builds a record in memory: plain values, arrays, strings, matrices and whole States.
class CheckpointWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s);
  void mat(const core::Mat2& m);
  void state(const State& s);
  /// Writes magic, version, the record and its checksum to path (atomically: PATH.tmp renamed).
  /// Throws InputError when the file cannot be written.
  void save(const std::string& path, const char* magic, std::int32_t version) const;

 private:
  std::string out_;
};

/// Reads a record written by CheckpointWriter; every error names the file.
class CheckpointReader {
 public:
  /// Reads and checks the file: magic, checksum and version (else InputError, which starts with
  /// `kind` and the path).
  CheckpointReader(const std::string& path, const char* magic, std::int32_t version,
                   const char* kind = "checkpoint");
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    need(sizeof(T));
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (end_ - pos_) / sizeof(T)) fail("array length beyond the end of the file");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), in_.data() + pos_, v.size() * sizeof(T));
    pos_ += v.size() * sizeof(T);
    return v;
  }
  std::string str();
  core::Mat2 mat();
  State state();
  /// Throws unless the whole record has been read.
  void finish() const;
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  void need(std::size_t n) const;
  /// Every size, index and value of a state read (else fail).
  void check_state(const State& s) const;
  std::string in_;
  std::string path_, kind_;
  std::size_t pos_ = 0, end_ = 0;
};

/// Writes the checkpoint atomically. Throws InputError when the file cannot be written.
void write_checkpoint(const std::string& path, const State& state, const std::string& note = "");

/// Reads a checkpoint; `note` receives the stored note. Throws InputError on a missing,
/// truncated, corrupted or wrong-version file.
State read_checkpoint(const std::string& path, std::string* note = nullptr);

}  // namespace granmod::dem
