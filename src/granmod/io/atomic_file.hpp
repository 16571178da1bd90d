#pragma once
// Atomic output (DESIGN.md section 3: "every output file is written atomically"): a writer fills
// a temporary file in the target's directory, which is renamed over the target only once it has
// been written completely. On any failure the temporary is removed, so no partial output is
// ever left behind. The temporary is named ".NAME.tmp-PID-STAMP-K"; those of NAME that a killed
// process left (its PID no longer live, or reused by a process started after the file was last
// written) are removed when NAME is next written.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iosfwd>

namespace granmod::io {

class AtomicFile {
 public:
  enum class Mode {
    truncate,  // the target's old content (if any) is replaced
    append,    // the temporary starts as a copy of the target, if it exists
  };
  /// Creates the temporary next to `target`. Throws InputError when the directory does not exist
  /// or is not writable.
  explicit AtomicFile(std::filesystem::path target, Mode mode = Mode::truncate);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary unless commit() succeeded.
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  /// Flushes, checks the stream, closes and renames onto the target. Throws InputError on a
  /// write failure (after removing the temporary).
  void commit();

 private:
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `target` atomically: calls write(stream) and commits; any exception from `write`
/// removes the temporary and propagates.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(std::ostream&)>& write);

}  // namespace granmod::io
