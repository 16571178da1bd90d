// Compensated (double-double) arithmetic: TwoSum is exact, and branch vectors of compensated
// centres keep the digits that the sum of large coordinates rounds away.
#include <gtest/gtest.h>

#include <cmath>

#include "granmod/core/compensated.hpp"

namespace granmod::core {
namespace {

TEST(Compensated, TwoSumIsExact) {
  // 1 + 2^-60 is not a double; the error term carries the lost 2^-60 exactly.
  const TwoSum s = two_sum(1.0, std::ldexp(1.0, -60));
  EXPECT_EQ(s.sum, 1.0);
  EXPECT_EQ(s.error, std::ldexp(1.0, -60));
  // Either order, either sign, and the sum plus the error is the exact result (long double has
  // the bits to check it where it is wider than double).
  const double a = 123.456789, b = -0.000987654321;
  const TwoSum t = two_sum(b, a);
  EXPECT_EQ(static_cast<long double>(t.sum) + t.error,
            static_cast<long double>(a) + static_cast<long double>(b));
  EXPECT_LE(std::fabs(t.error), 0.5 * std::nextafter(t.sum, 1e300) - 0.5 * t.sum);
}

TEST(Compensated, AddKeepsTheLowPart) {
  // (2^40 + 2^-20) + 2^-30, kept to the last bit although 2^40 + 2^-20 needs 61 bits.
  const TwoSum x = compensated_add(std::ldexp(1.0, 40), std::ldexp(1.0, -20), std::ldexp(1.0, -30));
  EXPECT_EQ(x.sum, std::ldexp(1.0, 40));
  EXPECT_EQ(x.error, std::ldexp(1.0, -20) + std::ldexp(1.0, -30));
}

TEST(Compensated, BranchOfLargeCoordinatesKeepsItsDigits) {
  // Two centres 1.25 + 1e-13 apart at x ~ 1e6 (ulp 1.2e-10): stored as hi + lo exactly, the branch
  // comes out to ~ulp(1.25); the plain difference of the rounded centres loses the 1e-13.
  const double offset = 1e6 + 0.1;
  const TwoSum xi = two_sum(offset, 0.0);
  const TwoSum xj = compensated_add(offset, 0.0, 1.25 + 1e-13);
  const double l = compensated_branch(xj.sum, xj.error, 0.0, xi.sum, xi.error);
  EXPECT_NEAR(l, 1.25 + 1e-13, 1e-15);
  EXPECT_GT(std::fabs((xj.sum - xi.sum) - (1.25 + 1e-13)), 1e-14);
  // with a periodic shift (the image of j one cell of 2e6 to the left)
  const TwoSum image = compensated_add(offset, 0.0, 2e6);
  const TwoSum xk = compensated_add(image.sum, image.error, 1.25 + 1e-13);
  EXPECT_NEAR(compensated_branch(xk.sum, xk.error, -2e6, xi.sum, xi.error), 1.25 + 1e-13, 1e-15);
}

}  // namespace
}  // namespace granmod::core
