#pragma once
// Reading LAMMPS `dump custom` text, as LAMMPS and `granmod run --trajectory` write it, one
// frame at a time from a stream (docs/formats.md, "LAMMPS dump text"). A frame is
//   ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS [xy xz yz] pp pp pp / ATOMS <columns>
// (ITEM: UNITS and ITEM: TIME are accepted and ignored). Columns in any order: `id`, `radius` or
// `diameter`, a position pair (xu yu, x y, xsu ysu or xs ys, in that preference; wrapped ones
// unwrapped with ix iy when present), optional `mass` (area density mass / (pi R^2), else 1)
// and `vx vy [omegaz]`; other columns are ignored, z too. A triclinic box's bounding box
// (xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy)) is converted back to xlo xhi.
// Particles come sorted by id. Errors: InputError "<name>:<line>: <item>: <problem>".
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

#include "granmod/io/packing_data.hpp"

namespace granmod::io {

struct DumpFrame {
  std::int64_t step = 0;  // the frame's TIMESTEP
  PackingData data;
};

class DumpReader {
 public:
  /// `name` prefixes error messages (normally the path).
  DumpReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  /// The next frame; nullopt at the end of the input (only blank lines left).
  std::optional<DumpFrame> next();
  /// Passes over the next frame, checking its items and row count only; false at the end.
  bool skip();
  /// Frames read or skipped so far.
  std::size_t frames() const { return frames_; }

 private:
  std::optional<DumpFrame> frame(bool keep);
  bool read_line();
  [[noreturn]] void fail(std::string_view item, std::string_view message) const;

  std::istream& in_;
  std::string name_;
  std::string line_;
  std::size_t number_ = 0;
  std::size_t frames_ = 0;
};

/// A dump file opened for reading frame by frame (InputError when it cannot be opened).
class DumpFile {
 public:
  explicit DumpFile(const std::filesystem::path& path);
  DumpFile(DumpFile&&) = delete;  // reader_ refers to in_
  std::optional<DumpFrame> next() { return reader_.next(); }
  bool skip() { return reader_.skip(); }
  std::size_t frames() const { return reader_.frames(); }

 private:
  std::ifstream in_;
  DumpReader reader_;
};

/// True when the first non-blank line starts with "ITEM:".
bool looks_like_dump(std::string_view text);

/// Frame `index` of the dump file `path`: 0 the first, negative counts from the end (-1 the
/// last). Out of range: InputError naming the file and its number of frames.
DumpFrame read_dump_frame(const std::filesystem::path& path, std::int64_t index);

}  // namespace granmod::io
