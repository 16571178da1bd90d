#pragma once
// Time-series index files for ParaView: the `.pvd` collection (VTKFile type="Collection") and
// the `.series` JSON ({"file-series-version": "1.0", "files": [{"name", "time"}]}), which is
// easier to rewrite as a run proceeds (also read by PyVista). File names are written as given,
// normally relative to the index file's directory.
#include <filesystem>
#include <string>
#include <vector>

namespace granmod::io {

struct TimeSeriesEntry {
  double time = 0.0;
  std::string file;
};

/// `note` (e.g. the provenance) goes in an XML comment after the declaration, as in the frames.
void write_pvd(const std::filesystem::path& path, const std::vector<TimeSeriesEntry>& entries,
               const std::string& note = {});
void write_series(const std::filesystem::path& path, const std::vector<TimeSeriesEntry>& entries);

/// The entries of an index written by write_pvd (by extension `.pvd`) or write_series; throws
/// InputError naming the file (and line) when it is not one.
std::vector<TimeSeriesEntry> read_time_series(const std::filesystem::path& path);

}  // namespace granmod::io
