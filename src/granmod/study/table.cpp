#include "granmod/study/table.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"

namespace granmod::study {

void Table::add_row(std::vector<Cell> row) {
  if (row.size() != header_.size()) {
    throw ComputeError(
        fmt::format("study table: row of {} cells for {} columns", row.size(), header_.size()));
  }
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (const double* v = std::get_if<double>(&row[k]); v != nullptr && !std::isfinite(*v)) {
      throw ComputeError(fmt::format("study table: column {} is not finite ({})", header_[k], *v));
    }
  }
  rows_.push_back(std::move(row));
}

void Table::write(const std::filesystem::path& path) const {
  io::write_atomically(path, [&](std::ostream& os) {
    for (std::size_t k = 0; k < header_.size(); ++k) os << (k ? "," : "") << header_[k];
    os << '\n';
    for (const auto& row : rows_) {
      for (std::size_t k = 0; k < row.size(); ++k) {
        if (k) os << ',';
        std::visit(
            [&](const auto& v) {
              using T = std::decay_t<decltype(v)>;
              if constexpr (std::is_same_v<T, double>) {
                os << fmt::format("{}", v);  // shortest representation that round-trips
              } else if constexpr (std::is_same_v<T, std::int64_t> ||
                                   std::is_same_v<T, std::string>) {
                os << v;
              }
            },
            row[k]);
      }
      os << '\n';
    }
  });
}

}  // namespace granmod::study
