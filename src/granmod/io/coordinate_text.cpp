#include "granmod/io/coordinate_text.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "granmod/io/text_reader.hpp"

namespace granmod::io {

namespace {

/// Significant digits of a decimal number (leading zeros, sign, point and exponent excluded).
int significant_digits(std::string_view s) {
  int digits = 0;
  bool leading = true;
  for (const char c : s) {
    if (c == 'e' || c == 'E') break;
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++digits;
  }
  return digits;
}

}  // namespace

std::string format_coordinate(double hi, double lo) {
  if (lo == 0.0 || !std::isfinite(hi)) return fmt::format("{}", hi);
  // max_digits10 of long double (21 for the x87 format), trailing zeros kept: more than a
  // double's 17, so that a reader tells it from a plain double even when the value happens to
  // have a short decimal form, and enough to read back the same long double.
  constexpr int digits = std::max(std::numeric_limits<long double>::max_digits10, 18);
  return fmt::format("{:#.{}g}", static_cast<long double>(hi) + static_cast<long double>(lo),
                     digits);
}

std::optional<core::TwoSum> parse_coordinate(std::string_view s) {
  const std::optional<double> plain = parse_double(s);  // the format checks (whole field etc.)
  if (!plain) return std::nullopt;
  // Up to 17 digits a field is a double (what fmt "{}" writes for one): hi exactly, lo = 0.
  if (!std::isfinite(*plain) || significant_digits(s) <= 17) return core::TwoSum{*plain, 0.0};
  const std::string text(s);
  char* end = nullptr;
  errno = 0;
  const long double v = std::strtold(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE) return core::TwoSum{*plain, 0.0};
  const double hi = static_cast<double>(v);
  return core::TwoSum{hi, static_cast<double>(v - static_cast<long double>(hi))};
}

}  // namespace granmod::io
