#include <gtest/gtest.h>

#include <cmath>

#include "granmod/core/random.hpp"

using granmod::core::RandomStream;
using granmod::core::StreamPurpose;

TEST(RandomStream, IsAPureFunctionOfItsCounters) {
  const RandomStream a(42, StreamPurpose::radii), b(42, StreamPurpose::radii);
  for (std::uint64_t i = 0; i < 100; ++i) EXPECT_EQ(a.bits(i, 3), b.bits(i, 3));
  const RandomStream other(42, StreamPurpose::placement);
  EXPECT_NE(a.bits(0, 0), other.bits(0, 0));
  EXPECT_NE(a.bits(0, 0), RandomStream(43, StreamPurpose::radii).bits(0, 0));
}

TEST(RandomStream, GoldenValuesAreStable) {
  // Philox4x64-10 known-answer values pin the stream across machines and compilers: a change
  // here changes every packing generated from a seed.
  const RandomStream s(42, StreamPurpose::radii);
  EXPECT_EQ(s.bits(0, 0), 6879590244081614975ULL);
  EXPECT_EQ(s.bits(5, 7), 5772968905548891361ULL);
  EXPECT_DOUBLE_EQ(s.uniform(3, 1), 0.28734613632440226);
  EXPECT_NEAR(s.normal(2, 0), -1.5630951565286297, 1e-15);  // libm log/cos: last-ulp freedom
}

TEST(RandomStream, UniformAndNormalMoments) {
  const RandomStream s(1, StreamPurpose::test);
  const int n = 200000;
  double su = 0, suu = 0, sz = 0, szz = 0, sz4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.uniform(static_cast<std::uint64_t>(i), 0);
    const double z = s.normal(static_cast<std::uint64_t>(i), 1);
    su += u;
    suu += u * u;
    sz += z;
    szz += z * z;
    sz4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(suu / n - 0.25, 1.0 / 12.0 - 0.0, 0.003);
  EXPECT_NEAR(sz / n, 0.0, 0.01);
  EXPECT_NEAR(szz / n, 1.0, 0.01);
  EXPECT_NEAR(sz4 / n, 3.0, 0.06);
}
