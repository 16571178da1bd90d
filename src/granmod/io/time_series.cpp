#include "granmod/io/time_series.hpp"

#include <cmath>
#include <iterator>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/io/vtk.hpp"

namespace granmod::io {

namespace {

void check(const std::filesystem::path& path, const std::vector<TimeSeriesEntry>& entries) {
  for (const TimeSeriesEntry& e : entries) {
    if (!std::isfinite(e.time)) {
      throw InputError(
          fmt::format("cannot write '{}': time of '{}' is not finite", path.string(), e.file));
    }
    if (e.file.find_first_of("\"<>&") != std::string::npos) {
      throw InputError(fmt::format("cannot write '{}': unsupported character in file name '{}'",
                                   path.string(), e.file));
    }
  }
}

}  // namespace

void write_pvd(const std::filesystem::path& path, const std::vector<TimeSeriesEntry>& entries,
               const std::string& note) {
  check(path, entries);
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n{}<VTKFile type=\"Collection\" version=\"1.0\" "
                 "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <Collection>\n",
                 xml_comment(note));
  for (const TimeSeriesEntry& e : entries) {
    fmt::format_to(out, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   e.time, e.file);
  }
  fmt::format_to(out, "  </Collection>\n</VTKFile>\n");
  write_atomically(
      path, [&](std::ostream& os) { os.write(b.data(), static_cast<std::streamsize>(b.size())); });
}

void write_series(const std::filesystem::path& path, const std::vector<TimeSeriesEntry>& entries) {
  check(path, entries);
  nlohmann::ordered_json doc;
  doc["file-series-version"] = "1.0";
  doc["files"] = nlohmann::ordered_json::array();
  for (const TimeSeriesEntry& e : entries) {
    doc["files"].push_back({{"name", e.file}, {"time", e.time}});
  }
  write_atomically(path, [&](std::ostream& os) { os << doc.dump(2) << '\n'; });
}

}  // namespace granmod::io
