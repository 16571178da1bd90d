#pragma once
// Row-oriented CSV tables of the study (docs/study-results.md): a header, then rows of cells
// that are empty, integers, reals (full precision) or bare-identifier strings.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace granmod::study {

using Cell = std::variant<std::monostate, std::int64_t, double, std::string>;

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  /// Throws ComputeError if the row does not have one cell per column or a real is not finite.
  void add_row(std::vector<Cell> row);
  std::size_t rows() const { return rows_.size(); }
  /// Writes atomically.
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<Cell>> rows_;
};

}  // namespace granmod::study
