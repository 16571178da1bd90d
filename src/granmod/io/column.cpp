#include "granmod/io/column.hpp"

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::io {

void check_columns(const std::vector<Column>& columns, std::size_t items, const char* what) {
  for (const Column& c : columns) {
    if (c.components != 1 && c.components != 3) {
      throw InputError(
          fmt::format("{} field '{}' has {} components (need 1 or 3)", what, c.name, c.components));
    }
    const std::size_t expected = items * static_cast<std::size_t>(c.components);
    if (c.value_count() != expected) {
      throw InputError(fmt::format("{} field '{}' has {} values, expected {}", what, c.name,
                                   c.value_count(), expected));
    }
    if (c.name.empty()) throw InputError(fmt::format("{} field without a name", what));
  }
}

}  // namespace granmod::io
