#pragma once
// Compensated (double-double) arithmetic for particle centres. A centre is hi + lo with
// |lo| <= ulp(hi) / 2; branch vectors computed from it are exact to ~ulp(|l|) instead of
// ulp(|x|), which near jamming at large N is the difference between a residual force of 1e-8
// and of 1e-11 of the mean contact force (docs/dem.md, "Limits").
// Knuth's TwoSum (TAOCP vol. 2, 4.2.2); valid without -ffast-math (the project never uses it).

namespace granmod::core {

struct TwoSum {
  double sum;    // fl(a + b)
  double error;  // a + b - sum, exactly
};

inline TwoSum two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

/// The exact value (hi + lo) + d as a normalised pair, up to the rounding of lo + error
/// (~ulp(lo)).
inline TwoSum compensated_add(double hi, double lo, double d) {
  const TwoSum s = two_sum(hi, d);
  return two_sum(s.sum, s.error + lo);
}

/// One component of the branch vector (xj + lj) + shift - (xi + li), rounded once: accurate to
/// ~ulp of the result whatever the size of the coordinates.
inline double compensated_branch(double xj, double lj, double shift, double xi, double li) {
  const TwoSum d = two_sum(xj, -xi);
  const TwoSum b = two_sum(d.sum, shift);
  return b.sum + ((d.error + b.error) + (lj - li));
}

/// hi + lo rounded to the nearest long double and split again: the precision in which centres
/// with low parts are kept and written (io/coordinate_text.hpp writes a long double with
/// max_digits10 digits), so that a packing written and read back is the same to the bit. Where
/// long double is double, lo becomes 0.
inline TwoSum round_to_long_double(double hi, double lo) {
  const long double v = static_cast<long double>(hi) + static_cast<long double>(lo);
  const double h = static_cast<double>(v);
  return {h, static_cast<double>(v - static_cast<long double>(h))};
}

}  // namespace granmod::core
