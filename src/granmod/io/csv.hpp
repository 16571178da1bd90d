#pragma once
// CSV tables (e.g. per-contact tables): a header row of column names, then one row per item;
// reals at full precision ({:.17g}), integers exactly. A 3-component column becomes three
// columns <name>_x, <name>_y, <name>_z. An optional note (provenance) comes first, each of its
// lines ('\n'-separated; other control characters written '?') as a comment line "# ..."
// (pandas: comment="#"; numpy.genfromtxt: skip_header=<note lines>; docs/formats.md).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "granmod/io/column.hpp"

namespace granmod::io {

void write_csv(std::ostream& os, const std::vector<Column>& columns, const std::string& note = {});
/// Writes atomically.
void write_csv(const std::filesystem::path& path, const std::vector<Column>& columns,
               const std::string& note = {});

/// The flat column names (3-component columns expanded with `suffixes`).
std::vector<std::string> flat_column_names(const std::vector<Column>& columns,
                                           const char* const (&suffixes)[3]);

}  // namespace granmod::io
