#include "granmod/io/csv.hpp"

#include <algorithm>
#include <iterator>
#include <ostream>
#include <string_view>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"

namespace granmod::io {

std::vector<std::string> flat_column_names(const std::vector<Column>& columns,
                                           const char* const (&suffixes)[3]) {
  std::vector<std::string> names;
  for (const Column& c : columns) {
    if (c.components == 1) {
      names.push_back(c.name);
    } else {
      for (const char* s : suffixes) names.push_back(c.name + s);
    }
  }
  return names;
}

void write_csv(std::ostream& os, const std::vector<Column>& columns, const std::string& note) {
  const std::size_t rows =
      columns.empty()
          ? 0
          : columns[0].value_count() / static_cast<std::size_t>(std::max(1, columns[0].components));
  check_columns(columns, rows, "csv");
  static constexpr const char* kSuffixes[3] = {"_x", "_y", "_z"};
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  const auto names = flat_column_names(columns, kSuffixes);
  for (const std::string& name : names) {
    if (name.find_first_of(",\"\n") != std::string::npos) {
      throw InputError(
          fmt::format("csv column name '{}' contains a comma, quote or newline", name));
    }
  }
  if (!note.empty()) {
    std::size_t start = 0;
    while (start < note.size()) {
      const std::size_t end = std::min(note.find('\n', start), note.size());
      std::string line = note.substr(start, end - start);
      for (char& ch : line) {  // a '\r' would end the line for some readers
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') ch = '?';
      }
      fmt::format_to(out, "# {}\n", line);
      start = end + 1;
    }
  }
  fmt::format_to(out, "{}\n", fmt::join(names, ","));
  for (std::size_t r = 0; r < rows; ++r) {
    bool first = true;
    for (const Column& c : columns) {
      const auto k = static_cast<std::size_t>(c.components);
      for (std::size_t j = 0; j < k; ++j) {
        if (!first) fmt::format_to(out, ",");
        first = false;
        if (c.is_integer()) {
          fmt::format_to(out, "{}", std::get<1>(c.values)[r * k + j]);
        } else {
          fmt::format_to(out, "{:.17g}", std::get<0>(c.values)[r * k + j]);
        }
      }
    }
    fmt::format_to(out, "\n");
  }
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

void write_csv(const std::filesystem::path& path, const std::vector<Column>& columns,
               const std::string& note) {
  write_atomically(path, [&](std::ostream& os) { write_csv(os, columns, note); });
}

}  // namespace granmod::io
