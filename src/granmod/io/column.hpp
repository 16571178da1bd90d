#pragma once
// A named per-item data column (per particle or per contact) for the VTK, CSV and LAMMPS dump
// writers: real (Float64) or integer (Int64) values, 1 or 3 components per item, stored
// item-major (x0 y0 z0 x1 y1 z1 ...).
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace granmod::io {

struct Column {
  std::string name;
  std::variant<std::vector<double>, std::vector<std::int64_t>> values;
  int components = 1;

  static Column real(std::string n, std::vector<double> v, int comps = 1) {
    return {std::move(n), std::move(v), comps};
  }
  static Column integer(std::string n, std::vector<std::int64_t> v, int comps = 1) {
    return {std::move(n), std::move(v), comps};
  }
  bool is_integer() const { return values.index() == 1; }
  std::size_t value_count() const {
    return std::visit([](const auto& v) { return v.size(); }, values);
  }
};

/// Throws InputError unless every column has `items` * components values (components 1 or 3).
void check_columns(const std::vector<Column>& columns, std::size_t items, const char* what);

}  // namespace granmod::io
