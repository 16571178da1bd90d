#pragma once
// Centres as text with their low parts (packing::Particles::x_low): hi + lo is written as one
// long double number (x86-64: 64-bit mantissa) with 21 significant digits, and a field of more
// than 17 digits is read back into hi + lo. Any reader that parses a double gets hi (or its
// neighbour). Where long double is double, the low parts are lost (the centres stay valid).
#include <optional>
#include <string>
#include <string_view>

#include "granmod/core/compensated.hpp"

namespace granmod::io {

/// hi as fmt "{}" writes it when lo == 0, else hi + lo to long double precision (21 digits).
std::string format_coordinate(double hi, double lo);

/// The whole of `s` as hi + lo (|lo| <= ulp(hi) / 2), else nullopt. Accepts what
/// format_coordinate and fmt "{}" write, including nan and inf.
std::optional<core::TwoSum> parse_coordinate(std::string_view s);

}  // namespace granmod::io
