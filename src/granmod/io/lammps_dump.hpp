#pragma once
// LAMMPS dump text (ecosystem.md section 2), read by OVITO and LAMMPS tools:
//  - `dump custom`-style particle snapshots with columns
//    id type radius x y z vx vy vz fx fy fz omegaz (positions wrapped into the box);
//  - `dump local`-style contact tables with named columns (ITEM: ENTRIES id1 id2 ...).
// BOX BOUNDS is `pp pp pp` for a rectangular cell, else `xy xz yz pp pp pp` with
// xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy). A general cell is rotated into the
// LAMMPS form first (lammps_frame.hpp), vectors with it.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "granmod/io/atomic_file.hpp"
#include "granmod/io/column.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::io {

/// Optional per-particle vectors of a snapshot; an empty span writes zeros.
struct DumpVectors {
  std::span<const double> vx, vy, omega, fx, fy;
};

void write_dump_frame(std::ostream& os, std::int64_t step, const packing::Packing& packing,
                      const DumpVectors& vectors = {});

/// The frames of the dump file `path` whose TIMESTEP is <= `step`, as written (the frames
/// before the first later one). Throws InputError naming the file and line when it is not a
/// dump of `ITEM: TIMESTEP` frames.
std::string dump_frames_through(const std::filesystem::path& path, std::int64_t step);

/// A trajectory of dump frames, written atomically as a whole: frames go to a temporary file
/// that close() renames onto the target (Mode::append starts from the target's old frames).
/// Destroying an unclosed trajectory leaves the target untouched.
class DumpTrajectory {
 public:
  explicit DumpTrajectory(const std::filesystem::path& path,
                          AtomicFile::Mode mode = AtomicFile::Mode::truncate)
      : file_(path, mode) {}
  /// Continues the trajectory at `path` (if it exists) after its frames up to `step`
  /// (dump_frames_through): a resumed run's trajectory ends as the uninterrupted run's.
  DumpTrajectory(const std::filesystem::path& path, std::int64_t step) : file_(path) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) file_.stream() << dump_frames_through(path, step);
  }
  void append(std::int64_t step, const packing::Packing& packing, const DumpVectors& vectors = {}) {
    write_dump_frame(file_.stream(), step, packing, vectors);
  }
  void close() { file_.commit(); }

 private:
  AtomicFile file_;
};

/// One `dump local` frame: ITEM: NUMBER OF ENTRIES, BOX BOUNDS, ENTRIES <names>, rows.
/// 3-component columns become <name>[1] <name>[2] <name>[3].
void write_dump_local_frame(std::ostream& os, std::int64_t step, const core::Cell& cell,
                            const std::vector<Column>& columns);
/// A single-frame `dump local` file, written atomically.
void write_dump_local(const std::filesystem::path& path, std::int64_t step, const core::Cell& cell,
                      const std::vector<Column>& columns);

}  // namespace granmod::io
