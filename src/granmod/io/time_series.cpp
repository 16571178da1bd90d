#include "granmod/io/time_series.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/io/text_reader.hpp"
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

// The value of attribute `name="..."` in an XML element line.
std::optional<std::string> attribute(const std::string& line, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = line.find(key);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t end = line.find('"', at + key.size());
  if (end == std::string::npos) return std::nullopt;
  return line.substr(at + key.size(), end - at - key.size());
}

std::vector<TimeSeriesEntry> read_pvd(const std::filesystem::path& path, std::istream& in) {
  std::vector<TimeSeriesEntry> entries;
  bool collection = false;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    collection = collection || line.find("<VTKFile type=\"Collection\"") != std::string::npos;
    if (line.find("<DataSet ") == std::string::npos) continue;
    const auto time = attribute(line, "timestep");
    const auto file = attribute(line, "file");
    const auto t = time ? parse_double(*time) : std::nullopt;
    if (!t || !file) {
      throw InputError(
          fmt::format("{}:{}: DataSet without a timestep or file", path.string(), number));
    }
    entries.push_back({*t, *file});
  }
  if (!collection) {
    throw InputError(fmt::format("{}: not a ParaView collection (.pvd)", path.string()));
  }
  return entries;
}

}  // namespace

std::vector<TimeSeriesEntry> read_time_series(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot open {}", path.string()));
  if (path.extension() == ".pvd") return read_pvd(path, in);
  std::vector<TimeSeriesEntry> entries;
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (const auto& f : doc.at("files")) {
      entries.push_back({f.at("time").get<double>(), f.at("name").get<std::string>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a ParaView .series file ({})", path.string(), e.what()));
  }
  return entries;
}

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
